//! Closed forms of the 7R families recognised in [`seven_r`](mod@super::seven_r)
//! at a fixed value of the free parameter, in the product-of-exponentials
//! form `T(q) = E_1 ... E_7 T(0)` with the Paden-Kahan subproblems of
//! [`paden_kahan`](super::paden_kahan). The goal `g` (world frame) gives the
//! motion `M = g T(0)^-1` (rotation `R_M`).
//!
//! **SRS** (shoulder `S`, elbow point `E`, wrist centre `W`, all at
//! `q = 0`): the wrist centre goes to `W_g = M W`, at distance
//! `d = |W_g - S|` from the shoulder. `|R_4 (W - E) + (E - S)| = d` gives
//! `q4` (subproblem 3: *elbow*). The **swivel angle** `psi`: with
//! `u = (W_g - S) / d`, `r1` the unit part of axis 1 normal to `u` (of axis
//! 2 when `u` lies along axis 1) and `r2 = u x r1`, the elbow point lies at
//! `S + |E - S| (cos b u + sin b (cos psi r1 + sin psi r2))` (`b` the angle
//! at `S` of the triangle `S E W`): `psi = 0` puts the elbow on the side of
//! axis 1 (up for an upright base). The shoulder rotation
//! `R_123` maps the triangle `(E - S, R_4-moved W - S)` at `q = 0` onto the
//! goal's (its normal onto `(cos psi r1 + sin psi r2) x u`, so that an
//! elbow stretched straight still has its rotation about `u` set by `psi`);
//! `h_1 . R_2 h_3 = h_1 . R_123 h_3` gives `q2` (subproblem 4: *shoulder*),
//! `q1` (subproblem 1; free when axes 1 and 3 align, the shoulder
//! singularity) and `q3`; the wrist `R_567 = (R_123 R_4)^T R_M` gives `q6`
//! (subproblem 4: *wrist*), `q5` (free when axes 5 and 7 align) and `q7`.
//!
//! **Panda** at fixed `q7`: with `q7` fixed the arm is the 6R chain of
//! joints 1-6 with home `T_7 = E_7(q7) T(0)`. Reversed
//! (`T^-1 = E'_1(q6) ... E'_6(q1) T_7^-1`, axes `h'_k = -R h_{7-k}`,
//! points `o'_k = T_7^-1 o_{7-k}`), it is a 6R arm whose first two axes
//! meet (at `P`) and whose last three meet (at `S`): the spherical-wrist
//! closed form of [`six_r_solve`](super::six_r_solve) solves it. Its elbow
//! is `q4`, its shoulder label is the Panda's *wrist* (`q6`) and its wrist
//! label the Panda's *shoulder* (`q2`).
//!
//! Up to 8 solutions per free value, each polished by at most three Newton
//! steps when rounding leaves an FK error above `1e-13` (the free joint of
//! the Panda held, damped near singular Jacobians), and confirmed by FK (within
//! [`CONFIRM_TOLERANCE`] times the
//! scale); never NaN. Allocation-free.

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};

use super::paden_kahan::{angle_about, rot, sp3, sp4};
use super::seven_r::{Axes7, Family7};
use super::six_r::{Axes, FamilyName};
use super::six_r_solve::{
    confirms_at_scale, fk_error, labelled, sp1_or, spherical, Raw, CONFIRM_TOLERANCE,
};
use super::solution::Branch;
use super::subproblems::Few;
use crate::kinematics::task::{orientation_error, wrap_angle};
use crate::model::{Model, Transform};

/// One raw 7R solution: joint values (rad, wrapped to `(-pi, pi]`) and branch.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Raw7 {
    /// Joint values \[rad\].
    pub q: [f64; 7],
    /// Branch labels.
    pub branch: Branch,
}

/// Up to eight raw solutions at one free value and the singular flag.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RawSet7 {
    /// The FK-confirmed solutions.
    pub items: Few<Raw7, 8>,
    /// Whether a free angle (or the straight elbow) was met: the solutions
    /// then represent a continuum.
    pub singular: bool,
}

