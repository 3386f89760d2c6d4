//! Frames of bodies, frames, geoms and sites: `pos` and one of `quat`,
//! `axisangle`, `euler`, `xyaxes` or `zaxis`, resolved as MuJoCo's
//! `ResolveOrientation` (user_objects.cc) does.
//!
//! - `quat="w x y z"` (default `1 0 0 0`), normalised; zero is an error.
//! - `axisangle="x y z a"`: the axis normalised, the angle in the unit of
//!   `<compiler angle>`.
//! - `euler="a b c"` (angle unit as above): three rotations about the axes
//!   of `<compiler eulerseq>`, a lower-case axis rotating with the frame
//!   (post-multiplied), an upper-case one fixed in the parent frame
//!   (pre-multiplied).
//! - `xyaxes="x1 x2 x3 y1 y2 y3"`: x normalised, y made orthogonal to it and
//!   normalised, z = x × y.
//! - `zaxis="x y z"`: the smallest rotation taking (0, 0, 1) to the vector.
//!
//! Two of them on one element is an error. The form written last wins: the
//! element's own, else its class's (the nearest class that writes one), as
//! MuJoCo 4.0.0 resolves them (checked against it: a class's `euler` and an
//! element's `quat` give the `quat`).

use nalgebra::{Quaternion, Translation3, UnitQuaternion, Vector3};

use super::attrs::Attrs;
use super::compiler::Compiler;
use crate::error::Result;
use crate::model::Transform;

/// MuJoCo's `mjEPS`: vectors shorter than this are "too small".
const EPS: f64 = 1e-14;

const FORMS: &[&str] = &["quat", "axisangle", "xyaxes", "zaxis", "euler"];

/// The rotation an element's attributes give.
pub(super) fn rotation(attrs: &Attrs<'_>, compiler: &Compiler) -> Result<UnitQuaternion<f64>> {
    let own = attrs.element();
    let written = FORMS.iter().filter(|a| own.attr(a).is_some()).count();
    if written > 1 {
        return Err(attrs.error("has more than one of quat, axisangle, xyaxes, zaxis, euler"));
    }
    let fail = |what: &str| attrs.error(format!("orientation: {what}"));
    let q = match attrs.last_of(FORMS) {
        None => Quaternion::new(1.0, 0.0, 0.0, 0.0),
        Some("quat") => {
            let [w, x, y, z] = attrs.floats::<4>("quat", [1.0, 0.0, 0.0, 0.0], true)?;
            if w == 0.0 && x == 0.0 && y == 0.0 && z == 0.0 {
                return Err(fail("a zero quaternion is not allowed"));
            }
            Quaternion::new(w, x, y, z)
        }
        Some("axisangle") => {
            let [x, y, z, a] = attrs.floats::<4>("axisangle", [0.0; 4], false)?;
            let axis = unit(Vector3::new(x, y, z)).ok_or_else(|| fail("axisangle too small"))?;
            let half = compiler.angle(a) / 2.0;
            Quaternion::from_parts(half.cos(), axis * half.sin())
        }
        Some("xyaxes") => {
            let v = attrs.floats::<6>("xyaxes", [0.0; 6], false)?;
            xyaxes(v).ok_or_else(|| fail("xyaxes too small or parallel"))?
        }
        Some("zaxis") => {
            let [x, y, z] = attrs.floats::<3>("zaxis", [0.0; 3], false)?;
            let axis = unit(Vector3::new(x, y, z)).ok_or_else(|| fail("zaxis too small"))?;
            z_to_quat(axis)
        }
        Some(_) => {
            let angles = attrs.floats::<3>("euler", [0.0; 3], false)?;
            euler(angles.map(|a| compiler.angle(a)), compiler.eulerseq)
        }
    };
    let norm = q.norm();
    if !norm.is_finite() {
        return Err(fail("the rotation is not finite"));
    }
    Ok(UnitQuaternion::new_normalize(q))
}

/// The pose an element's `pos` and orientation give, in its parent frame.
pub(super) fn pose(attrs: &Attrs<'_>, compiler: &Compiler) -> Result<Transform> {
    let pos = finite(attrs, "pos", attrs.floats::<3>("pos", [0.0; 3], false)?)?;
    let rotation = rotation(attrs, compiler)?;
    Ok(Transform::from_parts(
        Translation3::new(pos[0], pos[1], pos[2]),
        rotation.to_rotation_matrix(),
    ))
}

/// `values`, or an error naming attribute `name` if one is not finite.
pub(super) fn finite<const N: usize>(
    attrs: &Attrs<'_>,
    name: &str,
    values: [f64; N],
) -> Result<[f64; N]> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(values)
    } else {
        Err(attrs.error(format!("attribute {name} must be finite, got {values:?}")))
    }
}

fn unit(v: Vector3<f64>) -> Option<Vector3<f64>> {
    let n = v.norm();
    (n >= EPS && n.is_finite()).then(|| v / n)
}

/// The rotation with the given x and y axes (y orthogonalised), as a quaternion.
fn xyaxes(v: [f64; 6]) -> Option<Quaternion<f64>> {
    let x = unit(Vector3::new(v[0], v[1], v[2]))?;
    let y = Vector3::new(v[3], v[4], v[5]);
    let y = unit(y - x * x.dot(&y))?;
    let z = unit(x.cross(&y))?;
    Some(frame_to_quat(&x, &y, &z))
}

