//! The fast path of the 6R closed forms of [`solve`](super::solve):
//! the same equations (see there), on data precomputed once per arm
//! ([`Fast6`]), with every angle carried as its cosine and sine so that a
//! rotation is applied to a vector by Rodrigues' formula
//! `R v = c v + s (h x v) + (1 - c)(h . v) h` without `sin`/`cos` calls or
//! matrices, the roots of each one-angle equation taken in closed form,
//! fixed-size nalgebra types and no allocation. The equations are in
//! `fast_forms.rs`.
//!
//! Every solution is confirmed by the product of exponentials
//! `T(q) = E_1(q_1) ... E_6(q_6) T(0)` ([`Fast6::fk`]) evaluated at the
//! returned angles, given by the unit pairs `(cos q_i, sin q_i)` that each
//! returned `q_i = atan2(sin, cos)` is taken from (so `cos`/`sin` are not
//! called again); products of leading (and, for the UR family, trailing)
//! joints that consecutive solutions share are reused. [`Fast6::fk`] equals
//! the model's general FK to 1e-12 (`tests/analytic_six_r_fast.rs`). A
//! solution whose FK error exceeds [`UNPOLISHED_TOLERANCE`] (`1e-11`:
//! rounding near a singularity) goes to the general path's Newton polish
//! and FK check. The
//! answers equal [`solve_raw`](super::solve::solve_raw)'s (the
//! reference, kept for tests and benchmarks) up to rounding.

use nalgebra::Vector3;

pub use super::axis::Angle;
use super::axis::Axis;
use super::chain::{Chain, Motion};
use super::family::{Axes, FamilyName};
use super::solve::{polish_confirm, sp1_terms, Raw, RawSet, UNPOLISHED_TOLERANCE};
use crate::analytic::paden_kahan::EDGE_SLACK;
use crate::analytic::solution::Branch;
use crate::analytic::subproblems::{Few, DOUBLE_ROOT_TOLERANCE};
use crate::model::{Model, Transform};

type V3 = Vector3<f64>;

/// FK error below which a solution is accepted without the Newton polish
/// (m per metre of scale, rad).
const POLISHED: f64 = UNPOLISHED_TOLERANCE;

/// The unconfirmed solutions of one pose: the six angles and the branch.
pub type Found = Few<([Angle; 6], Branch), 8>;

/// The fixed part of an equation `a cos x + b sin x = c` whose `a`, `b`
/// are constants of the arm (the UR family's `q5` and `q3`, the spherical
/// wrist's `q3` and `q5`): `r = |(a, b)|`, the unit `(a, b) / r` and its
/// angle `phi`, so that the two roots `phi -+ delta` take one `atan2` (of
/// `delta`) instead of two.
#[derive(Debug, Clone, Copy)]
pub(super) struct Fixed {
    a: f64,
    b: f64,
    r: f64,
    cp: f64,
    sp: f64,
    phi: f64,
}

impl Fixed {
    fn new((a, b, _): (f64, f64, f64)) -> Fixed {
        let r = (a * a + b * b).sqrt();
        Fixed {
            a,
            b,
            r,
            cp: a / r,
            sp: b / r,
            phi: b.atan2(a),
        }
    }
}

/// [`roots`] of `a cos x + b sin x = c` for the fixed `(a, b)` of `k`: the
/// same rules, the same unit pairs `(cos x, sin x)`, and each angle as
/// `phi -+ delta` (equal to the `atan2` of its pair to rounding).
#[inline]
pub(super) fn roots_fixed(k: &Fixed, c: f64) -> Option<Few<Angle, 2>> {
    let r = k.r;
    if !(r.is_finite() && r != 0.0) {
        return roots(k.a, k.b, c);
    }
    let mut out = Few::default();
    if !c.is_finite() || c.abs() > r * (1.0 + EDGE_SLACK) {
        return Some(out);
    }
    let c = if c.abs() >= r * (1.0 - DOUBLE_ROOT_TOLERANCE) {
        r.copysign(c)
    } else {
        c
    };
    let (cp, sp) = (k.cp, k.sp);
    let (ch, sh) = (c / r, ((r - c) * (r + c)).max(0.0).sqrt() / r);
    if sh == 0.0 {
        out.push(Angle::of_cs(cp * ch, sp * ch));
    } else {
        let delta = sh.atan2(ch);
        out.push(Angle::of_known(
            cp * ch + sp * sh,
            sp * ch - cp * sh,
            k.phi - delta,
        ));
        out.push(Angle::of_known(
            cp * ch - sp * sh,
            sp * ch + cp * sh,
            k.phi + delta,
        ));
    }
    Some(out)
}