/// Every solution of `goal` at free value `free` (SRS: the swivel angle;
/// Panda: `q7`, rad), singular angles from `hint` (7 values), polished and
/// FK-confirmed.
pub fn solve7(axes: &Axes7, model: &Model, goal: &Transform, free: f64, hint: &[f64]) -> RawSet7 {
    let mut set = RawSet7::default();
    let mut found = Few::<Raw7, 8>::default();
    match axes.family {
        Family7::Srs => srs(axes, goal, free, hint, &mut found, &mut set.singular),
        Family7::Panda => panda(axes, goal, free, hint, &mut found, &mut set.singular),
    }
    let fixed = (axes.family == Family7::Panda).then_some(6);
    for raw in found.as_slice() {
        let mut raw = *raw;
        for x in raw.q.iter_mut() {
            *x = wrap_angle(*x);
        }
        if polish_confirm(axes, model, goal, &mut raw.q, fixed) {
            set.items.push(raw);
        }
    }
    set
}

/// The swivel frame `(u, r1, r2)` of a shoulder-to-wrist vector (module docs).
fn swivel_frame(axes: &Axes7, sw: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let u = sw.normalize();
    let mut r1 = axes.h[0] - u * u.dot(&axes.h[0]);
    if r1.norm() < 1e-9 {
        r1 = axes.h[1] - u * u.dot(&axes.h[1]);
    }
    let r1 = r1.normalize();
    (u, r1, u.cross(&r1))
}

/// The SRS swivel angle of configuration `q` (7 values, rad); 0 when the
/// wrist centre is at the shoulder.
pub fn srs_swivel_of(axes: &Axes7, q: &[f64]) -> f64 {
    let r123 = rot(&axes.h[0], q[0]) * rot(&axes.h[1], q[1]) * rot(&axes.h[2], q[2]);
    let r4 = rot(&axes.h[3], q[3]);
    let a1 = axes.e - axes.s;
    let sw = r123 * (a1 + r4 * (axes.w - axes.e));
    if sw.norm() < 1e-12 {
        return 0.0;
    }
    let (u, r1, r2) = swivel_frame(axes, &sw);
    let mut p = r123 * a1;
    p -= u * u.dot(&p);
    if p.norm() < 1e-9 * a1.norm() {
        // Straight elbow: the swivel is the direction of the plane normal.
        let n = r123 * orthonormal_z(&a1, &(a1 + r4 * (axes.w - axes.e)), &axes.h[3]);
        let pp = u.cross(&n);
        return pp.dot(&r2).atan2(pp.dot(&r1));
    }
    p.dot(&r2).atan2(p.dot(&r1))
}

/// The unit normal of the triangle `(a1, a2)` (sense of `a1 x a2`), the
/// part of `h4` normal to `a1` when they are aligned.
fn orthonormal_z(a1: &Vector3<f64>, a2: &Vector3<f64>, h4: &Vector3<f64>) -> Vector3<f64> {
    let n = a1.cross(a2);
    if n.norm() > 1e-12 * a1.norm() * a2.norm().max(1e-300) {
        return n.normalize();
    }
    let x = a1.normalize();
    (h4 - x * x.dot(h4)).normalize()
}

/// The rotation with columns `x`, `z x x`, `z` (`x`, `z` unit, orthogonal).
fn frame(x: &Vector3<f64>, z: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::from_columns(&[*x, z.cross(x), *z])
}

/// Below this sine of the angle between upper and lower arm, the elbow is
/// flagged straight (singular).
pub const ELBOW_FLAG: f64 = 1e-6;

