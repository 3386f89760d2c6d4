//! A joint's frame in the world, `parent * origin * motion(value)`, computed
//! without forming the motion matrix: forward kinematics' inner step.
//!
//! A rotation about a coordinate axis (every DH joint turns about its `z`)
//! only mixes two columns of `parent * origin`; other axes use Rodrigues'
//! formula. An origin whose rotation is a signed permutation (every DH
//! twist of 0 or ±pi/2, every URDF `rpy` of quarter turns) places the
//! columns of `parent` instead of multiplying by them. The result equals
//! `parent * origin * motion(value)` to rounding.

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

/// Entries of an origin rotation within this of 0 or ±1 count as exactly
/// 0 or ±1 ([`OriginKind::of`]): `cos(pi/2)` is 6.1e-17 in `f64`, and
/// placing columns instead of multiplying moves each entry of the product
/// by at most this much (the product's own rounding is of the same size).
const PERMUTATION_TOL: f64 = 1e-15;

/// Whether a joint origin's rotation is a signed permutation of the axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum OriginKind {
    /// Column `c` of the rotation is `sign * e_row` for `(row, sign)` at `c`.
    Permutation([(usize, f64); 3]),
    /// Any other rotation.
    General,
}

impl OriginKind {
    /// The kind of the rotation of `origin`.
    pub(crate) fn of(origin: &Transform) -> OriginKind {
        let m = origin.rotation.matrix();
        let mut columns = [(0, 0.0); 3];
        let mut used = [false; 3];
        for (c, column) in columns.iter_mut().enumerate() {
            let Some(row) = (0..3).find(|&r| (m[(r, c)].abs() - 1.0).abs() <= PERMUTATION_TOL)
            else {
                return OriginKind::General;
            };
            let rest_zero = (0..3).all(|r| r == row || m[(r, c)].abs() <= PERMUTATION_TOL);
            if !rest_zero || used[row] {
                return OriginKind::General;
            }
            used[row] = true;
            *column = (row, m[(row, c)].signum());
        }
        OriginKind::Permutation(columns)
    }
}

impl Joint {
    /// The pose of this joint's frame after its motion, given the pose
    /// `parent` of the previous joint's frame (after that joint's motion; the
    /// base for the first joint) and the joint value `value` (rad or m):
    /// `parent * origin * motion(value)`, in the frame `parent` is given in.
    #[inline(always)]
    pub fn child_pose(&self, parent: &Transform, value: f64) -> Transform {
        if let (
            JointKind::Revolute,
            OriginKind::Permutation(columns),
            AxisKind::Coordinate(i, _, sign),
        ) = (self.kind, self.origin_kind, self.axis_kind)
        {
            // Every DH joint, and most URDF joints: the columns placed and
            // turned with indices known to the compiler.
            let turn = (sign * value).sin_cos();
            return match i {
                1 => turn_placed::<1, 2, 0>(parent, &self.origin, &columns, turn),
                2 => turn_placed::<2, 0, 1>(parent, &self.origin, &columns, turn),
                _ => turn_placed::<0, 1, 2>(parent, &self.origin, &columns, turn),
            };
        }
        let m = match self.origin_kind {
            OriginKind::Permutation(columns) => place_columns(parent, &self.origin, &columns),
            OriginKind::General => compose(parent, &self.origin),
        };
        match self.kind {
            JointKind::Prismatic => {
                let t = m.translation.vector + m.rotation * (self.axis.into_inner() * value);
                Transform::from_parts(Translation3::from(t), m.rotation)
            }
            JointKind::Revolute => {
                let r = match self.axis_kind {
                    AxisKind::Coordinate(i, j, sign) => {
                        rotate_columns(m.rotation.matrix(), i, j, (sign * value).sin_cos())
                    }
                    AxisKind::General => m.rotation * Rotation3::from_axis_angle(&self.axis, value),
                };
                Transform::from_parts(m.translation, r)
            }
        }
    }
}

/// How the tool pose follows the last joint frame's: the flange placed
/// (a signed permutation, [`OriginKind`]) or multiplied, then the tool
/// multiplied unless it is the identity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct End {
    flange: OriginKind,
    tool_is_identity: bool,
}

