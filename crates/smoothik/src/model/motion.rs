//! A joint's frame in the world, `parent * origin * motion(value)`, computed
//! without forming the motion matrix: forward kinematics' inner step.
//!
//! A rotation about a coordinate axis (every DH joint turns about its `z`)
//! only mixes two columns of `parent * origin`; other axes use Rodrigues'
//! formula. The result equals `parent * origin * motion(value)` to rounding.

use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};

use super::{Joint, JointKind, Transform};

/// The coordinate axis a unit vector is, with its sign, if it is one exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum AxisKind {
    /// `±x`, `±y` or `±z`: the indices `(i, j)` of the two other axes in
    /// cyclic order (`(1, 2)` for `x`, `(2, 0)` for `y`, `(0, 1)` for `z`)
    /// and the sign (+1 or -1).
    Coordinate(usize, usize, f64),
    /// Any other unit vector.
    General,
}

impl AxisKind {
    /// The kind of unit vector `a`.
    pub(crate) fn of(a: &Vector3<f64>) -> AxisKind {
        for k in 0..3 {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            if a[i] == 0.0 && a[j] == 0.0 && a[k].abs() == 1.0 {
                return AxisKind::Coordinate(i, j, a[k]);
            }
        }
        AxisKind::General
    }
}

impl Joint {
    /// The pose of this joint's frame after its motion, given the pose
    /// `parent` of the previous joint's frame (after that joint's motion; the
    /// base for the first joint) and the joint value `value` (rad or m):
    /// `parent * origin * motion(value)`, in the frame `parent` is given in.
    #[inline]
    pub fn child_pose(&self, parent: &Transform, value: f64) -> Transform {
        let m = compose(parent, &self.origin);
        match self.kind {
            JointKind::Prismatic => {
                let t = m.translation.vector + m.rotation * (self.axis.into_inner() * value);
                Transform::from_parts(Translation3::from(t), m.rotation)
            }
            JointKind::Revolute => {
                let r = match self.axis_kind {
                    AxisKind::Coordinate(i, j, sign) => {
                        rotate_columns(m.rotation.matrix(), i, j, sign * value)
                    }
                    AxisKind::General => m.rotation * Rotation3::from_axis_angle(&self.axis, value),
                };
                Transform::from_parts(m.translation, r)
            }
        }
    }
}

/// `a * b`, written out: nalgebra's generic small-matrix product costs
/// several times the 36 multiply-adds.
#[inline]
pub(crate) fn compose(a: &Transform, b: &Transform) -> Transform {
    // Column-major storage: `m[j][i]` is row i, column j.
    let ra = &a.rotation.matrix().data.0;
    let rb = &b.rotation.matrix().data.0;
    let tb = &b.translation.vector.data.0[0];
    let mut r = [[0.0; 3]; 3];
    let mut t = a.translation.vector.data.0[0];
    for i in 0..3 {
        for j in 0..3 {
            r[j][i] = ra[0][i] * rb[j][0] + ra[1][i] * rb[j][1] + ra[2][i] * rb[j][2];
        }
        t[i] += ra[0][i] * tb[0] + ra[1][i] * tb[1] + ra[2][i] * tb[2];
    }
    Transform::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        Rotation3::from_matrix_unchecked(Matrix3::from_data(nalgebra::ArrayStorage(r))),
    )
}

/// `r * R_k(angle)` for a rotation about coordinate axis `k` (0 = x, 1 = y,
/// 2 = z) whose other axes are `(i, j)` in cyclic order: column `k` is
/// kept, columns `i` and `j` are rotated into each other.
#[inline]
fn rotate_columns(r: &Matrix3<f64>, i: usize, j: usize, angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    let mut out = r.data.0;
    let (ci, cj) = (out[i], out[j]);
    for row in 0..3 {
        out[i][row] = ci[row] * c + cj[row] * s;
        out[j][row] = cj[row] * c - ci[row] * s;
    }
    Rotation3::from_matrix_unchecked(Matrix3::from_data(nalgebra::ArrayStorage(out)))
}

#[cfg(test)]
mod tests {
    use nalgebra::{Unit, Vector3};

    use super::AxisKind;
    use crate::model::transform::{rot_x, rpy, translation};
    use crate::model::{Joint, JointKind, Transform};

    fn joint(kind: JointKind, axis: Vector3<f64>) -> Joint {
        let axis = Unit::new_normalize(axis);
        Joint {
            name: "j".into(),
            kind,
            origin: translation(0.1, -0.2, 0.3) * rot_x(0.4),
            axis,
            variable: 0,
            multiplier: 1.0,
            offset: 0.0,
            axis_kind: AxisKind::of(&axis),
        }
    }

    #[test]
    fn child_pose_equals_the_product_for_every_axis_kind() {
        let parent =
            Transform::from_parts(translation(0.5, 0.1, -0.3).translation, rpy(0.3, -1.1, 2.0));
        let axes = [
            Vector3::x(),
            -Vector3::x(),
            Vector3::y(),
            -Vector3::y(),
            Vector3::z(),
            -Vector3::z(),
            Vector3::new(0.3, -0.4, 0.5),
        ];
        for kind in [JointKind::Revolute, JointKind::Prismatic] {
            for axis in axes {
                let j = joint(kind, axis);
                for value in [-2.5, 0.0, 0.7, 3.1] {
                    let expected = parent * j.origin * j.motion(value);
                    let got = j.child_pose(&parent, value);
                    let diff = (expected.to_homogeneous() - got.to_homogeneous())
                        .abs()
                        .max();
                    assert!(diff < 1e-14, "{kind:?} {axis:?} {value}: {diff}");
                }
            }
        }
    }
}
