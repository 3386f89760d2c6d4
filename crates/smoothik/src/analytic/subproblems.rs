//! Shared sub-steps of the analytic solvers (thesis section 4): the one-angle
//! trigonometric equation, the two-link planar arm, the spherical wrist
//! (a z-y-z Euler decomposition) and the wrist-centre decoupling.
//!
//! Pure functions of numbers: no model, no allocation. Every function is
//! total: it returns no roots rather than NaN when the equation has none, and
//! takes a `hint` for the angle a singular configuration leaves free.

use nalgebra::{Matrix3, Vector3};

use crate::kinematics::task::wrap_angle;
use crate::model::Transform;

/// Relative slack for a root at the edge of existence: `|c| / r` up to
/// `1 + EDGE_TOLERANCE` is clamped to `±1` (a double root) instead of
/// rejected, so that goals exactly on a workspace boundary, which rounding
/// pushes a hair outside, still get their (degenerate) solution.
pub const EDGE_TOLERANCE: f64 = 1e-12;

/// Relative distance below `1` of `|c| / r` (or `|cos theta2|`) at which two
/// roots that rounding has split are merged into the double root.
pub const DOUBLE_ROOT_TOLERANCE: f64 = 1e-14;

/// Below this value of `sin(middle angle)` a z-y-z decomposition is singular
/// (first and last axes aligned) and the first angle is taken from the hint.
/// The rotation error this causes is at most this value \[rad\].
pub const SINGULAR_TOLERANCE: f64 = 1e-12;

/// Up to `N` values of a copyable type, without allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Few<T: Copy + Default, const N: usize> {
    items: [T; N],
    len: usize,
}

impl<T: Copy + Default, const N: usize> Default for Few<T, N> {
    fn default() -> Self {
        Few {
            items: [T::default(); N],
            len: 0,
        }
    }
}

impl<T: Copy + Default, const N: usize> Few<T, N> {
    /// Appends `item`; silently ignored when already full (never happens for
    /// the solvers, whose root counts are bounded by `N`).
    pub fn push(&mut self, item: T) {
        if self.len < N {
            self.items[self.len] = item;
            self.len += 1;
        }
    }

    /// The values held.
    pub fn as_slice(&self) -> &[T] {
        &self.items[..self.len]
    }

    /// The values held, mutable.
    pub fn as_mut_slice(&mut self) -> &mut [T] {
        &mut self.items[..self.len]
    }

    /// Keeps the first `len` values (no change when `len` is not smaller).
    pub fn truncate(&mut self, len: usize) {
        self.len = self.len.min(len);
    }

    /// Drops every value.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Number of values held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no value is held.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// The roots of `a cos x + b sin x = c` in `(-pi, pi]`: none, one (a double
/// root, the goal on a boundary), two, or every angle (`a = b = c = 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrigRoots {
    roots: Few<f64, 2>,
    every: bool,
}

impl TrigRoots {
    /// The isolated roots \[rad\], in `(-pi, pi]`; empty when there are none or
    /// when [`TrigRoots::every_angle`] holds.
    pub fn as_slice(&self) -> &[f64] {
        self.roots.as_slice()
    }

    /// Whether every angle solves the equation (`a = b = c = 0`): the
    /// caller picks one, usually its hint.
    pub fn every_angle(&self) -> bool {
        self.every
    }
}

/// Solves `a cos x + b sin x = c` for `x` \[rad\].
///
/// With `r = hypot(a, b)` and `psi = atan2(b, a)` the equation is
/// `r cos(x - psi) = c`, so `x = psi ± atan2(sqrt(r² - c²), c)`; `sqrt` is
/// taken as `sqrt((r - c)(r + c))` for accuracy near a double root. Returns
/// two roots for `|c| < r`, one for `|c| = r` (from `(1 -`
/// [`DOUBLE_ROOT_TOLERANCE`]`) r` to `(1 +` [`EDGE_TOLERANCE`]`) r`), none beyond, and every angle for `a = b = c = 0`. Never NaN.
pub fn trig_equation(a: f64, b: f64, c: f64) -> TrigRoots {
    let mut out = TrigRoots {
        roots: Few::default(),
        every: false,
    };
    let r = a.hypot(b);
    if !(r.is_finite() && c.is_finite()) {
        return out;
    }
    if r == 0.0 {
        out.every = c == 0.0;
        return out;
    }
    if c.abs() > r * (1.0 + EDGE_TOLERANCE) {
        return out;
    }
    let c = if c.abs() >= r * (1.0 - DOUBLE_ROOT_TOLERANCE) {
        r.copysign(c)
    } else {
        c
    };
    let psi = b.atan2(a);
    let half = ((r - c) * (r + c)).max(0.0).sqrt().atan2(c);
    if half == 0.0 || half == std::f64::consts::PI {
        out.roots.push(wrap_angle(psi + half));
    } else {
        out.roots.push(wrap_angle(psi - half));
        out.roots.push(wrap_angle(psi + half));
    }
    out
}