impl End {
    /// The end of a chain with `flange` and `tool`.
    pub(crate) fn of(flange: &Transform, tool: &Transform) -> End {
        End {
            flange: OriginKind::of(flange),
            tool_is_identity: *tool == Transform::identity(),
        }
    }

    /// `last * flange * tool`.
    #[inline]
    pub(crate) fn after(
        &self,
        last: &Transform,
        flange: &Transform,
        tool: &Transform,
    ) -> Transform {
        let at_flange = match self.flange {
            OriginKind::Permutation(columns) => place_columns(last, flange, &columns),
            OriginKind::General => compose(last, flange),
        };
        if self.tool_is_identity {
            at_flange
        } else {
            compose(&at_flange, tool)
        }
    }
}

/// `a * b * R_k(angle)` for `b` whose rotation is the signed permutation
/// `columns` and the coordinate axis `K` with the others `(I, J)` in cyclic
/// order, given `(sin, cos)` of the angle: [`place_columns`] then
/// [`rotate_columns`], the same arithmetic, with the turned columns'
/// indices constant.
#[inline(always)]
fn turn_placed<const I: usize, const J: usize, const K: usize>(
    a: &Transform,
    b: &Transform,
    columns: &[(usize, f64); 3],
    (s, c): (f64, f64),
) -> Transform {
    let ra = &a.rotation.matrix().data.0;
    let tb = &b.translation.vector.data.0[0];
    let mut t = a.translation.vector.data.0[0];
    for (i, ti) in t.iter_mut().enumerate() {
        *ti += ra[0][i] * tb[0] + ra[1][i] * tb[1] + ra[2][i] * tb[2];
    }
    let placed = |k: usize| {
        let (row, sign) = columns[k];
        ra[row].map(|x| sign * x)
    };
    let (ci, cj) = (placed(I), placed(J));
    let mut r = [[0.0; 3]; 3];
    r[K] = placed(K);
    r[I] = std::array::from_fn(|row| ci[row] * c + cj[row] * s);
    r[J] = std::array::from_fn(|row| cj[row] * c - ci[row] * s);
    Transform::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        Rotation3::from_matrix_unchecked(Matrix3::from_data(nalgebra::ArrayStorage(r))),
    )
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

/// `a * b` for `b` whose rotation is the signed permutation `columns`
/// ([`OriginKind::Permutation`]): column `c` of the product's rotation is
/// `sign * (column row of a)`; the translation is `a`'s plus `a`'s rotation
/// of `b`'s.
#[inline]
fn place_columns(a: &Transform, b: &Transform, columns: &[(usize, f64); 3]) -> Transform {
    let ra = &a.rotation.matrix().data.0;
    let tb = &b.translation.vector.data.0[0];
    let mut t = a.translation.vector.data.0[0];
    for (i, ti) in t.iter_mut().enumerate() {
        *ti += ra[0][i] * tb[0] + ra[1][i] * tb[1] + ra[2][i] * tb[2];
    }
    let r = columns.map(|(row, sign)| ra[row].map(|x| sign * x));
    Transform::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        Rotation3::from_matrix_unchecked(Matrix3::from_data(nalgebra::ArrayStorage(r))),
    )
}

