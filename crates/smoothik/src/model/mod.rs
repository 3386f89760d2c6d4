//! The robot model: a serial chain of joints, each a fixed transform followed
//! by a motion about (revolute) or along (prismatic) a unit axis.
//!
//! Denavit-Hartenberg tables ([`dh`]), URDF files ([`urdf`]) and MJCF models
//! ([`mjcf`]) are only constructors of this one representation. A [`Model`] is immutable once built; all scratch
//! space lives in [`crate::Workspace`].
//!
//! The model distinguishes *joints* (the physical chain, `n_joints`) from
//! *variables* (the solver's unknowns, `dof`): a mimic joint has no variable of
//! its own and follows a leader as `multiplier * q[leader] + offset`. For every
//! DH-built robot each joint has its own variable.

mod build;
pub mod dh;
mod keyframes;
pub mod mjcf;
mod motion;
pub mod robots;
pub mod transform;
pub mod urdf;
mod velocity;

pub(crate) use build::unit_axis;
pub use build::MAX_CHAIN_LENGTH;
use build::{build_joint, check_chain_length, collect_variables};
use motion::End;
use nalgebra::{Unit, Vector3};

use crate::error::{check_finite, check_length, Error, Result};
pub use keyframes::Keyframe;
pub use transform::{transform_from_matrix, Transform};

/// Slack on joint limits when judging `within_limits` [rad or m]
/// (re-exported as `solve::LIMIT_TOLERANCE`; it lives here so that
/// `analytic` judges limits as `solve` does without importing it).
pub const LIMIT_TOLERANCE: f64 = 1e-9;

/// A range wider than this \[rad or m\] is a placeholder for "unbounded"
/// (descriptions of mobile bases give their x, y and yaw joints ±999999;
/// no joint works over a kilometre or 160 turns): its limits are still
/// enforced, but [`Variable::has_working_range`] is false, so that
/// sampling, pulling toward the middle and centring treat the variable as
/// unbounded instead of scaling with the width of the range.
pub const PLACEHOLDER_RANGE: f64 = 1e3;

/// The motion a joint performs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the joint axis by the joint value (rad).
    Revolute,
    /// Translation along the joint axis by the joint value (m).
    Prismatic,
}

impl JointKind {
    /// The letter used in joint-type strings: `R` or `P`.
    pub fn letter(self) -> char {
        match self {
            JointKind::Revolute => 'R',
            JointKind::Prismatic => 'P',
        }
    }
}

/// How a joint's value follows another joint (URDF `<mimic>`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// Index, in the joint list, of the joint followed; it must not itself be a mimic joint.
    pub leader: usize,
    /// Factor on the leader's value.
    pub multiplier: f64,
    /// Added to `multiplier * leader value` [rad or m].
    pub offset: f64,
}

/// Everything needed to add one joint to a chain (input of [`Model::new`]).
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpec {
    /// Joint name, unique within the robot.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Placement of the joint frame in the frame of the previous joint (after
    /// that joint's motion), or in the base frame for the first joint.
    pub origin: Transform,
    /// Motion axis in the joint frame; normalised on construction.
    pub axis: Vector3<f64>,
    /// Constant added to the variable before the motion (the DH `theta` or `d` offset).
    pub offset: f64,
    /// `Some((lower, upper))` on the joint value *before* the offset is added;
    /// `None` for an unbounded (continuous) joint.
    pub limits: Option<(f64, f64)>,
    /// `Some` when the joint follows another joint and has no variable of its own.
    pub mimic: Option<Mimic>,
}

/// One joint of a built model.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Placement of the joint frame in the previous joint frame (before this joint's motion).
    pub origin: Transform,
    /// Unit motion axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Index of the variable that drives the joint.
    pub variable: usize,
    /// Joint value = `multiplier * q[variable] + offset`.
    pub multiplier: f64,
    /// Joint value = `multiplier * q[variable] + offset` [rad or m].
    pub offset: f64,
    /// Whether `axis` is a coordinate axis, precomputed for [`Joint::child_pose`].
    axis_kind: motion::AxisKind,
    /// Whether `origin`'s rotation is a signed axis permutation, precomputed
    /// for [`Joint::child_pose`].
    origin_kind: motion::OriginKind,
}

impl Joint {
    /// The joint value for configuration `q` [rad or m].
    #[inline]
    pub fn value(&self, q: &[f64]) -> f64 {
        self.multiplier * q[self.variable] + self.offset
    }

    /// The joint's motion for joint value `value`: a rotation about or a
    /// translation along [`Joint::axis`], in the joint frame.
    #[inline]
    pub fn motion(&self, value: f64) -> Transform {
        match self.kind {
            JointKind::Revolute => Transform::from_parts(
                nalgebra::Translation3::identity(),
                nalgebra::Rotation3::from_axis_angle(&self.axis, value),
            ),
            JointKind::Prismatic => Transform::from_parts(
                nalgebra::Translation3::from(self.axis.into_inner() * value),
                nalgebra::Rotation3::identity(),
            ),
        }
    }
}