/// The roots of `a cos x + b sin x = c` as [`Angle`]s, by the rules of
/// [`trig_equation`](crate::analytic::subproblems::trig_equation) with the overshoot
/// [`EDGE_SLACK`] of [`sp3`](crate::analytic::paden_kahan::sp3)/[`sp4`](crate::analytic::paden_kahan::sp4)
/// taken as the double root; `None` for every angle (`a = b = c = 0`).
#[inline]
pub(super) fn roots(a: f64, b: f64, c: f64) -> Option<Few<Angle, 2>> {
    let mut out = Few::default();
    let r = (a * a + b * b).sqrt();
    if !(r.is_finite() && c.is_finite()) {
        return Some(out);
    }
    if r == 0.0 {
        return if c == 0.0 { None } else { Some(out) };
    }
    if c.abs() > r * (1.0 + EDGE_SLACK) {
        return Some(out);
    }
    let c = if c.abs() >= r * (1.0 - DOUBLE_ROOT_TOLERANCE) {
        r.copysign(c)
    } else {
        c
    };
    let (cp, sp) = (a / r, b / r);
    let (ch, sh) = (c / r, ((r - c) * (r + c)).max(0.0).sqrt() / r);
    if sh == 0.0 {
        out.push(Angle::of_cs(cp * ch, sp * ch));
    } else {
        out.push(Angle::of_cs(cp * ch + sp * sh, sp * ch - cp * sh));
        out.push(Angle::of_cs(cp * ch - sp * sh, sp * ch + cp * sh));
    }
    Some(out)
}

/// The roots with their labels `+1`, `-1`; the hint once (label `0`) when
/// every angle solves the equation, which sets `singular`.
#[inline]
pub(super) fn labelled(
    roots: Option<Few<Angle, 2>>,
    hint: f64,
    singular: &mut bool,
) -> Few<(Angle, i8), 2> {
    let mut out = Few::default();
    match roots {
        None => {
            *singular = true;
            out.push((Angle::of(hint), 0));
        }
        Some(r) => {
            for (i, a) in r.as_slice().iter().enumerate() {
                out.push((*a, if i == 0 { 1 } else { -1 }));
            }
        }
    }
    out
}

/// Subproblem 1 about `axis`: the angle with `R p` closest to `q` (its `q`
/// left for later: [`Angle::of_cs_later`]), or the hint when free; sets
/// `singular` near the free case (as [`sp1_or`](super::solve::sp1_or)).
#[inline]
pub(super) fn sp1(axis: &Axis, p: &V3, q: &V3, hint: f64, singular: &mut bool) -> Angle {
    match sp1_terms(&axis.h, p, q, singular) {
        Some((c, s)) => Angle::of_cs_later(c, s),
        None => Angle::of(hint),
    }
}

/// The constant terms `(a, b, c0)` of subproblem 4, `h . R(k, x) p = d`:
/// `a cos x + b sin x = d - c0`.
pub(super) fn sp4_terms(h: &V3, k: &V3, p: &V3) -> (f64, f64, f64) {
    let pp = p - k * k.dot(p);
    (h.dot(&pp), h.dot(&k.cross(p)), h.dot(k) * k.dot(p))
}

/// The constant terms `(a, b, c0)` of subproblem 3, `|R(k, x) p - q| = d`:
/// `a cos x + b sin x = c0 - d^2 / 2`.
fn sp3_terms(k: &V3, p: &V3, q: &V3) -> (f64, f64, f64) {
    let pp = p - k * k.dot(p);
    let c0 = 0.5 * (p.norm_squared() + q.norm_squared()) - q.dot(k) * k.dot(p);
    (q.dot(&pp), q.dot(&k.cross(p)), c0)
}

/// A 6R arm's closed-form data, precomputed from its [`Axes`] (world frame
/// at `q = 0`, m, rad).
#[derive(Debug, Clone)]
pub struct Fast6 {
    family: FamilyName,
    pub(super) axes: [Axis; 6],
    chain: Chain,
    home_inv: Transform,
    scale: f64,
    pub(super) p_a: V3,
    pub(super) p_b: V3,
    /// Per family, the constant terms of its one-angle equations
    /// (see [`Fast6::new`]).
    pub(super) t: [(f64, f64, f64); 2],
    /// The fixed parts of those equations ([`roots_fixed`]).
    pub(super) fixed: [Fixed; 2],
    /// UR: `h_2 - h_1 (h_1 . h_2)`, `h_1 x h_2`, `h_2 . (P - o_1)`, `h_1 . h_2`.
    pub(super) ur_q1: (V3, V3, f64, f64),
    /// UR: `(h_2 . h_4, h_3 . h_4)` (each `+-1`) when axes 2 and 3 are
    /// parallel to axis 4 within [`PARALLEL_TO_ROUNDING`], so that `q4`
    /// follows from `q2 + q3 + q4` ([`Fast6::ur`]); `None` otherwise.
    pub(super) ur_q4: Option<(f64, f64)>,
}

