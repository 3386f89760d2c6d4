//! The equations of the fast 6R closed forms ([`Fast6`]): those of
//! [`solve`](super::solve) (see there for their derivation and
//! branch labels), with every rotation applied to vectors through
//! [`Axis::apply`] / [`Axis::apply_inv`] on `(cos, sin)` pairs, so that no
//! rotation matrix is built and no `sin`/`cos` is called. An angle known to
//! close a rotation about an axis (UR: `q4`; spherical wrist: `q6`) is read
//! off the image of the axis's unit normal `x`: `R_4 x = R_3^T R_2^T R_234 x`.

use nalgebra::Vector3;

use std::f64::consts::{PI, TAU};

use super::axis::Angle;
use super::fast::{labelled, roots, roots_fixed, sp1, sp4_terms, Fast6, Found};
use crate::analytic::solution::Branch;
use crate::model::Transform;

type V3 = Vector3<f64>;

impl Fast6 {
    /// The UR family's closed form; `e = goal T(0)^-1`. With `EAGER`,
    /// `q2` and `q4` are taken at once ([`Angle::resolved`]); otherwise
    /// they are left for later ([`Angle::of_cs_later`]).
    ///
    /// With `EAGER`, where axes 2, 3 and 4 are parallel to rounding
    /// ([`Fast6::ur_q4`]), `q4` is the angle `phi` of `R_234 x_4` about
    /// axis 4 less `s2 q2 + s3 q3` (`s_i = h_i . h_4 = +-1`: the three
    /// rotations are about one direction), its pair by the angle-difference
    /// formulas: one `atan2` (of `phi`) for both elbow solutions instead of
    /// one each.
    pub(super) fn ur<const EAGER: bool>(
        &self,
        e: &Transform,
        hint: &[f64],
        out: &mut Found,
        s: &mut bool,
    ) {
        let a = &self.axes;
        let (rg, p) = (e.rotation.matrix(), &self.p_a);
        let hp = a[1].h;
        let x = e.transform_point(&(*p).into()).coords - a[0].o;
        let (pp, hxp, d1, hh) = &self.ur_q1;
        let q1s = roots(x.dot(pp), x.dot(hxp), d1 - x.dot(&a[0].h) * hh);
        let rg_h6 = rg * a[5].h;
        let ((_, _, c5), (_, _, c3)) = (self.t[0], self.t[1]);
        let (k5, k3) = (&self.fixed[0], &self.fixed[1]);
        let (p_o4, x4) = (p - a[3].o, a[3].x);
        for &(q1, shoulder) in labelled(q1s, hint[0], s).as_slice() {
            let r1_hp = a[0].apply(&q1, &hp);
            let v = rg.tr_mul(&r1_hp);
            let w0 = a[0].apply_inv(&q1, &x) - (a[1].o - a[0].o);
            let q5s = roots_fixed(k5, r1_hp.dot(&rg_h6) - c5);
            for &(q5, wrist) in labelled(q5s, hint[4], s).as_slice() {
                let u = a[4].apply_inv(&q5, &hp);
                let q6 = sp1(&a[5], &v, &u, hint[5], s).resolved();
                // R_234 y = R_1^T R_g R_6^T R_5^T y.
                let r234 = |y: &V3| {
                    let y = a[5].apply_inv(&q6, &a[4].apply_inv(&q5, y));
                    a[0].apply_inv(&q1, &(rg * y))
                };
                let w = w0 - r234(&p_o4);
                let y4 = r234(&x4);
                // phi: taken once for both elbow solutions (eager only: left
                // for later, q4 costs less as the angle of its own vector).
                let phi = self
                    .ur_q4
                    .filter(|_| EAGER)
                    .map(|_| a[3].angle_to(&y4).resolved());
                let q3s = roots_fixed(k3, c3 - 0.5 * w.norm_squared());
                for &(q3, elbow) in labelled(q3s, hint[2], s).as_slice() {
                    let v2 = (a[2].o - a[1].o) + a[2].apply(&q3, &(a[3].o - a[2].o));
                    let mut q2 = sp1(&a[1], &v2, &w, hint[1], s);
                    if EAGER {
                        q2 = q2.resolved();
                    }
                    let q4 = match (phi, self.ur_q4) {
                        (Some(phi), Some(signs)) => q4_by_difference(&phi, &q2, &q3, signs),
                        _ => a[3].angle_to(&a[2].apply_inv(&q3, &a[1].apply_inv(&q2, &y4))),
                    };
                    let branch = Branch::new(elbow, shoulder, wrist);
                    out.push(([q1, q2, q3, q4, q5, q6], branch));
                }
            }
        }
    }

