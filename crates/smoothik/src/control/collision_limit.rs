//! The collision limit: a velocity damper per close pair of proxies, kept
//! as hard as the joint limits.
//!
//! For every checked pair (robot link against robot link, or against a
//! scene object; the robot's and the scene's allowed pairs are skipped)
//! within the influence distance `d_i`, every pair of its *proxies* (a
//! link's spheres and capsules, an object's shapes; [`super::collision_rows`])
//! whose signed distance `d` is below `d_i` gives one row: the velocity
//! damper of Faverjon and Tournassoud (ICRA 1987; Kanoun, Lamiraux and
//! Wieber, IEEE T-RO 27(4), 2011)
//!
//! `ḋ = ∇d(q) . q̇ + ∂d/∂t >= -ξ (d - d_s) / (d_i - d_s)`,
//!
//! with `d_s` the margin (the distance to keep), `ξ` the gain \[m/s\] (the
//! largest approach speed at the edge of the influence zone, falling
//! linearly to zero at the margin) and `∂d/∂t` the closing of a moving
//! object (its velocity at the witness point against the normal,
//! `Controller::move_object`). `∇d` is the gradient of
//! [`crate::collision::Checker::contact_gradient`]: the normal against the
//! linear Jacobians of the two witness points.
//!
//! In discrete time the command is held for the tick, and the rule is
//! applied in its exact discretisation over the tick,
//! `d' - d_s >= (1 - α)(d - d_s)` with `α = 1 - exp(-ξ dt / (d_i - d_s))`
//! (`Damper::least_rate`): it never reaches the margin within a tick
//! (whatever `ξ dt`), a pair inside the margin returns to it without
//! overshooting, and under an acceleration limit the approach is also
//! bounded by the speed from which the pair can still stop before the
//! margin, [`super::viability::braking_speed`]`(d - d_s, dt, Δ)` with
//! `Δ = Σ_i |∇d_i| a_i dt` the largest change of `ḋ` per tick that the
//! acceleration box allows. Inside the margin the separation asked for is
//! at most [`escape_rate`]: a gradient ascent near the most a pair can
//! separate, which comes to rest there.
//!
//! The distance is linear in `q̇` to first order only: after the
//! projection, the rows' proxy pairs are evaluated at `q + q̇ dt` (moving
//! objects advanced by their velocities), and a row whose pair ends short
//! of its target (`d + r dt`, `r` the least rate) is tightened by the
//! shortfall and the projection repeated, up to [`CORRECTIONS`] times per
//! tick.
//!
//! The rows `∇d . q̇ >= c` join the per-joint box of the position,
//! velocity and acceleration limits in one projection: the command is the
//! point of the box and the rows nearest the tasks' command in the metric
//! of the tip's Jacobian ([`super::metric`], [`super::nearest_point`]).
//! Where they do not meet (a start in collision that the speed or
//! acceleration box cannot leave fast enough, or pairs pushing against
//! each other), the box wins and the rows yield in the least-squares sense
//! (their violations weighted `1e8` against the distance to the tasks'
//! command), as the position limit yields to the other two. A pair that no
//! joint moves (zero gradient) cannot be commanded and is left out.

use std::sync::Arc;

use nalgebra::Matrix6xX;

use crate::collision::{Checker, CollisionModel, CollisionWorkspace, Contact, PairContact, Scene};
use crate::error::{check_finite, Error, Result};
use crate::kinematics::fk::update_frames_from;
use crate::model::{Model, Transform};

use super::collision_rows::{ObjectVelocity, ProxyPair, World};
use super::metric::Metric;
use super::nearest_point::{NearestPoint, Projection};
use super::viability::braking_speed;

/// Default influence distance `d_i` \[m\].
pub const DEFAULT_INFLUENCE: f64 = 0.05;
/// Default damper gain `ξ` \[m/s\].
pub const DEFAULT_COLLISION_GAIN: f64 = 0.5;
/// Weight of a row's squared violation where the rows yield to the box.
const YIELD_WEIGHT: f64 = 1e8;
/// The joint speed along a pair's gradient \[rad/s\] at which a pair closer
/// than the margin is at most asked to separate: a pair near the most it can
/// separate (a small gradient) is not asked for large joint speeds.
pub const ESCAPE_RATE: f64 = 0.5;
/// The lever \[m/rad\] below which a pair closer than the margin is asked
/// to separate more slowly, in proportion to its gradient: near the most
/// it can separate (where the gradient vanishes) it comes to rest there
/// rather than hunting around it at [`ESCAPE_RATE`].
pub const ESCAPE_LEVER: f64 = 0.1;
/// Corrections of the rows after checking the next configuration, per tick.
pub const CORRECTIONS: usize = 3;
/// Gradients shorter than this \[m/rad\] are left out (no joint moves the pair).
const TINY_GRADIENT: f64 = 1e-9;