/// Largest `|h_i x h_4|` for which [`Fast6::ur`] takes `q4` from the sum
/// of the three parallel angles: an error of this size in the axes moves
/// the tool by about as much (per metre), far below the FK confirmation's
/// tolerance [`UNPOLISHED_TOLERANCE`].
const PARALLEL_TO_ROUNDING: f64 = 1e-14;

/// [`Fast6::ur_q4`] of the arm of axes `h`.
fn parallel_signs(h: &[V3; 6]) -> Option<(f64, f64)> {
    let sign = |k: usize| {
        (h[k].cross(&h[3]).norm() <= PARALLEL_TO_ROUNDING).then(|| h[k].dot(&h[3]).signum())
    };
    Some((sign(1)?, sign(2)?))
}

impl Fast6 {
    /// The data of the arm of `axes`.
    pub fn new(axes: &Axes) -> Fast6 {
        let (h, o) = (&axes.h, &axes.o);
        let ax = std::array::from_fn(|i| Axis::new(h[i], o[i]));
        let hp = h[1];
        let t = match axes.family {
            FamilyName::ThreeParallel => [
                // q5: h . R(h_5, q5) h_6 = d5.
                sp4_terms(&hp, &h[4], &h[5]),
                // q3: |R(h_3, q3)(o_4 - o_3) - (o_2 - o_3)| = |w|.
                sp3_terms(&h[2], &(o[3] - o[2]), &(o[1] - o[2])),
            ],
            FamilyName::SphericalWrist => [
                // q3: |R(h_3, q3)(W - o_3) - (S - o_3)| = |E W - S|.
                sp3_terms(&h[2], &(axes.p_b - o[2]), &(axes.p_a - o[2])),
                // q5: h_4 . R(h_5, q5) h_6 = d5.
                sp4_terms(&h[3], &h[4], &h[5]),
            ],
        };
        let ur_q1 = (
            hp - h[0] * h[0].dot(&hp),
            h[0].cross(&hp),
            hp.dot(&(axes.p_a - o[0])),
            h[0].dot(&hp),
        );
        Fast6 {
            family: axes.family,
            chain: Chain::new(&ax, &axes.home),
            axes: ax,
            home_inv: axes.home.inverse(),
            scale: axes.scale,
            p_a: axes.p_a,
            p_b: axes.p_b,
            t,
            fixed: t.map(Fixed::new),
            ur_q1,
            ur_q4: match axes.family {
                FamilyName::ThreeParallel => parallel_signs(h),
                FamilyName::SphericalWrist => None,
            },
        }
    }

    /// The family.
    pub fn family(&self) -> FamilyName {
        self.family
    }

    /// The tool pose (world frame) of `q` (6 values, rad) by the product of
    /// exponentials `E_1(q_1) ... E_6(q_6) T(0)`, `E_i` the rotation by `q_i`
    /// about axis `i` through `o_i`: the model's FK (equal to 1e-12 in tests).
    pub fn fk(&self, q: &[f64; 6]) -> Transform {
        self.fk_angles(&q.map(|x| {
            let (s, c) = x.sin_cos();
            Angle { q: x, c, s }
        }))
    }

    /// [`Fast6::fk`] of the angles `a` given with their cosines and sines
    /// (in joint frames: `chain.rs`).
    fn fk_angles(&self, a: &[Angle; 6]) -> Transform {
        self.chain.fk(a)
    }

    /// Where the FK of a solution is cut: the product of the joints before
    /// (the UR family: 1-4; spherical wrist: 1-3) is reused from the
    /// previous solution joint by joint while its angles agree, the product
    /// of the joints after (with `T(0)`) as a whole.
    fn split(&self) -> usize {
        match self.family {
            FamilyName::ThreeParallel => 4,
            FamilyName::SphericalWrist => 3,
        }
    }

