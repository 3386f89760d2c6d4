//! The angle and joint-axis types of [`Fast6`](super::fast::Fast6) and its
//! per-joint chain ([`super::chain`]): an angle with its cosine and sine,
//! and a joint axis that turns vectors without building a rotation.

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::kinematics::task::wrap_angle;

type V3 = Vector3<f64>;

/// An angle (rad, in `(-pi, pi]`) with its cosine and sine.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Angle {
    /// The angle \[rad\].
    pub q: f64,
    /// `cos q`.
    pub c: f64,
    /// `sin q`.
    pub s: f64,
}

impl Angle {
    /// `q` wrapped into `(-pi, pi]`, with its `sin_cos`: a free angle
    /// taken from the hint. Cold and out of line, so that the compiler does
    /// not compute it ahead of the branch that needs it (it did, at every
    /// root and subproblem of the closed forms: 8 `fmod` and `sin_cos` per
    /// UR5 pose, for the rare singular pose).
    #[cold]
    #[inline(never)]
    pub(super) fn of(q: f64) -> Angle {
        let q = wrap_angle(q);
        let (s, c) = q.sin_cos();
        Angle { q, c, s }
    }

    /// The angle of the direction `(c, s)` (any length, not zero).
    #[inline]
    pub(super) fn of_cs(c: f64, s: f64) -> Angle {
        let n = (c * c + s * s).sqrt();
        let q = s.atan2(c);
        Angle {
            q: if q == -PI { PI } else { q },
            c: c / n,
            s: s / n,
        }
    }
}

impl Angle {
    /// The direction `(c, s)` (any length, not zero) as [`Angle::of_cs`]
    /// makes its unit pair, its angle not yet taken (`q` NaN until
    /// [`Angle::resolved`]): the equations use only the pair, and `auto`'s
    /// nearest solution takes the `atan2` of a candidate's last angles only
    /// when the candidate can still be the nearest.
    #[inline]
    pub(super) fn of_cs_later(c: f64, s: f64) -> Angle {
        let n = (c * c + s * s).sqrt();
        Angle {
            q: f64::NAN,
            c: c / n,
            s: s / n,
        }
    }

    /// Whether `q` is still to be taken ([`Angle::of_cs_later`]).
    #[inline]
    pub(super) fn is_later(&self) -> bool {
        self.q.is_nan()
    }

    /// The angle with `q` taken (`atan2` of the unit pair, in `(-pi, pi]`)
    /// when it was left for later; itself otherwise.
    #[inline]
    pub(super) fn resolved(self) -> Angle {
        if !self.is_later() {
            return self;
        }
        let q = self.s.atan2(self.c);
        Angle {
            q: if q == -PI { PI } else { q },
            ..self
        }
    }

    /// The angle `q` (any value within a turn of `(-pi, pi]`, wrapped into
    /// it) of the direction `(c, s)` (any length, not zero), known without
    /// `atan2`: the unit pair as [`Angle::of_cs`] makes it.
    #[inline]
    pub(super) fn of_known(c: f64, s: f64, q: f64) -> Angle {
        let n = (c * c + s * s).sqrt();
        let q = if q > PI {
            q - 2.0 * PI
        } else if q <= -PI {
            q + 2.0 * PI
        } else {
            q
        };
        Angle {
            q,
            c: c / n,
            s: s / n,
        }
    }
}

/// One joint axis `h` (unit) through `o`, with a unit normal `x`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Axis {
    /// Unit direction (world, at `q = 0`).
    pub h: V3,
    /// A point on the axis (world, m).
    pub o: V3,
    /// A unit vector normal to `h`.
    pub x: V3,
}

impl Axis {
    pub(super) fn new(h: V3, o: V3) -> Axis {
        let x = h.cross(&V3::x());
        let x = if x.norm() < 0.5 { h.cross(&V3::y()) } else { x };
        Axis {
            h,
            o,
            x: x.normalize(),
        }
    }

    /// `R(a) v` without building `R`.
    #[inline]
    pub(super) fn apply(&self, a: &Angle, v: &V3) -> V3 {
        v * a.c + self.h.cross(v) * a.s + self.h * (self.h.dot(v) * (1.0 - a.c))
    }

    /// `R(a)^T v` without building `R`.
    #[inline]
    pub(super) fn apply_inv(&self, a: &Angle, v: &V3) -> V3 {
        v * a.c - self.h.cross(v) * a.s + self.h * (self.h.dot(v) * (1.0 - a.c))
    }

    /// The angle about the axis that turns `self.x` into (the part normal
    /// to the axis of) `v`, its `q` left for later ([`Angle::of_cs_later`]).
    #[inline]
    pub(super) fn angle_to(&self, v: &V3) -> Angle {
        Angle::of_cs_later(self.x.dot(v), self.h.dot(&self.x.cross(v)))
    }
}