/// A collision limit: the robot's collision model, an optional scene, and
/// the damper's parameters (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionLimit {
    /// The robot's links, proxies and allowed-collision matrix.
    pub collision: Arc<CollisionModel>,
    /// World objects (`None`: self-collision only), in the frame of [`Model::base`].
    pub scene: Option<Scene>,
    /// `d_s`: the distance kept \[m\], `>= 0` and below the influence distance.
    pub margin: f64,
    /// `d_i`: pairs closer than this are constrained \[m\], finite and `> margin`.
    pub influence: f64,
    /// `ξ`: the approach speed allowed at the influence distance \[m/s\], finite and `> 0`.
    pub gain: f64,
}

impl CollisionLimit {
    /// The limit with the default margin (0), influence and gain.
    pub fn new(collision: Arc<CollisionModel>, scene: Option<Scene>) -> CollisionLimit {
        CollisionLimit {
            collision,
            scene,
            margin: 0.0,
            influence: DEFAULT_INFLUENCE,
            gain: DEFAULT_COLLISION_GAIN,
        }
    }

    /// Checks the parameters; `field` names the limit (`limits[k]`).
    /// Errors: [`Error::InvalidLimit`] naming `.margin`, `.influence` or `.gain`.
    pub fn check(&self, field: &str) -> Result<()> {
        let bad = |name: &str, value: f64, reason: &str| Error::InvalidLimit {
            field: format!("{field}.{name}"),
            value,
            reason: reason.into(),
        };
        if !(self.margin.is_finite() && self.margin >= 0.0) {
            return Err(bad("margin", self.margin, "must be finite and >= 0 [m]"));
        }
        if !(self.influence.is_finite() && self.influence > 0.0) {
            return Err(bad(
                "influence",
                self.influence,
                "must be finite and > 0 [m]",
            ));
        }
        if self.margin >= self.influence {
            return Err(bad(
                "margin",
                self.margin,
                &format!(
                    "must be below the influence distance {} [m]",
                    self.influence
                ),
            ));
        }
        if !(self.gain.is_finite() && self.gain > 0.0) {
            return Err(bad("gain", self.gain, "must be finite and > 0 [m/s]"));
        }
        Ok(())
    }
}

/// A checked [`CollisionLimit`] compiled for a model, with its own copy of
/// the scene and the objects' velocities (see [`Damper::set_scene`]).
#[derive(Debug, Clone)]
pub(super) struct Damper {
    checker: Checker,
    scene: Option<Scene>,
    velocities: Vec<ObjectVelocity>,
    margin: f64,
    influence: f64,
    gain: f64,
}

/// Per-workspace scratch of the collision limit.
#[derive(Debug, Clone)]
pub struct CollisionScratch {
    ws: CollisionWorkspace,
    pairs: Vec<PairContact>,
    proxies: Vec<(ProxyPair, Contact)>,
    gradient: Vec<f64>,
    rows: Vec<f64>,
    bounds: Vec<f64>,
    rows_of: Vec<Row>,
    qp: NearestPoint,
    metric: Metric,
    normal: Vec<f64>,
    x: Vec<f64>,
    clamped: Vec<f64>,
    next: Vec<f64>,
}

/// What a row was made from: its proxy pair, gradient norm, and
/// the distance it must keep after the tick, `d + r dt` \[m\] (`r` the
/// least rate of [`Damper::least_rate`]).
#[derive(Debug, Clone, Copy)]
struct Row {
    pair: ProxyPair,
    norm: f64,
    target: f64,
}

impl Damper {
    /// Compiles `limit` for `model`. Errors: those of [`CollisionLimit::check`],
    /// [`Error::CollisionModelMismatch`] for a collision model of another robot.
    pub fn new(model: &Model, limit: &CollisionLimit, field: &str) -> Result<Damper> {
        limit.check(field)?;
        let checker = Checker::new(model, &limit.collision, limit.scene.as_ref())?;
        let objects = limit.scene.as_ref().map_or(0, Scene::len);
        Ok(Damper {
            checker,
            scene: limit.scene.clone(),
            velocities: vec![ObjectVelocity::default(); objects],
            margin: limit.margin,
            influence: limit.influence,
            gain: limit.gain,
        })
    }

