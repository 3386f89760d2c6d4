//! Recognising the kinematic family of a [`Model`]: an analytic solver
//! applies only to a chain whose joint origins and axes are those of its DH
//! table (any lengths, any joint offsets and limits, any base, flange and
//! tool). The check rebuilds the family's chain from its DH rows, with the
//! lengths read off the model, and compares joint by joint.

use crate::error::{Error, Result};
use crate::model::dh::{from_dh, Convention, DhRow};
use crate::model::{JointKind, Model, Transform};

/// Largest difference accepted between a model's joint origin or axis and
/// the family's (entries of the rotation, metres of the translation).
const MATCH_TOLERANCE: f64 = 1e-9;

/// The [`Error::AnalyticNotApplicable`] of solver `solver`.
pub(crate) fn not_applicable(solver: &str, reason: impl Into<String>) -> Error {
    Error::AnalyticNotApplicable {
        solver: solver.to_string(),
        reason: reason.into(),
    }
}

/// One family row: `a, alpha, d` of the standard DH table and the joint kind
/// (the variable's offset and limits are taken from the model).
pub(crate) type FamilyRow = (f64, f64, f64, JointKind);

/// Most joints of a family (the laparoscopic arm's ten).
pub(crate) const MAX_FAMILY_JOINTS: usize = 10;

/// What the solvers need from a model that passed [`check_family`]; no heap
/// data, so that a solver kept between solves is rebuilt without allocating.
#[derive(Debug, Clone)]
pub(crate) struct Chain {
    /// Per joint: the DH joint value is `q[i] + offset[i]` (`theta` of a
    /// revolute joint, `d` of a prismatic one); zeros past the last joint.
    pub offsets: [f64; MAX_FAMILY_JOINTS],
    /// Inverse of the model's base transform.
    pub base_inv: Transform,
    /// `flange * tool`: the tool frame in the last DH frame.
    pub end: Transform,
}

impl Chain {
    /// The goal of the DH chain (last DH frame in frame 0) for a world goal
    /// of the tool: `base^-1 * goal * end^-1`.
    pub fn chain_goal(&self, goal: &Transform) -> Transform {
        self.base_inv * goal * self.end.inverse()
    }

    /// Joint values after offsets (`theta`) to variables `q = theta - offset`.
    pub fn to_q(&self, theta: &[f64]) -> Vec<f64> {
        theta
            .iter()
            .zip(&self.offsets)
            .map(|(t, o)| t - o)
            .collect()
    }
}

/// Checks that `model` is the family given by `rows` and returns its [`Chain`].
///
/// Requirements: one variable per joint (no mimic joints), the kinds of
/// `rows`, and every joint origin and axis equal (within `1e-9`) to those of
/// the standard DH chain of `rows` with the model's own offsets. Errors:
/// [`Error::AnalyticNotApplicable`] naming the first difference.
pub(crate) fn check_family(model: &Model, solver: &str, rows: &[FamilyRow]) -> Result<Chain> {
    let n = rows.len();
    debug_assert!(n <= MAX_FAMILY_JOINTS, "a family of {n} joints");
    if model.n_joints() != n || model.dof() != n {
        return Err(not_applicable(
            solver,
            format!(
                "needs a chain of {n} joints with one variable each, {} has {} joints and {} variables",
                model.name(),
                model.n_joints(),
                model.dof()
            ),
        ));
    }
    let joints = model.joints();
    for (i, (joint, row)) in joints.iter().zip(rows).enumerate() {
        if joint.kind != row.3 || joint.variable != i || joint.multiplier != 1.0 {
            return Err(not_applicable(
                solver,
                format!(
                    "joint {} ({}) must be an independent {:?} joint",
                    i + 1,
                    joint.name,
                    row.3
                ),
            ));
        }
    }
    let mut offsets = [0.0; MAX_FAMILY_JOINTS];
    for (o, j) in offsets.iter_mut().zip(joints) {
        *o = j.offset;
    }
    let reference = family_model(rows, &offsets[..n])?;
    for (i, (mine, theirs)) in joints.iter().zip(reference.joints()).enumerate() {
        let d_origin = transform_difference(&mine.origin, &theirs.origin);
        let d_axis = (mine.axis.into_inner() - theirs.axis.into_inner())
            .abs()
            .max();
        if d_origin > MATCH_TOLERANCE || d_axis > MATCH_TOLERANCE {
            return Err(not_applicable(
                solver,
                format!(
                    "joint {} ({}) of {} is not placed as in the family's DH table (difference {:.3e})",
                    i + 1,
                    mine.name,
                    model.name(),
                    d_origin.max(d_axis)
                ),
            ));
        }
    }
    Ok(Chain {
        offsets,
        base_inv: model.base().inverse(),
        end: model.flange() * model.tool(),
    })
}

/// The family's chain as a model (standard DH, unbounded limits).
fn family_model(rows: &[FamilyRow], offsets: &[f64]) -> Result<Model> {
    let dh: Vec<DhRow> = rows
        .iter()
        .zip(offsets)
        .map(|(&(a, alpha, d, kind), &off)| match kind {
            JointKind::Revolute => DhRow::revolute(a, alpha, d, off, -1.0, 1.0),
            JointKind::Prismatic => DhRow::prismatic(a, alpha, off, 0.0, -1.0, 1.0),
        })
        .collect();
    from_dh(
        "family",
        Convention::Standard,
        &dh,
        &[],
        Transform::identity(),
        Transform::identity(),
    )
}

/// Largest entry of the difference of two transforms (rotation and translation).
pub(crate) fn transform_difference(a: &Transform, b: &Transform) -> f64 {
    let dr = (a.rotation.matrix() - b.rotation.matrix()).abs().max();
    let dt = (a.translation.vector - b.translation.vector).abs().max();
    dr.max(dt)
}

/// Translation of joint `i`'s origin (0-based), to read a family's lengths off a model.
pub(crate) fn origin_translation(model: &Model, i: usize) -> nalgebra::Vector3<f64> {
    model
        .joints()
        .get(i)
        .map_or_else(nalgebra::Vector3::zeros, |j| j.origin.translation.vector)
}