/// The SRS closed form at swivel `psi` (module docs).
fn srs(a: &Axes7, goal: &Transform, psi: f64, hint: &[f64], out: &mut Few<Raw7, 8>, s: &mut bool) {
    let (h, sh) = (&a.h, a.s);
    let m = goal * a.home.inverse();
    let sw = m.transform_point(&a.w.into()).coords - sh;
    let d = sw.norm();
    if d < 1e-12 {
        return;
    }
    let (u, r1, r2) = swivel_frame(a, &sw);
    let (sn, cs) = psi.sin_cos();
    let p = r1 * cs + r2 * sn;
    let a1 = a.e - sh;
    let (l1, l2) = (a1.norm(), (a.w - a.e).norm());
    let cb = ((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d)).clamp(-1.0, 1.0);
    let sb = (1.0 - cb * cb).max(0.0).sqrt();
    let b1 = (u * cb + p * sb) * l1;
    let z_b = p.cross(&u);
    let fb = frame(&(b1 / l1), &z_b);
    let q4s = sp3(&h[3], &(a.w - a.e), &(sh - a.e), d);
    for &(q4, elbow) in labelled(q4s, hint[3], s).as_slice() {
        let r4 = rot(&h[3], q4);
        let a2 = a1 + r4 * (a.w - a.e);
        // The straight elbow is a double root of the distance equation,
        // found only to about sqrt(eps): flag within 1e-6.
        if a1.cross(&a2).norm() < ELBOW_FLAG * l1 * d {
            *s = true;
        }
        let fa = frame(&(a1 / l1), &orthonormal_z(&a1, &a2, &h[3]));
        let r123 = fb * fa.transpose();
        let rw = (r123 * r4.matrix()).transpose() * m.rotation.matrix();
        let q2s = sp4(&h[0], &h[1], &h[2], h[0].dot(&(r123 * h[2])));
        for &(q2, shoulder) in labelled(q2s, hint[1], s).as_slice() {
            let r2m = rot(&h[1], q2);
            let q1 = sp1_or(&h[0], &(r2m * h[2]), &(r123 * h[2]), hint[0], s);
            let r3 = (rot(&h[0], q1) * r2m).inverse().matrix() * r123;
            let q3 = angle_about(&h[2], &nalgebra::Rotation3::from_matrix_unchecked(r3));
            let q6s = sp4(&h[4], &h[5], &h[6], h[4].dot(&(rw * h[6])));
            for &(q6, wrist) in labelled(q6s, hint[5], s).as_slice() {
                let r6 = rot(&h[5], q6);
                let q5 = sp1_or(&h[4], &(r6 * h[6]), &(rw * h[6]), hint[4], s);
                let r7 = (rot(&h[4], q5) * r6).inverse().matrix() * rw;
                let q7 = angle_about(&h[6], &nalgebra::Rotation3::from_matrix_unchecked(r7));
                out.push(Raw7 {
                    q: [q1, q2, q3, q4, q5, q6, q7],
                    branch: Branch {
                        elbow,
                        shoulder,
                        wrist,
                    },
                });
            }
        }
    }
}

/// The Panda's closed form at `q7` (module docs): the reversed 6R chain.
fn panda(a: &Axes7, goal: &Transform, q7: f64, hint: &[f64], out: &mut Few<Raw7, 8>, s: &mut bool) {
    let r7 = rot(&a.h[6], q7);
    let e7 = Transform::from_parts((a.o[6] - r7 * a.o[6]).into(), r7);
    let home7 = e7 * a.home;
    let inv = home7.inverse();
    let mut h = [Vector3::zeros(); 6];
    let mut o = [Vector3::zeros(); 6];
    for k in 0..6 {
        h[k] = -(inv.rotation * a.h[5 - k]);
        o[k] = inv.transform_point(&a.o[5 - k].into()).coords;
    }
    let rev = Axes {
        h,
        o,
        home: inv,
        scale: a.scale,
        family: FamilyName::SphericalWrist,
        p_a: inv.transform_point(&a.w.into()).coords,
        p_b: inv.transform_point(&a.s.into()).coords,
    };
    let e = goal.inverse() * home7;
    let rhint = [hint[5], hint[4], hint[3], hint[2], hint[1], hint[0]];
    let mut found = Few::<Raw, 8>::default();
    spherical(&rev, &e, &rhint, &mut found, s);
    for r in found.as_slice() {
        let q = r.q;
        out.push(Raw7 {
            q: [q[5], q[4], q[3], q[2], q[1], q[0], q7],
            branch: Branch {
                elbow: r.branch.elbow,
                shoulder: r.branch.wrist,
                wrist: r.branch.shoulder,
            },
        });
    }
}

/// FK error below which a solution is not polished (m per metre of scale, rad).
const POLISHED: f64 = 1e-13;

/// Damping `lambda^2` of the polishing steps: singular values of the
/// Jacobian far below `1e-6` (a shoulder or wrist nearly aligned) take no
/// step, instead of a huge one.
const POLISH_DAMPING: f64 = 1e-12;

/// Confirms `q` by FK and, when the closed form's FK error exceeds
/// [`POLISHED`] (rounding near a singularity), polishes it first by up to
/// three damped least-squares Newton steps
/// `dq = J^T (J J^T + POLISH_DAMPING I)^-1 e` (the world-frame Jacobian of
/// the product of exponentials, the `fixed` joint's column zeroed), keeping
/// the best configuration met. Whether it is finite and within the
/// confirmation tolerance. One FK on the common path; allocation-free.
fn polish_confirm(
    axes: &Axes7,
    model: &Model,
    goal: &Transform,
    q: &mut [f64; 7],
    fixed: Option<usize>,
) -> bool {
    if q.iter().any(|x| !x.is_finite()) {
        return false;
    }
    let (mut best, mut best_err) = (*q, (f64::INFINITY, f64::INFINITY));
    for step in 0..=3 {
        let (at, dp, dr) = fk_error(model, goal, q);
        if q.iter().all(|x| x.is_finite())
            && dp / axes.scale + dr < best_err.0 / axes.scale + best_err.1
        {
            (best, best_err) = (*q, (dp, dr));
        }
        let polished = dp <= POLISHED * axes.scale && dr <= POLISHED;
        if polished || step == 3 || !newton_step(axes, goal, &at, q, fixed) {
            break;
        }
    }
    *q = best;
    best_err.0 <= CONFIRM_TOLERANCE * axes.scale && best_err.1 <= CONFIRM_TOLERANCE
}