/// A solver variable: one independent joint, with its limits.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Name of the joint the variable belongs to.
    pub name: String,
    /// Kind of that joint.
    pub kind: JointKind,
    /// Lower limit [rad or m]; `-inf` for a continuous joint.
    pub lower: f64,
    /// Upper limit [rad or m]; `+inf` for a continuous joint.
    pub upper: f64,
    /// Largest speed `|q̇|` [rad/s or m/s] when known (URDF `<limit velocity>`,
    /// a built-in robot's data sheet); `None` when not given. Set with
    /// [`Model::with_velocity_limits`].
    pub velocity: Option<f64>,
}

impl Variable {
    /// Whether both limits are finite.
    pub fn is_bounded(&self) -> bool {
        self.lower.is_finite() && self.upper.is_finite()
    }

    /// Whether the limits describe where the joint works: both finite and
    /// no farther apart than [`PLACEHOLDER_RANGE`]. A variable without a
    /// working range (unbounded, or with placeholder limits such as
    /// ±999999) is sampled near the start, never pulled toward its middle
    /// and not centred.
    pub fn has_working_range(&self) -> bool {
        self.is_bounded() && self.upper - self.lower <= PLACEHOLDER_RANGE
    }

    /// Middle of the range (0 for an unbounded variable).
    pub fn middle(&self) -> f64 {
        if self.is_bounded() {
            0.5 * (self.lower + self.upper)
        } else {
            0.0
        }
    }
}

/// An immutable serial robot: base transform, joints, flange and tool transforms.
///
/// World pose of the tool: `base * (origin_1 * motion_1) * ... * (origin_n * motion_n) * flange * tool`.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    name: String,
    base: Transform,
    joints: Vec<Joint>,
    variables: Vec<Variable>,
    flange: Transform,
    tool: Transform,
    /// How the tool pose follows the last joint frame's ([`End`]),
    /// precomputed from `flange` and `tool` for [`Model::tool_pose_from`].
    end: End,
    planar: bool,
    identity: Identity,
    keyframes: Vec<Keyframe>,
}

/// A number shared only by a model and its clones (see [`Model::identity`]);
/// it takes no part in comparisons, which look at the content.
#[derive(Debug, Clone, Copy)]
struct Identity(u64);

impl Identity {
    fn fresh() -> Identity {
        static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        Identity(NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed))
    }
}

impl PartialEq for Identity {
    fn eq(&self, _: &Identity) -> bool {
        true
    }
}

impl Model {
    /// Builds a model from its joints.
    ///
    /// - `base`: pose of the chain's root frame in the world frame.
    /// - `flange`: fixed transform after the last joint's motion (the trailing
    ///   part of a standard DH row, or fixed URDF joints after the tip joint).
    /// - `tool`: the user's tool (TCP) frame in the flange frame.
    ///
    /// Errors: [`Error::EmptyChain`], [`Error::InvalidAxis`] (a zero or
    /// non-finite axis; any other is normalised, however small),
    /// [`Error::JointLimitsInverted`], [`Error::JointLimitsNonFinite`] (NaN
    /// limits), [`Error::NonFinite`] for offsets,
    /// [`Error::ParameterOutOfRange`] for a chain longer than
    /// [`MAX_CHAIN_LENGTH`], and [`Error::Urdf`] for a mimic joint whose
    /// leader is missing or itself a mimic joint.
    pub fn new(
        name: impl Into<String>,
        base: Transform,
        joints: Vec<JointSpec>,
        flange: Transform,
        tool: Transform,
    ) -> Result<Model> {
        if joints.is_empty() {
            return Err(Error::EmptyChain);
        }
        let (variables, var_of_joint) = collect_variables(&joints)?;
        check_chain_length(&base, &joints, &flange, &tool)?;
        let built = (0..joints.len())
            .map(|i| build_joint(&joints, i, &var_of_joint))
            .collect::<Result<Vec<_>>>()?;
        let mut model = Model {
            name: name.into(),
            base,
            joints: built,
            variables,
            flange,
            tool,
            end: End::of(&flange, &tool),
            planar: false,
            identity: Identity::fresh(),
            keyframes: Vec::new(),
        };
        model.planar = model.detect_planar();
        Ok(model)
    }

    /// Robot name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of solver variables (degrees of freedom), the length of every `q`.
    pub fn dof(&self) -> usize {
        self.variables.len()
    }

    /// Number of joints in the chain (equal to [`Model::dof`] without mimic joints).
    pub fn n_joints(&self) -> usize {
        self.joints.len()
    }

