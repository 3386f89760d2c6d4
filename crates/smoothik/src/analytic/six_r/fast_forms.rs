//! The equations of the fast 6R closed forms ([`Fast6`]): those of
//! [`solve`](super::solve) (see there for their derivation and
//! branch labels), with every rotation applied to vectors through
//! [`Axis::apply`] / [`Axis::apply_inv`] on `(cos, sin)` pairs, so that no
//! rotation matrix is built and no `sin`/`cos` is called. An angle known to
//! close a rotation about an axis (UR: `q4`; spherical wrist: `q6`) is read
//! off the image of the axis's unit normal `x`: `R_4 x = R_3^T R_2^T R_234 x`.

use nalgebra::Vector3;

use super::fast::{labelled, roots, roots_fixed, sp1, sp4_terms, Fast6, Found};
use crate::analytic::solution::Branch;
use crate::model::Transform;

type V3 = Vector3<f64>;

impl Fast6 {
    /// The UR family's closed form; `e = goal T(0)^-1`.
    pub(super) fn ur(&self, e: &Transform, hint: &[f64], out: &mut Found, s: &mut bool) {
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
                let q3s = roots_fixed(k3, c3 - 0.5 * w.norm_squared());
                for &(q3, elbow) in labelled(q3s, hint[2], s).as_slice() {
                    let v2 = (a[2].o - a[1].o) + a[2].apply(&q3, &(a[3].o - a[2].o));
                    let q2 = sp1(&a[1], &v2, &w, hint[1], s);
                    let q4 = a[3].angle_to(&a[2].apply_inv(&q3, &a[1].apply_inv(&q2, &y4)));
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