/// One damped least-squares step on `q` from its tool pose `at`; `false`
/// when it fails (then `q` is unchanged).
fn newton_step(
    axes: &Axes7,
    goal: &Transform,
    at: &Transform,
    q: &mut [f64; 7],
    fixed: Option<usize>,
) -> bool {
    let ep = goal.translation.vector - at.translation.vector;
    let eo = orientation_error(at.rotation.matrix(), goal.rotation.matrix());
    let mut jac = SMatrix::<f64, 6, 7>::zeros();
    let mut e = Transform::identity();
    for (i, qi) in q.iter().enumerate() {
        let (h, o) = (
            e.rotation * axes.h[i],
            e.transform_point(&axes.o[i].into()).coords,
        );
        if fixed != Some(i) {
            jac.fixed_view_mut::<3, 1>(0, i)
                .copy_from(&h.cross(&(at.translation.vector - o)));
            jac.fixed_view_mut::<3, 1>(3, i).copy_from(&h);
        }
        let r = rot(&axes.h[i], *qi);
        e *= Transform::from_parts((axes.o[i] - r * axes.o[i]).into(), r);
    }
    let mut err = Vector6::zeros();
    err.fixed_rows_mut::<3>(0).copy_from(&ep);
    err.fixed_rows_mut::<3>(3).copy_from(&eo);
    let jjt: Matrix6<f64> = jac * jac.transpose() + Matrix6::identity() * POLISH_DAMPING;
    let Some(y) = jjt.lu().solve(&err) else {
        return false;
    };
    let dq = jac.transpose() * y;
    if dq.iter().any(|x| !x.is_finite()) {
        return false;
    }
    for (x, d) in q.iter_mut().zip(dq.iter()) {
        *x += d;
    }
    true
}

/// Whether FK of `q` reaches `goal` within the confirmation tolerance.
pub fn confirms(axes: &Axes7, model: &Model, goal: &Transform, q: &[f64; 7]) -> bool {
    confirms_at_scale(model, goal, q, axes.scale)
}

/// The range `[lo, hi]` of distances `|R(k, t) p - q|` over every `t`
/// (`k` unit; `p`, `q` from a point on the axis).
pub fn distance_range(k: &Vector3<f64>, p: &Vector3<f64>, q: &Vector3<f64>) -> (f64, f64) {
    let (pa, qa) = (k.dot(p), k.dot(q));
    let (pr, qr) = ((p - k * pa).norm(), (q - k * qa).norm());
    let along = pa - qa;
    ((pr - qr).hypot(along), (pr + qr).hypot(along))
}

/// Whether `goal` is out of reach for every free value: the distance of
/// the wrist point (SRS: `W`; Panda: `P`, on a circle as `q7` turns) from
/// the shoulder lies outside the range the elbow `q4` can make, by more
/// than `1e-9` times the scale.
pub fn wrist_out_of_reach(axes: &Axes7, goal: &Transform) -> bool {
    let m = goal * axes.home.inverse();
    let tol = 1e-9 * axes.scale;
    let (lo, hi) = distance_range(&axes.h[3], &(axes.w - axes.o[3]), &(axes.s - axes.o[3]));
    let (dlo, dhi) = match axes.family {
        Family7::Srs => {
            let d = (m.transform_point(&axes.w.into()).coords - axes.s).norm();
            (d, d)
        }
        Family7::Panda => {
            // P_g(q7) = M (o7 + R7(-q7) (P - o7)): a circle about M's axis 7.
            let k = m.rotation * axes.h[6];
            let c = m.transform_point(&axes.o[6].into()).coords;
            let pv = m.rotation * (axes.w - axes.o[6]);
            distance_range(&k, &pv, &(axes.s - c))
        }
    };
    dhi < lo - tol || dlo > hi + tol
}