/// One solution of the two-link planar arm: the first joint angle, the
/// second (relative) joint angle \[rad\] and the elbow sign (`+1` when the
/// second angle is positive, `-1` otherwise).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TwoLink {
    /// Angle of the first link from the x axis \[rad\].
    pub theta1: f64,
    /// Angle of the second link relative to the first \[rad\].
    pub theta2: f64,
    /// `+1` or `-1`: the sign of `theta2` (the assembly mode).
    pub elbow: i8,
}

/// Two-link planar arm (thesis section 4.1.1, eq. (8)): the angles that put
/// the tip of links `l1`, `l2` \[m\] at `(px, py)` \[m\].
///
/// `cos theta2 = (px² + py² - l1² - l2²) / (2 l1 l2)` and
/// `theta1 = atan2(py, px) - atan2(l2 sin theta2, l1 + l2 cos theta2)`, the
/// solution of the thesis's 2x2 linear system. Two solutions (elbow `+1`
/// first), one on the boundary `|cos theta2| = 1`, none when unreachable.
/// When the target is at the first joint (`l1 = l2`, `p = 0`) `theta1` is
/// free and `hint` is used.
pub fn two_link_planar(px: f64, py: f64, l1: f64, l2: f64, hint: f64) -> Few<TwoLink, 2> {
    let mut out = Few::default();
    let denom = 2.0 * l1 * l2;
    if !(denom.abs() > 0.0 && px.is_finite() && py.is_finite()) {
        return out;
    }
    let c2 = (px * px + py * py - l1 * l1 - l2 * l2) / denom;
    if c2.abs() > 1.0 + EDGE_TOLERANCE {
        return out;
    }
    let c2 = if c2.abs() >= 1.0 - DOUBLE_ROOT_TOLERANCE {
        1f64.copysign(c2)
    } else {
        c2
    };
    let s2 = ((1.0 - c2) * (1.0 + c2)).sqrt();
    let signs: &[f64] = if s2 == 0.0 { &[1.0] } else { &[1.0, -1.0] };
    for &sign in signs {
        let s = sign * s2;
        let (kx, ky) = (l1 + l2 * c2, l2 * s);
        let theta1 = if px == 0.0 && py == 0.0 && kx == 0.0 && ky == 0.0 {
            hint
        } else {
            py.atan2(px) - ky.atan2(kx)
        };
        out.push(TwoLink {
            theta1: wrap_angle(theta1),
            theta2: s.atan2(c2),
            elbow: if sign > 0.0 { 1 } else { -1 },
        });
    }
    out
}

/// The z-y-z Euler angles `(t1, t2, t3)` with `R = Rz(t1) Ry(t2) Rz(t3)`,
/// both solutions: `epsilon = +1` first (`t2 in [0, pi]`), then
/// `epsilon = -1` (`t1 + pi, -t2, t3 + pi`), all wrapped into `(-pi, pi]`.
///
/// With `a = R e_z`: `t1 = atan2(eps a_y, eps a_x)`,
/// `t2 = atan2(eps sqrt(a_x² + a_y²), a_z)` (thesis section 4.2). The thesis
/// takes `t3 = atan2(eps s_z, -eps n_z)`; we take `t3` from the residual
/// rotation `(Rz(t1) Ry(t2))^T R = Rz(t3)` instead, which is equal away from
/// the singularity and stays exact near it. At the singularity
/// (`sqrt(a_x² + a_y²) <` [`SINGULAR_TOLERANCE`], `t2 = 0` or `pi`) only
/// `t1 ± t3` is determined: `t1 = hint` and `t3` takes the rest, so the
/// answer is a valid, consistent solution, never NaN.
pub fn zyz_angles(r: &Matrix3<f64>, hint: f64) -> [[f64; 3]; 2] {
    let (ax, ay, az) = (r[(0, 2)], r[(1, 2)], r[(2, 2)]);
    let s = ax.hypot(ay);
    let (c1, s1, t1) = if s > SINGULAR_TOLERANCE {
        (ax / s, ay / s, ay.atan2(ax))
    } else {
        (hint.cos(), hint.sin(), hint)
    };
    let t2 = s.atan2(az);
    // |a| = 1: (s, az) are (sin t2, cos t2) up to rounding.
    let (c2, s2) = (az, s);
    // Columns 0 and 1 of M = Rz(t1) Ry(t2), dotted with column 0 of R.
    let m0 = Vector3::new(c1 * c2, s1 * c2, -s2);
    let m1 = Vector3::new(-s1, c1, 0.0);
    let r0 = r.column(0);
    let t3 = m1.dot(&r0).atan2(m0.dot(&r0));
    let pi = std::f64::consts::PI;
    [
        [wrap_angle(t1), t2, wrap_angle(t3)],
        [wrap_angle(t1 + pi), -t2, wrap_angle(t3 + pi)],
    ]
}