/// MuJoCo's `mjuu_frame2quat`: the quaternion of the rotation whose columns
/// are `x`, `y`, `z` (the same branches, so the same rounding).
fn frame_to_quat(x: &Vector3<f64>, y: &Vector3<f64>, z: &Vector3<f64>) -> Quaternion<f64> {
    let m = [x, y, z]; // m[c][r]
    let (w, i, j, k);
    if m[0][0] + m[1][1] + m[2][2] > 0.0 {
        w = 0.5 * (1.0 + m[0][0] + m[1][1] + m[2][2]).sqrt();
        i = 0.25 * (m[1][2] - m[2][1]) / w;
        j = 0.25 * (m[2][0] - m[0][2]) / w;
        k = 0.25 * (m[0][1] - m[1][0]) / w;
    } else if m[0][0] > m[1][1] && m[0][0] > m[2][2] {
        i = 0.5 * (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt();
        w = 0.25 * (m[1][2] - m[2][1]) / i;
        j = 0.25 * (m[1][0] + m[0][1]) / i;
        k = 0.25 * (m[2][0] + m[0][2]) / i;
    } else if m[1][1] > m[2][2] {
        j = 0.5 * (1.0 - m[0][0] + m[1][1] - m[2][2]).sqrt();
        w = 0.25 * (m[2][0] - m[0][2]) / j;
        i = 0.25 * (m[1][0] + m[0][1]) / j;
        k = 0.25 * (m[2][1] + m[1][2]) / j;
    } else {
        k = 0.5 * (1.0 - m[0][0] - m[1][1] + m[2][2]).sqrt();
        w = 0.25 * (m[0][1] - m[1][0]) / k;
        i = 0.25 * (m[2][0] + m[0][2]) / k;
        j = 0.25 * (m[2][1] + m[1][2]) / k;
    }
    Quaternion::new(w, i, j, k)
}

/// MuJoCo's `mjuu_z2quat`: the smallest rotation taking (0, 0, 1) to the unit `z`.
pub(super) fn z_to_quat(z: Vector3<f64>) -> Quaternion<f64> {
    let cross = Vector3::z().cross(&z);
    let s = cross.norm();
    let axis = if s < 1e-10 { Vector3::x() } else { cross / s };
    let half = s.atan2(z[2]) / 2.0;
    Quaternion::from_parts(half.cos(), axis * half.sin())
}

/// Euler angles \[rad\] about the axes of `sequence`.
pub(super) fn euler(angles: [f64; 3], sequence: [u8; 3]) -> Quaternion<f64> {
    let mut q = Quaternion::new(1.0, 0.0, 0.0, 0.0);
    for (angle, axis) in angles.iter().zip(sequence) {
        let (s, c) = (angle / 2.0).sin_cos();
        let r = match axis.to_ascii_lowercase() {
            b'x' => Quaternion::new(c, s, 0.0, 0.0),
            b'y' => Quaternion::new(c, 0.0, s, 0.0),
            _ => Quaternion::new(c, 0.0, 0.0, s),
        };
        q = if axis.is_ascii_lowercase() {
            q * r
        } else {
            r * q
        };
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    #[test]
    fn frame_to_quat_inverts_the_rotation_matrix_in_every_branch() {
        let rotations = [
            Rotation3::identity(),
            Rotation3::from_euler_angles(3.0, 0.1, 0.2),
            Rotation3::from_euler_angles(0.1, 3.0, 0.2),
            Rotation3::from_euler_angles(0.1, 0.2, 3.0),
            Rotation3::from_euler_angles(3.1, 0.0, 3.1),
        ];
        for r in rotations {
            let m = r.matrix();
            let q = frame_to_quat(
                &m.column(0).into(),
                &m.column(1).into(),
                &m.column(2).into(),
            );
            let back = UnitQuaternion::new_normalize(q).to_rotation_matrix();
            assert!((back.matrix() - m).abs().max() < 1e-12, "{r:?}");
        }
    }

    #[test]
    fn z_to_quat_takes_z_to_the_axis_also_when_antiparallel() {
        for z in [Vector3::new(0.3, -0.4, 0.5), Vector3::z(), -Vector3::z()] {
            let z = z.normalize();
            let q = UnitQuaternion::new_normalize(z_to_quat(z));
            assert!((q * Vector3::z() - z).norm() < 1e-12);
        }
    }

    #[test]
    fn lower_case_euler_rotates_with_the_frame_upper_case_about_fixed_axes() {
        let (a, b, c) = (0.3, -0.7, 1.1);
        let moving = UnitQuaternion::new_normalize(euler([a, b, c], *b"xyz"));
        let expected = Rotation3::from_axis_angle(&Vector3::x_axis(), a)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), b)
            * Rotation3::from_axis_angle(&Vector3::z_axis(), c);
        assert!(
            (moving.to_rotation_matrix().matrix() - expected.matrix())
                .abs()
                .max()
                < 1e-12
        );
        // Fixed axes XYZ are URDF's rpy: Rz(c) Ry(b) Rx(a).
        let fixed = UnitQuaternion::new_normalize(euler([a, b, c], *b"XYZ"));
        let rpy = Rotation3::from_euler_angles(a, b, c);
        assert!(
            (fixed.to_rotation_matrix().matrix() - rpy.matrix())
                .abs()
                .max()
                < 1e-12
        );
    }
}
