//! The product of exponentials of [`Fast6`](super::fast::Fast6) in joint
//! frames, the form its FK confirmations are computed in: with `P_i` the
//! rotation whose columns are axis `i`'s unit normal `x_i`, `h_i x x_i`
//! and `h_i`, the rotation by `q_i` about axis `i` through `o_i` is
//! `E_i = T(o_i) P_i R_z(q_i) P_i^T T(-o_i)`, so that
//!
//! `T(q) = E_1 ... E_6 T(0) = F R_z(q_1) C_1 R_z(q_2) C_2 ... R_z(q_6) C_6`
//!
//! with the constant motions `F = T(o_1) P_1`,
//! `C_i = P_i^T T(o_{i+1} - o_i) P_{i+1}` (`i < 6`) and
//! `C_6 = P_6^T T(-o_6) T(0)`. Each joint then costs a turn about the
//! frame's own `z` (two columns mixed by the joint's `(cos, sin)`) and one
//! composition, instead of building `R_i` by Rodrigues' formula and
//! multiplying. Equal to the model's FK to 1e-12
//! (`tests/analytic_six_r_fast.rs`).

use nalgebra::{Matrix3, Vector3};

use super::axis::{Angle, Axis};
use crate::model::Transform;

type V3 = Vector3<f64>;
type M3 = Matrix3<f64>;

/// A rigid motion `x -> r x + t` (world frame, m).
#[derive(Debug, Clone, Copy)]
pub(super) struct Motion {
    r: M3,
    t: V3,
}

impl Motion {
    /// The identity.
    pub(super) const IDENTITY: Motion = Motion {
        r: M3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        t: V3::new(0.0, 0.0, 0.0),
    };

    fn of(pose: &Transform) -> Motion {
        Motion {
            r: *pose.rotation.matrix(),
            t: pose.translation.vector,
        }
    }

    /// `self * other`.
    #[inline]
    pub(super) fn compose(&self, other: &Motion) -> Motion {
        Motion {
            r: self.r * other.r,
            t: self.t + self.r * other.t,
        }
    }

    /// `self * R_z(a)`: the columns `x` and `y` turned by `a` about `z`.
    #[inline]
    fn turn(&self, a: &Angle) -> Motion {
        let (x, y) = (self.r.column(0), self.r.column(1));
        let (nx, ny) = (x * a.c + y * a.s, y * a.c - x * a.s);
        let mut r = self.r;
        r.set_column(0, &nx);
        r.set_column(1, &ny);
        Motion { r, t: self.t }
    }

    /// The position (m) and the rotation matrix.
    pub(super) fn parts(&self) -> (&V3, &M3) {
        (&self.t, &self.r)
    }

    /// As a transform (the rotation taken as it is).
    pub(super) fn to_transform(self) -> Transform {
        Transform::from_parts(
            self.t.into(),
            nalgebra::Rotation3::from_matrix_unchecked(self.r),
        )
    }
}

/// The constant motions `F` and `C_1 ... C_6` of a 6R arm (module docs).
#[derive(Debug, Clone)]
pub(super) struct Chain {
    first: Motion,
    links: [Motion; 6],
}

impl Chain {
    /// The chain of the axes `axes` (world frame at `q = 0`) and the tool
    /// pose `home` at `q = 0`.
    pub(super) fn new(axes: &[Axis; 6], home: &Transform) -> Chain {
        let p: [M3; 6] = std::array::from_fn(|i| {
            let a = &axes[i];
            M3::from_columns(&[a.x, a.h.cross(&a.x), a.h])
        });
        let links = std::array::from_fn(|i| {
            let pt = p[i].transpose();
            if i < 5 {
                Motion {
                    r: pt * p[i + 1],
                    t: pt * (axes[i + 1].o - axes[i].o),
                }
            } else {
                Motion {
                    r: pt,
                    t: -(pt * axes[i].o),
                }
                .compose(&Motion::of(home))
            }
        });
        Chain {
            first: Motion {
                r: p[0],
                t: axes[0].o,
            },
            links,
        }
    }

    /// `F`, the motion before joint 1.
    pub(super) fn first(&self) -> Motion {
        self.first
    }

    /// The motion after joint `k` (0-based) and its link `C_{k+1}`, from
    /// `before`, the motion up to joint `k`: `before R_z(a) C_{k+1}`.
    #[inline]
    pub(super) fn step(&self, before: &Motion, k: usize, a: &Angle) -> Motion {
        before.turn(a).compose(&self.links[k])
    }

    /// The tool pose (world frame) of the angles `a` (with their cosines
    /// and sines).
    pub(super) fn fk(&self, a: &[Angle; 6]) -> Transform {
        (0..6)
            .fold(self.first, |m, k| self.step(&m, k, &a[k]))
            .to_transform()
    }
}