/// Spherical wrist of thesis section 4.2: the joint angles
/// `(theta_i, theta_{i+1}, theta_{i+2})` of a wrist with the DH rows
/// `(0, -pi/2, d_i)`, `(0, pi/2, 0)`, `(0, 0, d_{i+2})` whose rotation is
/// `r` (the wrist frame `i+2` in frame `i-1`), both solutions `epsilon = ±1`.
///
/// Such a wrist's rotation is `Rz(theta_i) Rx(-pi/2) Rz(theta_{i+1}) Rx(pi/2)
/// Rz(theta_{i+2}) = Rz(theta_i) Ry(theta_{i+1}) Rz(theta_{i+2})`, so this is
/// [`zyz_angles`], with the same treatment of the singularity
/// `theta_{i+1} = 0` (`theta_i = hint`).
pub fn spherical_wrist(r: &Matrix3<f64>, hint: f64) -> [[f64; 3]; 2] {
    zyz_angles(r, hint)
}

/// Wrist-centre decoupling (thesis sections 4.2 and 4.4.3):
/// `P_w = P_e - d z_e`, the point `d` \[m\] behind the goal's origin along its
/// z axis, in the goal's frame of expression.
pub fn wrist_centre(goal: &Transform, d: f64) -> Vector3<f64> {
    goal.translation.vector - d * goal.rotation.matrix().column(2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    fn zyz(t: [f64; 3]) -> Matrix3<f64> {
        (Rotation3::from_axis_angle(&Vector3::z_axis(), t[0])
            * Rotation3::from_axis_angle(&Vector3::y_axis(), t[1])
            * Rotation3::from_axis_angle(&Vector3::z_axis(), t[2]))
        .into_inner()
    }

    #[test]
    fn trig_equation_roots_satisfy_it_and_edges_are_single() {
        for &(a, b, c) in &[(1.0, 2.0, 0.5), (-0.3, 0.1, 0.2), (0.0, 1.0, -0.9)] {
            let roots = trig_equation(a, b, c);
            assert_eq!(roots.as_slice().len(), 2);
            for &x in roots.as_slice() {
                assert!((a * x.cos() + b * x.sin() - c).abs() < 1e-14);
            }
        }
        let r = 2f64.hypot(1.0);
        assert_eq!(
            trig_equation(2.0, 1.0, r * (1.0 + 1e-14)).as_slice().len(),
            1
        );
        assert!(trig_equation(2.0, 1.0, r * 1.001).as_slice().is_empty());
        assert!(trig_equation(0.0, 0.0, 0.0).every_angle());
        assert!(trig_equation(0.0, 0.0, 1.0).as_slice().is_empty());
        assert!(trig_equation(f64::NAN, 0.0, 1.0).as_slice().is_empty());
    }

    #[test]
    fn zyz_recovers_the_rotation_including_the_singularity() {
        for t in [
            [0.3, 1.1, -2.0],
            [2.9, 0.0, 1.0],
            [-1.0, std::f64::consts::PI, 0.4],
        ] {
            let r = zyz(t);
            for sol in zyz_angles(&r, 0.7) {
                assert!((zyz(sol) - r).abs().max() < 1e-14, "{sol:?} for {t:?}");
            }
        }
        let sol = zyz_angles(&zyz([0.0, 0.0, 1.0]), 0.25);
        assert_eq!(sol[0][0], 0.25);
    }

    #[test]
    fn two_link_reaches_and_boundary_gives_one() {
        let sols = two_link_planar(0.5, 0.2, 0.4, 0.3, 0.0);
        assert_eq!(sols.len(), 2);
        for s in sols.as_slice() {
            let x = 0.4 * s.theta1.cos() + 0.3 * (s.theta1 + s.theta2).cos();
            let y = 0.4 * s.theta1.sin() + 0.3 * (s.theta1 + s.theta2).sin();
            assert!((x - 0.5).abs() < 1e-14 && (y - 0.2).abs() < 1e-14);
        }
        assert_eq!(two_link_planar(0.7, 0.0, 0.4, 0.3, 0.0).len(), 1);
        assert!(two_link_planar(0.8, 0.0, 0.4, 0.3, 0.0).is_empty());
        assert_eq!(
            two_link_planar(0.0, 0.0, 0.3, 0.3, 0.5).as_slice()[0].theta1,
            0.5
        );
    }
}
