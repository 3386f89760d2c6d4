//! The continuous inverse with joint activation of section 5.3.9, eq. (31)
//! (Mansard, Khatib and Kheddar):
//!
//! `J^{H⊕} = Σ_{Q ⊆ {1..n}} (Π_{i∈Q} h_i) (Π_{i∉Q} (1 - h_i)) (J H_Q)^†`,
//!
//! with `H = diag(h)`, `h_i ∈ [0, 1]` the activation of joint `i` (1: free,
//! 0: blocked) and `H_Q` the binary diagonal matrix selecting `Q`. It is
//! continuous in `H` and equals the Moore-Penrose `(J H)^†` when `H` is binary.
//!
//! Every subset that leaves out a joint with `h_i = 1`, or keeps a joint with
//! `h_i = 0`, has weight zero, so only the joints *in transition*
//! (`0 < h_i < 1`) are enumerated: `2^k` pseudoinverses for `k` such joints,
//! the fully active ones in every term, the blocked ones in none.

use super::mat::{InverseMatrix, TaskMatrix, MAX_DOF};
use super::pinv::PseudoInverse;

/// Scratch for [`ContinuousInverse::compute`] (no allocation per call).
#[derive(Debug, Clone, Default)]
pub struct ContinuousInverse {
    pinv: PseudoInverse,
    masked: TaskMatrix,
    term: InverseMatrix,
}

impl ContinuousInverse {
    /// Fresh scratch.
    pub fn new() -> ContinuousInverse {
        ContinuousInverse::default()
    }

    /// Writes `J^{H⊕}` (`n x m`) into `out` for `J` (`m x n`) and the joint
    /// activations `h` (`n` values, clamped into `[0, 1]`). Returns the number
    /// of pseudoinverses summed (`2^k`, `k` = joints in transition).
    pub fn compute(&mut self, j: &TaskMatrix, h: &[f64], out: &mut InverseMatrix) -> usize {
        let (m, n) = (j.rows(), j.cols());
        let subsets = ActivationSubsets::new(&h[..n]);
        out.reset(n, m);
        let count = subsets.subset_count();
        for (weight, active) in subsets {
            self.add_term(j, &active[..n], weight, out);
        }
        count
    }

    /// `out += weight * (J H_Q)^†` with `Q` the joints marked in `active`.
    fn add_term(&mut self, j: &TaskMatrix, active: &[bool], weight: f64, out: &mut InverseMatrix) {
        self.masked.copy_from(j);
        for (c, &on) in active.iter().enumerate() {
            if !on {
                self.masked.scale_column(c, 0.0);
            }
        }
        self.pinv.form(&self.masked, &mut self.term);
        out.add_scaled(weight, &self.term);
    }
}

/// The subsets `Q` of eq. (31) with nonzero weight, for the activations `h`
/// (one value a joint, in `[0, 1]`): each holds every fully active joint
/// (`h_i >= 1`) and some of the `k` joints in transition (`0 < h_i < 1`),
/// with weight `Π_{i∈Q} h_i Π_{i∉Q} (1 - h_i)` over those `k`. Yields
/// `(w_Q, mask of Q)` in the order of the `2^k` bit masks, skipping zero
/// weights; fixed-size, no allocation.
#[derive(Debug, Clone, Copy)]
pub struct ActivationSubsets<'a> {
    h: &'a [f64],
    base: [bool; MAX_DOF],
    transition: [usize; MAX_DOF],
    in_transition: usize,
    next_mask: usize,
}

impl<'a> ActivationSubsets<'a> {
    /// Splits the joints of `h` (at most [`MAX_DOF`]) into fully active and in transition.
    #[inline]
    pub fn new(h: &'a [f64]) -> ActivationSubsets<'a> {
        let mut transition = [0usize; MAX_DOF];
        let mut in_transition = 0;
        let mut base = [false; MAX_DOF];
        for (i, &hi) in h.iter().enumerate() {
            if hi >= 1.0 {
                base[i] = true;
            } else if hi > 0.0 {
                transition[in_transition] = i;
                in_transition += 1;
            }
        }
        ActivationSubsets {
            h,
            base,
            transition,
            in_transition,
            next_mask: 0,
        }
    }

    /// The number of subsets enumerated, zero weights included: `2^k`.
    #[inline]
    pub fn subset_count(&self) -> usize {
        1usize << self.in_transition
    }

    /// Whether the only subset is every joint (none in transition or blocked).
    #[inline]
    pub fn whole(&self) -> bool {
        self.in_transition == 0 && self.base[..self.h.len()].iter().all(|&b| b)
    }
}

impl Iterator for ActivationSubsets<'_> {
    type Item = (f64, [bool; MAX_DOF]);

    #[inline]
    fn next(&mut self) -> Option<(f64, [bool; MAX_DOF])> {
        while self.next_mask < self.subset_count() {
            let mask = self.next_mask;
            self.next_mask += 1;
            let mut weight = 1.0;
            let mut active = self.base;
            for (bit, &i) in self.transition[..self.in_transition].iter().enumerate() {
                if mask & (1 << bit) != 0 {
                    weight *= self.h[i];
                    active[i] = true;
                } else {
                    weight *= 1.0 - self.h[i];
                }
            }
            if weight != 0.0 {
                return Some((weight, active));
            }
        }
        None
    }
}

/// The indices of the joints marked in `active` (a subset `Q` of
/// [`ActivationSubsets`]), in order, and how many there are: the columns
/// of `J_Q`.
#[inline]
pub fn active_columns(active: &[bool]) -> ([usize; MAX_DOF], usize) {
    let mut cols = [0usize; MAX_DOF];
    let mut q = 0;
    for (c, _) in active.iter().enumerate().filter(|(_, &on)| on) {
        cols[q] = c;
        q += 1;
    }
    (cols, q)
}
