//! Controller limits, as guarantees rather than costs.
//!
//! - [`Limit::Position`]: joint ranges. Inside the priority structure the
//!   joints near a limit are released from the tasks by the activation `h_i`
//!   of eq. (28) (band `β` of the range), and pushed back by the joint-limit
//!   task `e_1 = -λ_jl (q - q_mid)` of eq. (35); after it, the command is
//!   clamped so that `q + q̇ dt` stays in `\[lower, upper\]`, and with an
//!   acceleration limit also every later tick's (the braking distance of
//!   [`super::viability`]).
//! - [`Limit::Velocity`]: `|q̇_i| <= v_i` \[rad/s or m/s\]; the command is first
//!   scaled uniformly (its direction kept) and then clamped per joint.
//! - [`Limit::Acceleration`]: `|q̇_i - q̇_i^prev| <= a_i dt` \[rad/s²\], with
//!   `q̇^prev` the previous command of the same workspace (zero before the
//!   first tick: a controller starts from rest).
//!
//! With `q_{k+1} = q_k + q̇_k dt_k`, all three hold on every tick from a
//! start at rest inside the range, for ticks of any lengths (the command
//! keeps the braking reserve of [`super::viability`]), and, with ticks of
//! one length, from every state from which they can be kept at all. Where
//! they cannot all hold, they yield in this order ([`Limits::interval`]):
//!
//! 1. the velocity limit never yields;
//! 2. the acceleration limit yields only to it (a previous command beyond
//!    `v_i + a_i dt`: the command is `±v_i`);
//! 3. the position limit yields to both (a start outside the range, or a
//!    joint already too fast to stop before its limit): the command then
//!    brakes, or returns toward the range, as hard as the other two allow
//!    (the least overshoot), and no faster than it can stop before the
//!    opposite limit; from the first viable tick on all three hold again.
//!
//! Every limit narrows a per-joint interval `[lo_i, hi_i]` of the velocity.
//! [`Limit::Collision`], rows `G q̇ <= h` across joints (a velocity damper
//! per close pair), joins after this box: the command is the point of the
//! box and the rows nearest the tasks' command, the rows yield to the box
//! as the position limit does, and [`super::viability::braking_speed`]
//! bounds `h` where a row's distance must stay viable under the
//! acceleration limit ([`super::collision_limit`]).

use crate::error::{Error, Result};
use crate::linalg::MAX_DOF;
use crate::model::Model;

use super::collision_limit::CollisionLimit;
use super::viability::{braking_speed, Interval};

/// Default activation band `β` of the position limit (fraction of the range).
pub const DEFAULT_BETA: f64 = 0.1;
/// Default joint-limit task gain `λ_jl` \[1/s\].
pub const DEFAULT_LIMIT_GAIN: f64 = 1.0;

/// One limit of a controller.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Limit {
    /// Joint ranges of the model, with activation band `beta` (fraction of
    /// the range, in `(0, 0.5]`) and joint-limit task gain `gain` \[1/s\].
    Position {
        /// Activation band `β` of eq. (28).
        beta: f64,
        /// `λ_jl` of `e_1 = -λ_jl (q - q_mid)` \[1/s\].
        gain: f64,
    },
    /// Largest joint speed per variable, `dof` entries `> 0` (`inf` for none) \[rad/s or m/s\].
    Velocity(Vec<f64>),
    /// The model's own speed limits ([`Model::velocity_limits`], read from
    /// the URDF's `<limit velocity>` or a built-in's data), `inf` where a
    /// variable has none. [`Error::InvalidLimit`] when the model has none at all.
    ModelVelocity,
    /// Largest joint acceleration per variable, `dof` entries `> 0` \[rad/s² or m/s²\].
    Acceleration(Vec<f64>),
    /// A velocity damper on every pair closer than an influence distance
    /// (self and world), joined to the box of the others
    /// ([`super::collision_limit`]). At most one per controller.
    Collision(CollisionLimit),
}

impl Limit {
    /// The position limit with the default band and gain.
    pub fn position() -> Limit {
        Limit::Position {
            beta: DEFAULT_BETA,
            gain: DEFAULT_LIMIT_GAIN,
        }
    }
}

/// The limits of a controller, resolved to fixed-size arrays.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// `(β, λ_jl)` when joint ranges are enforced.
    pub position: Option<(f64, f64)>,
    /// Speed limits (`inf` where none).
    pub velocity: [f64; MAX_DOF],
    /// Acceleration limits, when given.
    pub acceleration: Option<[f64; MAX_DOF]>,
    lower: [f64; MAX_DOF],
    upper: [f64; MAX_DOF],
}