    /// The scene the limit keeps the robot away from.
    pub fn scene(&self) -> Option<&Scene> {
        self.scene.as_ref()
    }

    /// Replaces the scene (every object at rest); the robot's part of the
    /// checker is kept, the world's is compiled again.
    pub fn set_scene(&mut self, scene: Option<Scene>) {
        self.checker = self.checker.with_scene(scene.as_ref());
        self.velocities = vec![ObjectVelocity::default(); scene.as_ref().map_or(0, Scene::len)];
        self.scene = scene;
    }

    /// Moves object `name` to `pose`, moving on at `velocity` (the
    /// prediction over a tick; at rest when `None`). Errors:
    /// [`Error::UnknownObject`] for a name not in the scene (or no scene),
    /// those of [`Scene::move_object`] for a pose that is not rigid,
    /// [`Error::NonFinite`] for a velocity that is not finite.
    pub fn move_object(
        &mut self,
        name: &str,
        pose: Transform,
        velocity: Option<ObjectVelocity>,
    ) -> Result<()> {
        let velocity = velocity.unwrap_or_default();
        let parts = [velocity.linear.as_slice(), velocity.angular.as_slice()].concat();
        check_finite(&format!("velocity of {name:?}"), &parts)?;
        let Some(scene) = self.scene.as_mut() else {
            return Err(Error::UnknownObject {
                name: name.into(),
                reason: "the collision limit has no scene".into(),
            });
        };
        scene.move_object(name, pose)?;
        let i = scene.names().iter().position(|n| *n == name);
        self.velocities[i.expect("moved, so present")] = velocity;
        self.checker = self.checker.with_scene(self.scene.as_ref());
        Ok(())
    }

    /// Scratch for this limit.
    pub fn scratch(&self) -> CollisionScratch {
        let n = self.checker.model().dof();
        CollisionScratch {
            ws: self.checker.workspace(),
            pairs: Vec::new(),
            proxies: Vec::new(),
            gradient: vec![0.0; n],
            rows: Vec::new(),
            bounds: Vec::new(),
            rows_of: Vec::new(),
            qp: NearestPoint::default(),
            metric: Metric::identity(n),
            normal: Vec::with_capacity(4 * n),
            x: Vec::with_capacity(2 * n),
            clamped: Vec::with_capacity(n),
            next: Vec::with_capacity(n),
        }
    }

    fn world<'a>(&'a self, ws: &'a CollisionWorkspace) -> World<'a> {
        World {
            collision: self.checker.collision(),
            scene: self.scene.as_ref(),
            velocities: &self.velocities,
            frames: &ws.kinematics.frames,
        }
    }

    /// The least rate `r` \[m/s\] of a pair at distance `d` for a tick of
    /// `dt`: the discrete damper `d' - d_s >= (1 - α)(d - d_s)`,
    /// `α = 1 - exp(-ξ dt / (d_i - d_s))`, the exact discretisation of
    /// `ḋ = -ξ (d - d_s) / (d_i - d_s)` over the tick, as `r = -α (d - d_s) / dt`;
    /// outside the margin no faster than the pair can still stop before it
    /// (`braking_speed`, `step` the largest change of `ḋ` per tick), inside
    /// it no faster than [`escape_rate`] for the gradient norm `norm`.
    fn least_rate(&self, d: f64, dt: f64, step: f64, norm: f64) -> f64 {
        let gap = d - self.margin;
        let alpha = -(-self.gain * dt / (self.influence - self.margin)).exp_m1();
        let rate = -alpha * gap / dt;
        if gap >= 0.0 {
            rate.max(-braking_speed(gap, dt, step))
        } else {
            rate.min(escape_rate(norm))
        }
    }