    /// The spherical wrist's closed form; `e = goal T(0)^-1`.
    pub(super) fn spherical(&self, e: &Transform, hint: &[f64], out: &mut Found, s: &mut bool) {
        let a = &self.axes;
        let (sh, wc) = (&self.p_a, &self.p_b);
        let rg = e.rotation.matrix();
        let z = e.transform_point(&(*wc).into()).coords - sh;
        let ((_, _, c3), (_, _, c5)) = (self.t[0], self.t[1]);
        let (k3, k5) = (&self.fixed[0], &self.fixed[1]);
        let q3s = roots_fixed(k3, c3 - 0.5 * z.norm_squared());
        let h0z = a[0].h.dot(&z);
        let (rg_h6, rg_x6) = (rg * a[5].h, rg * a[5].x);
        for &(q3, elbow) in labelled(q3s, hint[2], s).as_slice() {
            let v = (a[2].o - sh) + a[2].apply(&q3, &(wc - a[2].o));
            let (a2, b2, c2) = sp4_terms(&a[0].h, &a[1].h, &v);
            for &(q2, shoulder) in labelled(roots(a2, b2, h0z - c2), hint[1], s).as_slice() {
                let q1 = sp1(&a[0], &a[1].apply(&q2, &v), &z, hint[0], s).resolved();
                // R_w y = (R_1 R_2 R_3)^T y.
                let rw = |y: &V3| {
                    let y = a[1].apply_inv(&q2, &a[0].apply_inv(&q1, y));
                    a[2].apply_inv(&q3, &y)
                };
                let (rw_h6, rw_x6) = (rw(&rg_h6), rw(&rg_x6));
                let q5s = roots_fixed(k5, a[3].h.dot(&rw_h6) - c5);
                for &(q5, wrist) in labelled(q5s, hint[4], s).as_slice() {
                    let r5_h6 = a[4].apply(&q5, &a[5].h);
                    let q4 = sp1(&a[3], &r5_h6, &rw_h6, hint[3], s);
                    let q6 = a[5].angle_to(&a[4].apply_inv(&q5, &a[3].apply_inv(&q4, &rw_x6)));
                    let branch = Branch::new(elbow, shoulder, wrist);
                    out.push(([q1, q2, q3, q4, q5, q6], branch));
                }
            }
        }
    }
}

/// `q4 = phi - (s2 q2 + s3 q3)` of [`Fast6::ur`] (`signs = (s2, s3)`):
/// the pair by the angle-sum and angle-difference formulas, the angle by
/// the same difference wrapped into `(-pi, pi]` (every angle given taken:
/// the eager form only).
#[inline]
fn q4_by_difference(phi: &Angle, q2: &Angle, q3: &Angle, (s2, s3): (f64, f64)) -> Angle {
    let (c2, sn2, c3, sn3) = (q2.c, s2 * q2.s, q3.c, s3 * q3.s);
    let (ca, sa) = (c2 * c3 - sn2 * sn3, sn2 * c3 + c2 * sn3);
    let (c, s) = (phi.c * ca + phi.s * sa, phi.s * ca - phi.c * sa);
    let mut q = phi.q - (s2 * q2.q + s3 * q3.q);
    // |q| < 3 pi + rounding: at most two turns off.
    for _ in 0..2 {
        if q > PI {
            q -= TAU;
        } else if q <= -PI {
            q += TAU;
        }
    }
    Angle::of_known(c, s, q)
}