/// `r * R_k(angle)` for a rotation about coordinate axis `k` (0 = x, 1 = y,
/// 2 = z) whose other axes are `(i, j)` in cyclic order, given `(sin, cos)`
/// of the angle: column `k` is kept, columns `i` and `j` are rotated into
/// each other.
#[inline]
fn rotate_columns(r: &Matrix3<f64>, i: usize, j: usize, (s, c): (f64, f64)) -> Rotation3<f64> {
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

    use super::{AxisKind, End, OriginKind};
    use crate::model::transform::{rot_x, rpy, translation};
    use crate::model::{Joint, JointKind, Transform};

    fn joint_at(kind: JointKind, axis: Vector3<f64>, origin: Transform) -> Joint {
        let axis = Unit::new_normalize(axis);
        Joint {
            name: "j".into(),
            kind,
            origin,
            axis,
            variable: 0,
            multiplier: 1.0,
            offset: 0.0,
            axis_kind: AxisKind::of(&axis),
            origin_kind: OriginKind::of(&origin),
        }
    }

    fn joint(kind: JointKind, axis: Vector3<f64>) -> Joint {
        joint_at(kind, axis, translation(0.1, -0.2, 0.3) * rot_x(0.4))
    }

    /// Every signed permutation of the axes (the 48 rotations and
    /// reflections of the cube, quarter-turn `rpy` and DH twists among them)
    /// is placed, not multiplied, and the pose still equals the product;
    /// other rotations are general.
    #[test]
    fn permuted_origins_are_placed_and_equal_the_product() {
        let parent = parent();
        let quarter = std::f64::consts::FRAC_PI_2;
        let mut placed = 0;
        for (r, p, y) in grid3([-2.0, -1.0, 0.0, 1.0, 2.0]) {
            let origin = Transform::from_parts(
                translation(0.1, -0.2, 0.3).translation,
                rpy(r * quarter, p * quarter, y * quarter),
            );
            for axis in [
                Vector3::z(),
                -Vector3::x(),
                Vector3::y(),
                Vector3::new(0.3, -0.4, 0.5),
            ] {
                let j = joint_at(JointKind::Revolute, axis, origin);
                placed += usize::from(matches!(j.origin_kind, OriginKind::Permutation(_)));
                for value in [-2.5, 0.0, 0.7] {
                    let expected = parent * j.origin * j.motion(value);
                    let diff = (expected.to_homogeneous()
                        - j.child_pose(&parent, value).to_homogeneous())
                    .abs()
                    .max();
                    assert!(diff < 1e-14, "rpy {r} {p} {y} axis {axis:?}: {diff}");
                }
            }
        }
        assert_eq!(placed, 4 * 125, "every quarter-turn rpy is a permutation");
        let tilted =
            Transform::from_parts(translation(0.0, 0.0, 0.0).translation, rpy(1e-9, 0.0, 0.0));
        assert_eq!(OriginKind::of(&tilted), OriginKind::General);
    }

    /// The tool pose after the last joint frame equals `last * flange *
    /// tool` for placed and general flanges, with and without a tool.
    #[test]
    fn end_equals_the_product() {
        let last = parent();
        let quarter = std::f64::consts::FRAC_PI_2;
        let flanges = [
            translation(0.0, 0.0, 0.107),
            Transform::from_parts(
                translation(0.1, 0.0, -0.2).translation,
                rpy(quarter, 0.0, -quarter),
            ),
            Transform::from_parts(translation(0.1, 0.3, 0.2).translation, rpy(0.2, -0.7, 1.1)),
        ];
        let tools = [
            Transform::identity(),
            Transform::from_parts(translation(0.0, 0.05, 0.1).translation, rpy(0.0, 0.4, 0.0)),
        ];
        for flange in flanges {
            for tool in tools {
                let end = End::of(&flange, &tool);
                let diff = ((last * flange * tool).to_homogeneous()
                    - end.after(&last, &flange, &tool).to_homogeneous())
                .abs()
                .max();
                assert!(diff < 1e-15, "{flange:?} {tool:?}: {diff}");
            }
        }
        assert_eq!(End::of(&flanges[2], &tools[0]).flange, OriginKind::General);
    }

    /// A parent pose with no special structure.
    fn parent() -> Transform {
        Transform::from_parts(translation(0.5, 0.1, -0.3).translation, rpy(0.3, -1.1, 2.0))
    }

    /// Every triple of values of `v`.
    fn grid3(v: [f64; 5]) -> impl Iterator<Item = (f64, f64, f64)> {
        v.into_iter().flat_map(move |a| {
            v.into_iter()
                .flat_map(move |b| v.into_iter().map(move |c| (a, b, c)))
        })
    }

    #[test]
    fn child_pose_equals_the_product_for_every_axis_kind() {
        let parent = parent();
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
