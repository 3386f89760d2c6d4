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
        let mut transition = [0usize; MAX_DOF];
        let mut k = 0;
        let mut base = [false; MAX_DOF];
        for (i, &hi) in h[..n].iter().enumerate() {
            if hi >= 1.0 {
                base[i] = true;
            } else if hi > 0.0 {
                transition[k] = i;
                k += 1;
            }
        }
        out.reset(n, m);
        let subsets = 1usize << k;
        for mask in 0..subsets {
            let mut weight = 1.0;
            let mut active = base;
            for (bit, &i) in transition[..k].iter().enumerate() {
                if mask & (1 << bit) != 0 {
                    weight *= h[i];
                    active[i] = true;
                } else {
                    weight *= 1.0 - h[i];
                }
            }
            if weight != 0.0 {
                self.add_term(j, &active[..n], weight, out);
            }
        }
        subsets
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
