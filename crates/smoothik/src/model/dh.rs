//! Denavit-Hartenberg constructors (thesis section 2.2).
//!
//! Both conventions build the same [`Model`] representation:
//!
//! - **standard** (thesis eq. in section 2.2): `T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`;
//!   the motion comes first, so the fixed part `Tx(a_i) Rx(alpha_i)` of row `i`
//!   becomes the origin of joint `i + 1` (and the flange for the last row);
//! - **modified** (Craig): `T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)`;
//!   the fixed part comes first and is the joint's origin directly.
//!
//! For a revolute joint `theta` is the offset on the variable and `d` is
//! constant; for a prismatic joint `d` is the offset and `theta` is constant.

use super::transform::{rot_x, rot_z, translation};
use super::{JointKind, JointSpec, Model, Transform};
use crate::error::{check_finite, Error, Result};
use nalgebra::Vector3;

/// The two DH conventions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Convention {
    /// Standard DH (thesis section 2.2, Spong/Siciliano).
    Standard,
    /// Modified DH (Craig).
    Modified,
}

impl Convention {
    /// Parses `"standard"` or `"modified"` (also `"craig"`).
    pub fn from_name(name: &str) -> Result<Convention> {
        match name.to_ascii_lowercase().as_str() {
            "standard" | "std" | "dh" => Ok(Convention::Standard),
            "modified" | "craig" | "mdh" => Ok(Convention::Modified),
            _ => Err(Error::UnknownConvention {
                got: name.to_string(),
            }),
        }
    }
}

/// One row of a DH table: lengths in metres, angles in radians, limits on the
/// variable (before the offset).
#[derive(Debug, Clone, PartialEq)]
pub struct DhRow {
    /// Link length `a` (m).
    pub a: f64,
    /// Link twist `alpha` (rad).
    pub alpha: f64,
    /// Link offset `d` (m); the variable's offset for a prismatic joint.
    pub d: f64,
    /// Joint angle `theta` (rad); the variable's offset for a revolute joint.
    pub theta: f64,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Lower limit of the variable [rad or m].
    pub lower: f64,
    /// Upper limit of the variable [rad or m].
    pub upper: f64,
}

impl DhRow {
    /// A revolute row with limits `[lower, upper]`.
    pub fn revolute(a: f64, alpha: f64, d: f64, theta: f64, lower: f64, upper: f64) -> DhRow {
        DhRow {
            a,
            alpha,
            d,
            theta,
            kind: JointKind::Revolute,
            lower,
            upper,
        }
    }

    /// A prismatic row with limits `[lower, upper]`.
    pub fn prismatic(a: f64, alpha: f64, d: f64, theta: f64, lower: f64, upper: f64) -> DhRow {
        DhRow {
            kind: JointKind::Prismatic,
            ..DhRow::revolute(a, alpha, d, theta, lower, upper)
        }
    }

    fn offset(&self) -> f64 {
        match self.kind {
            JointKind::Revolute => self.theta,
            JointKind::Prismatic => self.d,
        }
    }

    /// The constant transform along/about z that the variable does not cover:
    /// `Tz(d)` for a revolute joint, `Rz(theta)` for a prismatic one.
    fn constant_z(&self) -> Transform {
        match self.kind {
            JointKind::Revolute => translation(0.0, 0.0, self.d),
            JointKind::Prismatic => rot_z(self.theta),
        }
    }

    fn check(&self, index: usize) -> Result<()> {
        check_finite(
            &format!("dh[{index}]"),
            &[self.a, self.alpha, self.d, self.theta],
        )
    }
}

/// Builds a model from a DH table.
///
/// `names`: one name per joint, or empty for `joint1..jointN`. `base` places
/// frame 0 in the world; `tool` is the tool frame in the last DH frame.
/// Errors as [`Model::new`], plus [`Error::NonFinite`] for table entries and
/// [`Error::WrongLength`] when `names` has the wrong length.
pub fn from_dh(
    name: &str,
    convention: Convention,
    rows: &[DhRow],
    names: &[String],
    base: Transform,
    tool: Transform,
) -> Result<Model> {
    if rows.is_empty() {
        return Err(Error::EmptyChain);
    }
    if !names.is_empty() && names.len() != rows.len() {
        return Err(Error::WrongLength {
            what: "joint_names".into(),
            expected: rows.len(),
            got: names.len(),
        });
    }
    for (i, row) in rows.iter().enumerate() {
        row.check(i)?;
    }
    let joint_name = |i: usize| {
        names
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("joint{}", i + 1))
    };
    let (origins, flange) = match convention {
        Convention::Standard => standard_origins(rows),
        Convention::Modified => modified_origins(rows),
    };
    let joints = rows
        .iter()
        .zip(origins)
        .enumerate()
        .map(|(i, (row, origin))| JointSpec {
            name: joint_name(i),
            kind: row.kind,
            origin,
            axis: Vector3::z(),
            offset: row.offset(),
            limits: Some((row.lower, row.upper)),
            mimic: None,
        })
        .collect();
    Model::new(name, base, joints, flange, tool)
}

/// Origins of each joint and the flange for the standard convention.
fn standard_origins(rows: &[DhRow]) -> (Vec<Transform>, Transform) {
    let mut origins = Vec::with_capacity(rows.len());
    let mut carried = Transform::identity();
    for row in rows {
        origins.push(carried * row.constant_z());
        carried = translation(row.a, 0.0, 0.0) * rot_x(row.alpha);
    }
    (origins, carried)
}

/// Origins of each joint and the flange for the modified convention.
fn modified_origins(rows: &[DhRow]) -> (Vec<Transform>, Transform) {
    let origins = rows
        .iter()
        .map(|row| rot_x(row.alpha) * translation(row.a, 0.0, 0.0) * row.constant_z())
        .collect();
    (origins, Transform::identity())
}

/// The DH link transform `T_i^{i-1}` of one row at variable value `q`, in the
/// given convention (thesis section 2.2 for the standard one).
pub fn link_transform(convention: Convention, row: &DhRow, q: f64) -> Transform {
    let (theta, d) = match row.kind {
        JointKind::Revolute => (row.theta + q, row.d),
        JointKind::Prismatic => (row.theta, row.d + q),
    };
    match convention {
        Convention::Standard => rot_z(theta) * translation(row.a, 0.0, d) * rot_x(row.alpha),
        Convention::Modified => {
            rot_x(row.alpha)
                * translation(row.a, 0.0, 0.0)
                * rot_z(theta)
                * translation(0.0, 0.0, d)
        }
    }
}