    /// Every solution of the world pose `goal`, free angles from `hint` (6
    /// values, rad), each FK-confirmed: [`Fast6::fk`] within [`UNPOLISHED_TOLERANCE`], else
    /// the general path's polish and check on `model` (the arm's model).
    pub fn solve(&self, model: &Model, axes: &Axes, goal: &Transform, hint: &[f64]) -> RawSet<6> {
        let mut set = RawSet::<6>::default();
        // Filled in place (a `Found` is over a kilobyte: returned, it is copied).
        let mut found = Found::default();
        self.candidates_into(goal, hint, &mut set.singular, &mut found);
        resolve_all(&mut found);
        let split = self.split();
        // prefix[k]: the product up to joint k of the last solution
        // (`Chain::step`).
        let mut prefix = [self.chain.first(); 7];
        let mut suffix = Motion::IDENTITY;
        let mut last: Option<[u64; 6]> = None;
        for (angles, branch) in found.as_slice() {
            let mut raw = Raw {
                q: angles.map(|a| a.q),
                branch: *branch,
            };
            let bits = raw.q.map(f64::to_bits);
            let same = |k: usize| last.is_some_and(|l| l[k] == bits[k]);
            let first = (0..split).find(|&k| !same(k)).unwrap_or(split);
            for k in first..split {
                prefix[k + 1] = self.chain.step(&prefix[k], k, &angles[k]);
            }
            if !(split..6).all(same) {
                suffix =
                    (split..6).fold(Motion::IDENTITY, |m, k| self.chain.step(&m, k, &angles[k]));
            }
            last = Some(bits);
            let at = prefix[split].compose(&suffix);
            let (t, r) = at.parts();
            let dp = (t - goal.translation.vector).norm();
            let dr = (r - goal.rotation.matrix()).norm();
            let ok = if dp <= POLISHED * self.scale && dr <= POLISHED {
                true
            } else {
                polish_confirm(axes, model, goal, &mut raw.q)
            };
            if ok {
                set.items.push(raw);
            }
        }
        set
    }

    /// Every solution of the world pose `goal` before the FK confirmation
    /// (angles wrapped into `(-pi, pi]`, with their unit cosine and sine),
    /// free angles from `hint` (6 values, rad); sets `singular` as
    /// [`Fast6::solve`] does.
    pub fn candidates(&self, goal: &Transform, hint: &[f64], singular: &mut bool) -> Found {
        let mut found = Found::default();
        self.candidates_into(goal, hint, singular, &mut found);
        resolve_all(&mut found);
        found
    }

    /// [`Fast6::candidates`] pushed onto `found` (empty on entry), with
    /// the angles that only one candidate has (UR: `q2`, `q4`; spherical
    /// wrist: `q4`, `q6`) left for later ([`Angle::of_cs_later`]; the
    /// shared ones taken).
    pub(super) fn candidates_later_into(
        &self,
        goal: &Transform,
        hint: &[f64],
        singular: &mut bool,
        found: &mut Found,
    ) {
        self.candidates_with::<false>(goal, hint, singular, found);
    }

    /// The candidates pushed onto `found` (empty on entry), the UR
    /// family's angles all taken ([`Fast6::ur`]; the spherical wrist's as
    /// [`Fast6::candidates_later_into`] leaves them).
    fn candidates_into(
        &self,
        goal: &Transform,
        hint: &[f64],
        singular: &mut bool,
        found: &mut Found,
    ) {
        self.candidates_with::<true>(goal, hint, singular, found);
    }

    /// The family's closed form on `found`, the UR family's angles taken
    /// at once with `EAGER` ([`Fast6::ur`]).
    #[inline]
    fn candidates_with<const EAGER: bool>(
        &self,
        goal: &Transform,
        hint: &[f64],
        singular: &mut bool,
        found: &mut Found,
    ) {
        let e = goal * self.home_inv;
        match self.family {
            FamilyName::ThreeParallel => self.ur::<EAGER>(&e, hint, found, singular),
            FamilyName::SphericalWrist => self.spherical(&e, hint, found, singular),
        }
    }

    /// The FK confirmation of [`Fast6::solve`] for one candidate: `q` (the
    /// angles of `a`) when [`Fast6::fk`] of `a` (by its cosines and sines)
    /// is within [`UNPOLISHED_TOLERANCE`] of `goal`, else the general path's Newton polish
    /// and check on `model`; `None` when it does not confirm.
    pub fn confirm_one(
        &self,
        model: &Model,
        axes: &Axes,
        goal: &Transform,
        a: &[Angle; 6],
    ) -> Option<[f64; 6]> {
        let at = self.fk_angles(a);
        let dp = (at.translation.vector - goal.translation.vector).norm();
        let dr = (at.rotation.matrix() - goal.rotation.matrix()).norm();
        let mut q = a.map(|x| x.q);
        let ok = dp <= POLISHED * self.scale && dr <= POLISHED
            || polish_confirm(axes, model, goal, &mut q);
        ok.then_some(q)
    }
}

/// Every angle of `found` taken ([`Angle::resolved`]).
fn resolve_all(found: &mut Found) {
    for (angles, _) in found.as_mut_slice() {
        for a in angles.iter_mut() {
            *a = a.resolved();
        }
    }
}
