//! Building a [`Model`](super::Model)'s joints and variables from its
//! [`JointSpec`]s, and the checks that refuse a chain: limits, axes, the
//! chain's length, mimic leaders (called by [`Model::new`](super::Model::new)).

use nalgebra::{Unit, Vector3};

use super::{motion, transform, Joint, JointKind, JointSpec, Mimic, Transform, Variable};
use crate::error::{check_finite, Error, Result};

/// Assigns a variable to every non-mimic joint; returns the variables and, per
/// joint, the variable index (`usize::MAX` for mimic joints).
pub(super) fn collect_variables(joints: &[JointSpec]) -> Result<(Vec<Variable>, Vec<usize>)> {
    let mut variables = Vec::new();
    let mut var_of_joint = Vec::with_capacity(joints.len());
    for spec in joints {
        if spec.mimic.is_some() {
            var_of_joint.push(usize::MAX);
            continue;
        }
        let (lower, upper) = spec.limits.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
        check_limits(&spec.name, lower, upper, spec.limits.is_none())?;
        var_of_joint.push(variables.len());
        variables.push(Variable {
            name: spec.name.clone(),
            kind: spec.kind,
            lower,
            upper,
            velocity: None,
        });
    }
    Ok((variables, var_of_joint))
}

/// Validates one joint's limits: no NaN, infinite only when unbounded, lower < upper.
fn check_limits(joint: &str, lower: f64, upper: f64, unbounded: bool) -> Result<()> {
    let finite = lower.is_finite() && upper.is_finite();
    if lower.is_nan() || upper.is_nan() || !(unbounded || finite) {
        return Err(Error::JointLimitsNonFinite {
            joint: joint.to_string(),
            lower,
            upper,
        });
    }
    if lower >= upper {
        return Err(Error::JointLimitsInverted {
            joint: joint.to_string(),
            lower,
            upper,
        });
    }
    Ok(())
}

/// The unit direction of `axis`, divided by its largest entry before it is
/// normalised, so that a tiny (`1e-300 0 0`) or huge axis gives its exact
/// direction instead of squares that underflow to zero or overflow; `None`
/// for a zero or non-finite axis.
pub(crate) fn unit_axis(axis: &Vector3<f64>) -> Option<Unit<Vector3<f64>>> {
    let m = axis.amax();
    if !(axis.iter().all(|x| x.is_finite()) && m > 0.0) {
        return None;
    }
    Some(Unit::new_normalize(axis / m))
}

/// The longest chain accepted \[m\]: the base offset, the joint origins,
/// the prismatic joints' travel (their largest finite limit), the flange
/// and the tool may add up to this, so that every position of FK, their
/// differences and the Jacobian's entries stay finite.
pub const MAX_CHAIN_LENGTH: f64 = 1e300;

/// [`Error::ParameterOutOfRange`] when the chain's lengths add up to more
/// than [`MAX_CHAIN_LENGTH`].
pub(super) fn check_chain_length(
    base: &Transform,
    joints: &[JointSpec],
    flange: &Transform,
    tool: &Transform,
) -> Result<()> {
    use transform::length;
    let offset = |t: &Transform| length(t.translation.vector.as_slice());
    let travel = |j: &JointSpec| match (j.kind, j.limits) {
        (JointKind::Prismatic, Some((lo, hi))) => [lo + j.offset, hi + j.offset]
            .iter()
            .filter(|x| x.is_finite())
            .fold(0.0f64, |m, x| m.max(x.abs())),
        _ => 0.0,
    };
    let total = offset(base)
        + offset(flange)
        + offset(tool)
        + joints
            .iter()
            .map(|j| offset(&j.origin) + travel(j))
            .sum::<f64>();
    if total <= MAX_CHAIN_LENGTH {
        return Ok(());
    }
    Err(Error::ParameterOutOfRange {
        name: "chain length".into(),
        value: total,
        reason: format!(
            "the base offset, joint origins, prismatic travel, flange and tool add up to more \
             than {MAX_CHAIN_LENGTH:e} m, beyond which FK and Jacobians overflow"
        ),
    })
}

pub(super) fn build_joint(
    specs: &[JointSpec],
    index: usize,
    var_of_joint: &[usize],
) -> Result<Joint> {
    let spec = &specs[index];
    let Some(axis) = unit_axis(&spec.axis) else {
        return Err(Error::InvalidAxis {
            joint: spec.name.clone(),
        });
    };
    check_finite(&format!("joint {} offset", spec.name), &[spec.offset])?;
    let (variable, multiplier, offset) = match spec.mimic {
        None => (var_of_joint[index], 1.0, spec.offset),
        Some(m) => {
            mimic_leader(&spec.name, m, var_of_joint)?;
            check_finite(
                &format!("joint {} mimic", spec.name),
                &[m.multiplier, m.offset],
            )?;
            let lead_offset = specs[m.leader].offset;
            (
                var_of_joint[m.leader],
                m.multiplier,
                m.multiplier * lead_offset + m.offset + spec.offset,
            )
        }
    };
    Ok(Joint {
        name: spec.name.clone(),
        kind: spec.kind,
        origin: spec.origin,
        axis,
        variable,
        multiplier,
        offset,
        axis_kind: motion::AxisKind::of(&axis),
        origin_kind: motion::OriginKind::of(&spec.origin),
    })
}

/// Checks that a mimic joint's leader is a non-mimic joint of the chain.
fn mimic_leader(name: &str, m: Mimic, var_of_joint: &[usize]) -> Result<()> {
    let bad = |why: &str| Error::Urdf {
        reason: format!("mimic joint {name}: {why}"),
    };
    match var_of_joint.get(m.leader) {
        None => Err(bad("its leader is not in the chain")),
        Some(&usize::MAX) => Err(bad("its leader is itself a mimic joint")),
        Some(_) => Ok(()),
    }
}
