//! Rigid transforms: the [`Transform`] type, elementary rotations and
//! translations, and validation of user-given 4x4 matrices.

use nalgebra::{Matrix3, Matrix4, Rotation3, Translation3, Vector3};

use crate::error::{check_finite, Error, Result};

/// A rigid transform (rotation matrix and translation), as used for every pose.
///
/// `T.rotation` is a proper rotation, `T.translation` is in metres.
pub type Transform = nalgebra::IsometryMatrix3<f64>;

/// Tolerance for accepting a user matrix as a rotation: `|R^T R - I|` and `|det R - 1|`.
pub const RIGID_TOLERANCE: f64 = 1e-6;

/// Rotation about x by `angle` (rad).
pub fn rot_x(angle: f64) -> Transform {
    Transform::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::x_axis(), angle),
    )
}

/// Rotation about y by `angle` (rad).
pub fn rot_y(angle: f64) -> Transform {
    Transform::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::y_axis(), angle),
    )
}

/// Rotation about z by `angle` (rad).
pub fn rot_z(angle: f64) -> Transform {
    Transform::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::z_axis(), angle),
    )
}

/// Translation by `(x, y, z)` (m).
pub fn translation(x: f64, y: f64, z: f64) -> Transform {
    Transform::from_parts(Translation3::new(x, y, z), Rotation3::identity())
}

/// Rotation from roll, pitch, yaw (URDF convention: `Rz(yaw) Ry(pitch) Rx(roll)`) (rad).
pub fn rpy(roll: f64, pitch: f64, yaw: f64) -> Rotation3<f64> {
    Rotation3::from_euler_angles(roll, pitch, yaw)
}

/// The 4x4 homogeneous matrix of a transform.
pub fn to_matrix(t: &Transform) -> Matrix4<f64> {
    t.to_homogeneous()
}

/// Reads a 4x4 homogeneous matrix as a rigid transform.
///
/// `what` names the field in errors. Errors: [`Error::NonFinite`] for NaN or
/// infinite entries, [`Error::NotRigidTransform`] when the last row is not
/// `[0, 0, 0, 1]` or the rotation block is not orthonormal with determinant +1
/// (within [`RIGID_TOLERANCE`]). The rotation is re-orthonormalised so that
/// the returned transform is exact.
pub fn transform_from_matrix(what: &str, m: &Matrix4<f64>) -> Result<Transform> {
    check_finite(what, m.as_slice())?;
    let bottom = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]];
    if (bottom[0].abs() + bottom[1].abs() + bottom[2].abs() + (bottom[3] - 1.0).abs()) > 1e-9 {
        return Err(Error::NotRigidTransform {
            what: what.to_string(),
            reason: format!("last row is {bottom:?}, expected [0, 0, 0, 1]"),
        });
    }
    let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    let gram = column_products(&r);
    let ortho = off_identity(&gram);
    let det = r.determinant();
    if ortho > RIGID_TOLERANCE || (det - 1.0).abs() > RIGID_TOLERANCE {
        return Err(Error::NotRigidTransform {
            what: what.to_string(),
            reason: format!(
                "rotation block is not a rotation (|R^T R - I| = {ortho:.3e}, det R = {det:.6})"
            ),
        });
    }
    let rotation = Rotation3::from_matrix_unchecked(orthonormalise(r, gram));
    let t = Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]);
    Ok(Transform::from_parts(t, rotation))
}

/// `R^T R`: the dot products of the columns of `r` (symmetric: six
/// products, each summed in row order).
fn column_products(r: &Matrix3<f64>) -> Matrix3<f64> {
    let c = &r.data.0;
    let dot = |i: usize, j: usize| c[i][0] * c[j][0] + c[i][1] * c[j][1] + c[i][2] * c[j][2];
    let (d01, d02, d12) = (dot(0, 1), dot(0, 2), dot(1, 2));
    Matrix3::new(
        dot(0, 0),
        d01,
        d02,
        d01,
        dot(1, 1),
        d12,
        d02,
        d12,
        dot(2, 2),
    )
}

/// The largest entry of `|e - I|`.
fn off_identity(e: &Matrix3<f64>) -> f64 {
    (e - Matrix3::identity()).abs().max()
}

/// The rotation closest to `r` (its polar factor) for a matrix already
/// within [`RIGID_TOLERANCE`] of one, given `gram = R^T R`, by Newton-Schulz
/// steps `R <- R (3 I - R^T R) / 2`: each squares the distance from
/// orthonormality, so three steps take `1e-6` to rounding.
fn orthonormalise(mut r: Matrix3<f64>, mut gram: Matrix3<f64>) -> Matrix3<f64> {
    for step in 0..3 {
        if off_identity(&gram) < 1e-15 {
            break;
        }
        r = r * (Matrix3::identity() * 3.0 - gram) * 0.5;
        if step < 2 {
            gram = column_products(&r);
        }
    }
    r
}

/// The Euclidean length of `v` without overflow or underflow in the
/// squares, as `hypot` computes it: the plain root of the sum of squares
/// when that sum is a normal number (the common case, no extra cost), else
/// the same after scaling by the largest entry (a miss of 1e200 m is
/// 1e200, not infinity; 1e-200 is not 0).
pub fn length(v: &[f64]) -> f64 {
    let s: f64 = v.iter().map(|x| x * x).sum();
    if s.is_normal() || (s == 0.0 && v.iter().all(|x| *x == 0.0)) {
        return s.sqrt();
    }
    let m = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if !(m.is_finite() && m > 0.0) {
        return if v.iter().any(|x| x.is_nan()) {
            f64::NAN
        } else {
            m
        };
    }
    m * v.iter().map(|x| (x / m) * (x / m)).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_a_rotation_and_rejects_a_shear() {
        let t = rot_z(0.3) * translation(1.0, 2.0, 3.0);
        let back = transform_from_matrix("T", &to_matrix(&t)).unwrap();
        assert!((to_matrix(&back) - to_matrix(&t)).abs().max() < 1e-12);
        let mut sheared = to_matrix(&t);
        sheared[(0, 1)] += 0.1;
        assert!(matches!(
            transform_from_matrix("T", &sheared),
            Err(Error::NotRigidTransform { .. })
        ));
        let mut reflected = Matrix4::identity();
        reflected[(2, 2)] = -1.0;
        assert!(transform_from_matrix("T", &reflected).is_err());
        let mut nearly = to_matrix(&t);
        nearly[(0, 1)] += 5e-7;
        let fixed = transform_from_matrix("T", &nearly).unwrap();
        let r = fixed.rotation.matrix();
        assert!((r.transpose() * r - Matrix3::identity()).abs().max() < 1e-15);
        assert!((to_matrix(&fixed) - to_matrix(&t)).abs().max() < 1e-6);
        let mut bad_row = Matrix4::identity();
        bad_row[(3, 0)] = 1.0;
        assert!(transform_from_matrix("T", &bad_row).is_err());
    }
}