impl Limits {
    /// Checks and resolves `limits` for `model`. Errors: [`Error::InvalidLimit`]
    /// for a wrong length or a limit that is zero, negative or NaN, or for a
    /// band outside `(0, 0.5]` or a negative gain, naming the field (a
    /// collision limit is checked here and compiled by the controller).
    pub fn new(model: &Model, limits: &[Limit]) -> Result<Limits> {
        let n = model.dof();
        let mut out = Limits {
            position: None,
            velocity: [f64::INFINITY; MAX_DOF],
            acceleration: None,
            lower: [f64::NEG_INFINITY; MAX_DOF],
            upper: [f64::INFINITY; MAX_DOF],
        };
        for (i, v) in model.variables().iter().enumerate() {
            out.lower[i] = v.lower;
            out.upper[i] = v.upper;
        }
        for (k, limit) in limits.iter().enumerate() {
            match limit {
                Limit::Position { beta, gain } => {
                    if !(*beta > 0.0 && *beta <= 0.5) {
                        return Err(invalid(
                            format!("limits[{k}].beta"),
                            *beta,
                            "must be in (0, 0.5]",
                        ));
                    }
                    if !(gain.is_finite() && *gain >= 0.0) {
                        return Err(invalid(
                            format!("limits[{k}].gain"),
                            *gain,
                            "must be finite and >= 0",
                        ));
                    }
                    out.position = Some((*beta, *gain));
                }
                Limit::Velocity(v) => {
                    check_rates(&format!("limits[{k}].velocity"), v, n)?;
                    out.velocity[..n].copy_from_slice(v);
                }
                Limit::ModelVelocity => {
                    let Some(v) = model.velocity_limits() else {
                        return Err(invalid(
                            format!("limits[{k}].velocity"),
                            f64::NAN,
                            "not given, and the model has no velocity limits (its URDF has no \
                             <limit velocity>): give them",
                        ));
                    };
                    out.velocity[..n].copy_from_slice(&v);
                }
                Limit::Acceleration(a) => {
                    check_rates(&format!("limits[{k}].acceleration"), a, n)?;
                    let mut acc = [f64::INFINITY; MAX_DOF];
                    acc[..n].copy_from_slice(a);
                    out.acceleration = Some(acc);
                }
                Limit::Collision(c) => c.check(&format!("limits[{k}]"))?,
            }
        }
        Ok(out)
    }

    /// The velocity interval `\[lo, hi\]` of variable `i` at value `q` for a
    /// tick `dt` \[s\] after the command `prev` \[rad/s or m/s\] (0 at rest):
    /// the velocity limit, narrowed by the acceleration limit, narrowed by the
    /// position limit's viable speeds, each yielding to the ones before (see
    /// the module documentation). Never empty; continuous in `q` and `prev`.
    pub fn interval(&self, i: usize, q: f64, dt: f64, prev: f64) -> (f64, f64) {
        let v = self.velocity[i];
        let mut box_ = Interval::new(-v, v);
        let step = self
            .acceleration
            .as_ref()
            .map_or(f64::INFINITY, |a| a[i] * dt);
        if step.is_finite() {
            box_ = box_.narrow(prev - step, prev + step);
        }
        if self.position.is_some() {
            let (lo, hi) = self.viable(i, q, dt, step);
            box_ = box_.narrow(lo, hi);
        }
        (box_.lo, box_.hi)
    }

    /// The commands from which variable `i` at `q` can still stop within its
    /// range, braking by `step` per tick. Beyond a limit: back toward it
    /// (onto it in one tick if the opposite limit's braking allows, else as
    /// fast as that allows).
    fn viable(&self, i: usize, q: f64, dt: f64, step: f64) -> (f64, f64) {
        let up = braking_speed(self.upper[i] - q, dt, step);
        let down = -braking_speed(q - self.lower[i], dt, step);
        if down <= up {
            (down, up)
        } else if q > self.upper[i] {
            (down, down)
        } else {
            (up, up)
        }
    }

    /// Smallest finite speed limit, if any \[rad/s or m/s\].
    pub fn slowest(&self, n: usize) -> Option<f64> {
        self.velocity[..n]
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .reduce(f64::min)
    }
}

fn invalid(field: String, value: f64, reason: &str) -> Error {
    Error::InvalidLimit {
        field,
        value,
        reason: reason.to_string(),
    }
}

fn check_rates(field: &str, values: &[f64], n: usize) -> Result<()> {
    if values.len() != n {
        return Err(Error::WrongLength {
            what: field.to_string(),
            expected: n,
            got: values.len(),
        });
    }
    for (i, &v) in values.iter().enumerate() {
        if v.is_nan() || v <= 0.0 {
            return Err(invalid(
                format!("{field}[{i}]"),
                v,
                "must be > 0 (inf for none)",
            ));
        }
    }
    Ok(())
}

/// Speed limits of `model`'s variables read from a URDF document's
/// `<limit velocity>` \[rad/s or m/s\], matched by joint name; `inf` where a
/// joint has none or gives 0 (smoothik's own export writes 0 for unknown).
///
/// A model imported from a URDF already keeps these values
/// ([`Model::velocity_limits`], used by [`Limit::ModelVelocity`]); this reads
/// them from another document, e.g. for a model built from DH.
/// Errors: [`Error::Urdf`] for a document that is not XML or a velocity that
/// is not a number.
pub fn velocity_limits_from_urdf(model: &Model, urdf: &str) -> Result<Vec<f64>> {
    let doc = roxmltree::Document::parse(urdf).map_err(|e| Error::Urdf {
        reason: format!("not XML: {e}"),
    })?;
    let mut out = vec![f64::INFINITY; model.dof()];
    for joint in doc.descendants().filter(|n| n.has_tag_name("joint")) {
        let Some(name) = joint.attribute("name") else {
            continue;
        };
        let Some(i) = model.variables().iter().position(|v| v.name == name) else {
            continue;
        };
        let limit = joint.children().find(|c| c.has_tag_name("limit"));
        if let Some(text) = limit.and_then(|l| l.attribute("velocity")) {
            let v: f64 = text.trim().parse().map_err(|_| Error::Urdf {
                reason: format!("joint {name:?}: velocity {text:?} is not a number"),
            })?;
            if v.is_finite() && v > 0.0 {
                out[i] = v;
            }
        }
    }
    Ok(out)
}