    /// The rows `g_k . q̇ >= c_k` at `q` for a tick `dt` (unit `g_k`), into
    /// `s.rows` / `s.bounds`, one per proxy pair within the influence
    /// distance ([`super::collision_rows`]); returns the least distance of
    /// a close pair (`inf` when none is within the influence distance).
    fn rows(&self, s: &mut CollisionScratch, q: &[f64], dt: f64, accel: Option<&[f64]>) -> f64 {
        let n = q.len();
        let model = self.checker.model();
        self.checker
            .contacts_unchecked(&mut s.ws, model.base(), q, self.influence, &mut s.pairs);
        let least = s
            .pairs
            .iter()
            .map(|p| p.contact.distance)
            .fold(f64::INFINITY, f64::min);
        let mut proxies = std::mem::take(&mut s.proxies);
        self.world(&s.ws)
            .proxy_contacts(&s.pairs, self.influence, &mut proxies);
        s.rows.clear();
        s.bounds.clear();
        s.rows_of.clear();
        for (pair, contact) in &proxies {
            self.checker
                .contact_gradient(&s.ws, &pair.ends(*contact), &mut s.gradient)
                .expect("the gradient has the model's length");
            let norm = s.gradient.iter().map(|g| g * g).sum::<f64>().sqrt();
            if norm < TINY_GRADIENT {
                continue;
            }
            let step = accel.map_or(f64::INFINITY, |a| {
                s.gradient
                    .iter()
                    .zip(a)
                    .map(|(g, a)| g.abs() * a)
                    .sum::<f64>()
                    * dt
            });
            let d = contact.distance;
            let rate = self.least_rate(d, dt, step, norm);
            let drift = self.world(&s.ws).drift(pair, contact);
            s.rows.extend(s.gradient[..n].iter().map(|g| g / norm));
            s.bounds.push((rate - drift) / norm);
            s.rows_of.push(Row {
                pair: *pair,
                norm,
                target: d + rate * dt,
            });
        }
        s.proxies = proxies;
        least
    }

    /// Replaces `out` (the tasks' command, inside the box `[lo, hi]`
    /// already) by the point of the box and the rows nearest `v` (the
    /// command before the box) in the metric of the tip Jacobian `jacobian`
    /// ([`super::metric`]), then checks the rows' pairs at the next
    /// configuration `q + out dt` and, where one falls short of its row's
    /// target distance (the second-order term of a tick's motion along a
    /// curved path), tightens that row by the shortfall and projects again
    /// (at most [`CORRECTIONS`] times). Returns (rows, least distance,
    /// whether the rows yielded to the box).
    #[allow(clippy::too_many_arguments)]
    pub fn enforce(
        &self,
        s: &mut CollisionScratch,
        q: &[f64],
        dt: f64,
        accel: Option<&[f64]>,
        (v, jacobian): (&[f64], &Matrix6xX<f64>),
        bounds: &[(f64, f64)],
        out: &mut [f64],
    ) -> (usize, f64, bool) {
        let n = q.len();
        let least = self.rows(s, q, dt, accel);
        let rows = s.bounds.len();
        if rows == 0 {
            return (0, least, false);
        }
        s.metric = Metric::new(jacobian);
        s.clamped.clear();
        s.clamped.extend_from_slice(&out[..n]);
        let mut yielded = self.project(s, v, bounds, out);
        for _ in 0..CORRECTIONS {
            if yielded || !self.tighten(s, q, dt, out) {
                break;
            }
            out[..n].copy_from_slice(&s.clamped);
            yielded = self.project(s, v, bounds, out);
        }
        (rows, least, yielded)
    }

    /// The point of the box and the rows nearest `v` in the metric `W` of
    /// [`super::metric`] into `out` (which holds the box's point on entry);
    /// whether the rows yielded.
    fn project(
        &self,
        s: &mut CollisionScratch,
        v: &[f64],
        bounds: &[(f64, f64)],
        out: &mut [f64],
    ) -> bool {
        let (n, rows) = (bounds.len(), s.bounds.len());
        // The rows as they stand: the box's point is feasible, keep it.
        let met = (0..rows).all(|k| dot(&s.rows[k * n..(k + 1) * n], &out[..n]) >= s.bounds[k]);
        if met {
            return false;
        }
        s.qp.clear(n);
        push_box(&mut s.qp, &s.metric, bounds, n, &mut s.normal);
        for k in 0..rows {
            s.metric
                .normal(&s.rows[k * n..(k + 1) * n], &mut s.normal[..n]);
            s.qp.push(&s.normal[..n], s.bounds[k]);
        }
        s.x.clear();
        s.x.resize(n, 0.0);
        s.metric.forward(v, &mut s.x);
        let yielded = s.qp.solve(&mut s.x) == Projection::Infeasible;
        if yielded {
            self.yield_to_box(s, n, v, bounds);
        }
        s.metric.back(&mut s.x[..n]);
        for i in 0..n {
            out[i] = s.x[i].max(bounds[i].0).min(bounds[i].1);
        }
        yielded
    }