    /// The joints, base to tip.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The solver variables with their limits.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// Pose of the chain's root in the world frame.
    pub fn base(&self) -> &Transform {
        &self.base
    }

    /// Fixed transform after the last joint.
    pub fn flange(&self) -> &Transform {
        &self.flange
    }

    /// Tool (TCP) frame in the flange frame.
    pub fn tool(&self) -> &Transform {
        &self.tool
    }

    /// World pose of the tool given `last`, the world pose of the last
    /// joint frame after its motion: `last * flange * tool`, with the
    /// flange placed as a joint origin is ([`Joint::child_pose`]: a signed
    /// permutation's columns placed, not multiplied) and an identity tool
    /// skipped. Equal to the product to rounding.
    #[inline]
    pub fn tool_pose_from(&self, last: &Transform) -> Transform {
        self.end.after(last, &self.flange, &self.tool)
    }

    /// Whether every motion keeps the tool in the world xy plane (all revolute
    /// axes along world z, all prismatic axes in the xy plane): such robots
    /// accept planar task spaces by default.
    pub fn is_planar(&self) -> bool {
        self.planar
    }

    /// A copy of the model with another base transform.
    pub fn with_base(&self, base: Transform) -> Model {
        Model {
            base,
            ..self.clone()
        }
        .redetected()
        .renewed()
    }

    /// A copy of the model with another flange transform (fixed, after the last joint).
    pub fn with_flange(&self, flange: Transform) -> Model {
        Model {
            flange,
            end: End::of(&flange, &self.tool),
            ..self.clone()
        }
        .renewed()
    }

    /// A copy of the model with another name.
    pub fn with_name(&self, name: impl Into<String>) -> Model {
        Model {
            name: name.into(),
            ..self.clone()
        }
        .renewed()
    }

    /// A copy of the model with another tool transform.
    pub fn with_tool(&self, tool: Transform) -> Model {
        Model {
            tool,
            end: End::of(&self.flange, &tool),
            ..self.clone()
        }
        .renewed()
    }

    /// Lower limits of every variable [rad or m].
    pub fn lower(&self) -> impl Iterator<Item = f64> + '_ {
        self.variables.iter().map(|v| v.lower)
    }

    /// Upper limits of every variable [rad or m].
    pub fn upper(&self) -> impl Iterator<Item = f64> + '_ {
        self.variables.iter().map(|v| v.upper)
    }

    /// Middle of each variable's range (0 for unbounded variables).
    pub fn middle(&self) -> Vec<f64> {
        self.variables.iter().map(Variable::middle).collect()
    }

    /// Checks that `q` has [`Model::dof`] finite entries.
    pub fn check_q(&self, q: &[f64]) -> Result<()> {
        check_length("q", q, self.dof())?;
        check_finite("q", q)
    }

    /// Whether `q` lies within every limit with the slack
    /// [`LIMIT_TOLERANCE`] (1e-9 rad or m): the one rule of every
    /// `within_limits` flag (results, path rows, analytic solutions judged
    /// for users) and of the bindings' `Robot.within_limits` by default.
    pub fn respects_limits(&self, q: &[f64]) -> bool {
        self.within_limits(q, LIMIT_TOLERANCE)
    }

    /// Whether `q` lies within every limit, with slack `tol` [rad or m].
    pub fn within_limits(&self, q: &[f64], tol: f64) -> bool {
        self.variables
            .iter()
            .zip(q)
            .all(|(v, &x)| x >= v.lower - tol && x <= v.upper + tol)
    }

    /// `q` with every entry clamped into its limits.
    pub fn clamp(&self, q: &mut [f64]) {
        for (v, x) in self.variables.iter().zip(q.iter_mut()) {
            *x = x.clamp(v.lower, v.upper);
        }
    }

    /// A number that identifies this model's content: equal for a model and
    /// its clones, different for every model built or derived (`with_*`)
    /// since, so that a per-thread cache can recognise the model it was
    /// made for without comparing it in full. Equal identities imply equal
    /// models; equal models may have different identities.
    pub fn identity(&self) -> u64 {
        self.identity.0
    }

    fn renewed(mut self) -> Model {
        self.identity = Identity::fresh();
        self
    }

    fn redetected(mut self) -> Model {
        self.planar = self.detect_planar();
        self
    }

    fn detect_planar(&self) -> bool {
        let z = Vector3::z();
        let mut pose = self.base;
        for joint in &self.joints {
            pose *= joint.origin;
            let axis = pose.rotation * joint.axis.into_inner();
            let ok = match joint.kind {
                JointKind::Revolute => axis.cross(&z).norm() < 1e-9,
                JointKind::Prismatic => axis.dot(&z).abs() < 1e-9,
            };
            if !ok {
                return false;
            }
        }
        true
    }
}