    /// The rows' proxy pairs at `q + out dt`, the scene's objects advanced
    /// by their velocities: tightens every row whose pair ends below its
    /// target distance by the shortfall (the rate it lacked over the tick);
    /// whether any was.
    fn tighten(&self, s: &mut CollisionScratch, q: &[f64], dt: f64, out: &[f64]) -> bool {
        s.next.clear();
        s.next.extend(q.iter().zip(out).map(|(q, v)| q + v * dt));
        let model = self.checker.model();
        update_frames_from(model, &mut s.ws.kinematics, model.base(), &s.next);
        let world = self.world(&s.ws);
        let mut tightened = false;
        for (row, bound) in s.rows_of.iter().zip(s.bounds.iter_mut()) {
            let Some(reached) = world.contact(&row.pair, dt).map(|c| c.distance) else {
                continue;
            };
            if reached < row.target {
                *bound += (row.target - reached) / (dt * row.norm);
                tightened = true;
            }
        }
        tightened
    }

    /// The box kept and the rows met in the least-squares sense: variables
    /// `(y, σ)` (`y = Lᵀ q̇`, [`super::metric`]), rows
    /// `L⁻¹ g_k . y + σ_k / sqrt(W) >= c_k`, `σ >= 0`, the objective
    /// `|y - Lᵀ v|² + |σ|²` (always feasible); `y` left in `s.x[..n]`.
    fn yield_to_box(&self, s: &mut CollisionScratch, n: usize, v: &[f64], bounds: &[(f64, f64)]) {
        let rows = s.bounds.len();
        let dim = n + rows;
        let w = YIELD_WEIGHT.sqrt().recip();
        s.qp.clear(dim);
        push_box(&mut s.qp, &s.metric, bounds, dim, &mut s.normal);
        for k in 0..rows {
            s.qp.push_axis(n + k, 1.0, 0.0);
            s.normal[n..].fill(0.0);
            s.metric
                .normal(&s.rows[k * n..(k + 1) * n], &mut s.normal[..n]);
            s.normal[n + k] = w;
            s.qp.push(&s.normal[..dim], s.bounds[k]);
        }
        s.x.clear();
        s.x.resize(dim, 0.0);
        s.metric.forward(v, &mut s.x[..n]);
        if s.qp.solve(&mut s.x) == Projection::Infeasible {
            // Rounding only (the box alone is always feasible): the box's point.
            s.metric.forward(v, &mut s.x[..n]);
        }
    }
}

/// The largest separation rate \[m/s\] asked of a pair closer than the
/// margin whose gradient has norm `norm` \[m/rad\]: `ω |∇d| min(1, |∇d| / L)`,
/// `ω` = [`ESCAPE_RATE`], `L` = [`ESCAPE_LEVER`]; the joint speed it needs
/// is `ω` where the gradient is at least `L`, and falls with the gradient
/// below (a gradient ascent `q̇ = (ω / L) ∇d`, which rests at the pair's
/// largest separation).
pub fn escape_rate(norm: f64) -> f64 {
    ESCAPE_RATE * norm * (norm / ESCAPE_LEVER).min(1.0)
}

/// The finite sides of the box `[lo_i, hi_i]` of the first variables, as
/// constraints on `y = Lᵀ q̇` (`±L⁻¹ e_i . y >= ±lo_i`) of `dim` variables;
/// `normal` is scratch of `dim` entries at least.
fn push_box(
    qp: &mut NearestPoint,
    metric: &Metric,
    bounds: &[(f64, f64)],
    dim: usize,
    normal: &mut Vec<f64>,
) {
    let n = bounds.len();
    normal.resize(n + dim, 0.0);
    let (axis, row) = normal.split_at_mut(n);
    for (i, &(lo, hi)) in bounds.iter().enumerate() {
        if !(lo.is_finite() || hi.is_finite()) {
            continue;
        }
        axis.fill(0.0);
        axis[i] = 1.0;
        row.fill(0.0);
        metric.normal(axis, &mut row[..n]);
        if lo.is_finite() {
            qp.push(row, lo);
        }
        if hi.is_finite() {
            row[..n].iter_mut().for_each(|x| *x = -*x);
            qp.push(row, -hi);
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
