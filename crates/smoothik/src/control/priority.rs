//! Continuous task priority (thesis sections 5.3.9 and 5.4.2): the levels'
//! contributions, each in the continuous null space of the levels above.
//!
//! Per tick, in displacements (`Δq = q̇ dt` \[rad or m\]):
//!
//! 1. joint limits, level 0: `Δq = H e_1 dt` with `H = diag(h)` the
//!    activations of eq. (28) and `e_1 = -λ_jl (q - q_mid)` (eq. (35));
//! 2. each level `k` in order, with `P` the (continuous) null-space projector
//!    of the levels above (`P = I` at first) and `D = I - H`. Its tasks are
//!    weighted against each other: a weighted least-squares stack, each
//!    task's rows scaled by `sqrt(w_t / w_max)` (`w_max` the level's largest
//!    weight, so scaling every weight of a level changes nothing):
//!    - a level of joint-space tasks only (`J = I`) gives the prior
//!      `Δq += P D (v dt - Δq)` (`I^{⊕(I-H)} = I - H`, section 5.4.2), `v`
//!      the weighted mean of their desired velocities (the least-squares
//!      solution of their identity rows);
//!    - a level of Cartesian tasks stacks their rows into `J_k` with the
//!      error `e_k = min(1, K dt) e` and gives eq. (33):
//!      `Δq += K_k (e_k - J_k Δq)` with `K_k = P · op(J_k P)`. The default
//!      operator is the thesis's: `op = Ĵ^{(I-H)⊕}` (eq. (31)) of the
//!      smoothly filtered `Ĵ` (section 5.4.1), with the error part
//!      `K_k e_k` selectively damped (eqs. (37)-(38), `γ = γ_max dt`); up
//!      to 6 rows on the fixed-size path here, more (several frames, frame
//!      and position) or a mix with joint-space tasks (their identity rows
//!      appended) through [`super::stacked`], the same eq. (33) on a stack
//!      of any height;
//!    - then `P ← P - K_k J_k P` (`P (I - R)` for the smooth operators;
//!      zero after a level of joint-space tasks, which uses every remaining
//!      degree of freedom).
//!
//! Every piece is continuous in `q`, in the targets and in the activations,
//! so that a task or a limit entering or leaving changes the command
//! continuously, never by a switch.

use crate::kinematics::task::task_error;
use crate::kinematics::{Goal, TaskSpace, TaskWeights};
use crate::linalg::mat::{axpy, dot};
use crate::linalg::{MAX_DOF, MAX_TASK};
use crate::model::{Model, Transform};

use super::cartesian::cartesian_step;
use super::structured;

use super::frames::{self, FrameRef};
use super::stacked::{stacked_step, StackState};
use super::task::Task;
use super::workspace::ControlWorkspace;

pub use super::operator::InverseOperator;

/// A level's tasks with their resolved frames, row scales and row count.
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    /// The tasks, weighted within the level.
    pub tasks: Vec<Task>,
    pub(super) frames: Vec<Option<FrameRef>>,
    /// Cartesian rows.
    pub(super) rows: usize,
    /// `sqrt(w_t / w_max)` per task (0 when every weight of the level is 0).
    pub(super) scales: Vec<f64>,
    /// `sqrt(Σ w_t / w_max)` over the joint-space tasks.
    pub(super) joint_scale: f64,
    /// Whether the level has joint-space tasks.
    pub(super) joint_space: bool,
    /// Whether the level goes through the general stack ([`super::stacked`]):
    /// more than 6 Cartesian rows, or Cartesian and joint-space tasks together.
    pub(super) stacked: bool,
}

impl Level {
    /// Resolves the row scales of `tasks` (`frames` and `rows` as resolved);
    /// `stack` sends every Cartesian level through the general stack (the
    /// `continuous` operator, whose per-term pseudoinverses need its noise floor).
    pub(super) fn new(
        tasks: Vec<Task>,
        frames: Vec<Option<FrameRef>>,
        rows: usize,
        stack: bool,
    ) -> Level {
        let top = tasks.iter().map(Task::weight).fold(0.0, f64::max);
        let rel = |w: f64| if top > 0.0 { (w / top).sqrt() } else { 0.0 };
        let scales = tasks.iter().map(|t| rel(t.weight())).collect();
        let joint: f64 = tasks
            .iter()
            .filter(|t| !t.is_cartesian())
            .map(Task::weight)
            .sum();
        let joint_space = tasks.iter().any(|t| !t.is_cartesian());
        Level {
            stacked: rows > 0 && (stack || rows > MAX_TASK || joint_space),
            tasks,
            frames,
            rows,
            scales,
            joint_scale: rel(joint),
            joint_space,
        }
    }

    /// Rows of the level's stack: Cartesian rows, plus `dof` identity rows
    /// when it has joint-space tasks (0 for the levels that do not stack).
    pub(super) fn stack_rows(&self, dof: usize) -> usize {
        if self.stacked {
            self.rows + if self.joint_space { dof } else { 0 }
        } else {
            0
        }
    }
}

/// Where a task's target comes from in one step: the task itself, or a
/// per-call override (batches), one per targeted task in order.
pub(super) struct Targets<'a> {
    pub overrides: Option<&'a [super::Target]>,
    pub next: usize,
}

/// The weighted rows of a Cartesian task, scaled by `scale`, and its error
/// `scale W min(1, K dt) e` \[m, rad\]; returns the rows written.
#[allow(clippy::too_many_arguments)]
fn stack_cartesian(
    model: &Model,
    ws: &mut ControlWorkspace,
    task: &Task,
    frame: FrameRef,
    target: Option<&super::Target>,
    (dt, scale): (f64, f64),
    rows: &mut [[f64; MAX_DOF]],
    err: &mut [f64],
) -> usize {
    let pose = frames::pose(&ws.kin, frame);
    frames::jacobian(model, &ws.kin, frame, &mut ws.j6);
    let (space, goal, weights, gain) = match task {
        Task::Frame(t) => {
            let target = match target {
                Some(super::Target::Pose(p)) => p,
                _ => &t.target,
            };
            let w = TaskWeights {
                position: t.position_weight * scale,
                orientation: t.orientation_weight * scale,
            };
            (t.space, Goal::of_pose(t.space, target), w, t.gain)
        }
        Task::Position(t) => {
            let target = match target {
                Some(super::Target::Position(p)) => p,
                _ => &t.target,
            };
            let at = Transform::from_parts((*target).into(), Default::default());
            let w = TaskWeights {
                position: scale,
                orientation: scale,
            };
            (t.space, Goal::of_pose(t.space, &at), w, t.gain)
        }
        _ => return 0,
    };
    let d = space.dim();
    task_error(&goal, &pose, &weights, &mut err[..d]);
    let g = (gain * dt).min(1.0);
    err[..d].iter_mut().for_each(|e| *e *= g);
    for (r, &row) in space.rows().iter().enumerate() {
        let w = if space.is_orientation_row(r) {
            weights.orientation
        } else {
            weights.position
        };
        for (c, x) in rows[r][..model.dof()].iter_mut().enumerate() {
            *x = w * ws.j6[(row, c)];
        }
    }
    d
}

/// The desired velocity `v` of a joint-space task into `ws.v` \[rad/s\];
/// `target` overrides a posture's reference.
fn joint_space_velocity(
    model: &Model,
    ws: &mut ControlWorkspace,
    task: &Task,
    q: &[f64],
    target: Option<&super::Target>,
) {
    let n = model.dof();
    match task {
        Task::Posture {
            target: r, gain, ..
        } => {
            let r = match target {
                Some(super::Target::Configuration(c)) => c,
                _ => r,
            };
            for i in 0..n {
                ws.v[i] = gain * (r[i] - q[i]);
            }
        }
        Task::Manipulability { space, gain, .. } => {
            manipulability_gradient(model, ws, *space);
            for i in 0..n {
                ws.v[i] = gain * ws.grad[i];
            }
        }
        Task::JointCentring { gain, .. } => {
            crate::kinematics::criteria::joint_limit_potential_gradient(
                model,
                q,
                &mut ws.grad[..n],
            );
            for i in 0..n {
                let g = ws.grad[i];
                let s = if g.is_infinite() {
                    g.signum()
                } else {
                    g / (1.0 + g.abs())
                };
                ws.v[i] = -gain * s;
            }
        }
        _ => ws.v[..n].fill(0.0),
    }
}

/// `∇w` of the tool's manipulability in `space` into `ws.grad` (from the frames
/// and Jacobian of this tick).
fn manipulability_gradient(model: &Model, ws: &mut ControlWorkspace, space: TaskSpace) {
    let weights = TaskWeights::default();
    crate::kinematics::task::fill_task_jacobian(
        space,
        &weights,
        &ws.kin.jacobian,
        &mut ws.projected,
    );
    ws.svd2.compute(&ws.projected);
    let n = model.dof();
    crate::kinematics::criteria::manipulability_gradient_svd(
        model,
        &mut ws.kin,
        space,
        &weights,
        &ws.svd2,
        &mut ws.grad[..n],
    );
}

/// What one tick's levels share: the configuration, the tick \[s\], the
/// per-tick `γ = γ_max dt` \[rad\] and the inverse operator.
pub(super) struct Tick<'a> {
    pub q: &'a [f64],
    pub dt: f64,
    pub gamma: f64,
    pub op: &'a InverseOperator,
}

/// Adds level `level`'s contribution to `ws.dq` and updates the projector.
pub(super) fn apply_level(
    model: &Model,
    ws: &mut ControlWorkspace,
    level: &Level,
    tick: &Tick<'_>,
    targets: &mut Targets<'_>,
) {
    if level.stacked {
        return stacked_level(model, ws, level, tick, targets);
    }
    let (q, dt, gamma, op) = (tick.q, tick.dt, tick.gamma, tick.op);
    let n = model.dof();
    // Joint-space prior: Δq += P D (v dt - Δq).
    let mut prior = [0.0; MAX_DOF];
    let mut total = 0.0;
    for task in level.tasks.iter().filter(|t| !t.is_cartesian()) {
        let target = next_target(task, targets);
        joint_space_velocity(model, ws, task, q, target);
        let w = task.weight();
        axpy(w * dt, &ws.v[..n], &mut prior[..n]);
        total += w;
    }
    let has_joint_space = level.tasks.iter().any(|t| !t.is_cartesian());
    if total > 0.0 {
        let mut delta = [0.0; MAX_DOF];
        for i in 0..n {
            delta[i] = (prior[i] / total - ws.dq[i]) * (1.0 - ws.h[i]);
        }
        add_projected(ws, &delta[..n], n);
    }
    if level.rows > 0 {
        ws.jac.reset(level.rows, n);
        let mut offset = 0;
        let mut rows = [[0.0; MAX_DOF]; MAX_TASK];
        let mut err = [0.0; MAX_TASK];
        for ((task, frame), &scale) in level.tasks.iter().zip(&level.frames).zip(&level.scales) {
            if let Some(frame) = frame {
                let target = next_target(task, targets);
                let d = stack_cartesian(
                    model,
                    ws,
                    task,
                    *frame,
                    target,
                    (dt, scale),
                    &mut rows,
                    &mut err,
                );
                for r in 0..d {
                    ws.jac.row_mut(offset + r).copy_from_slice(&rows[r][..n]);
                    ws.err[offset + r] = err[r];
                }
                offset += d;
            }
        }
        cartesian_step(ws, op, gamma, n);
    }
    if has_joint_space {
        ws.p.reset(n, n);
        ws.p_identity = false;
    }
}

/// A stacked level ([`super::stacked`]): its tasks' rows in task order,
/// the joint-space ones merged into `dof` identity rows, then eq. (33).
fn stacked_level(
    model: &Model,
    ws: &mut ControlWorkspace,
    level: &Level,
    tick: &Tick<'_>,
    targets: &mut Targets<'_>,
) {
    let n = model.dof();
    let mut m = 0;
    let mut prior = [0.0; MAX_DOF];
    let mut total = 0.0;
    let mut rows = [[0.0; MAX_DOF]; MAX_TASK];
    let mut err = [0.0; MAX_TASK];
    for ((task, frame), &scale) in level.tasks.iter().zip(&level.frames).zip(&level.scales) {
        let target = next_target(task, targets);
        match frame {
            _ if scale == 0.0 => {}
            Some(frame) => {
                let sizes = (tick.dt, scale);
                let d =
                    stack_cartesian(model, ws, task, *frame, target, sizes, &mut rows, &mut err);
                ws.stack.jac[m..m + d].copy_from_slice(&rows[..d]);
                ws.stack.err[m..m + d].copy_from_slice(&err[..d]);
                m += d;
            }
            None => {
                joint_space_velocity(model, ws, task, tick.q, target);
                let w = task.weight();
                axpy(w * tick.dt, &ws.v[..n], &mut prior[..n]);
                total += w;
            }
        }
    }
    let mc = m;
    if level.joint_space && level.joint_scale > 0.0 {
        let s = level.joint_scale;
        for i in 0..n {
            let mut row = [0.0; MAX_DOF];
            row[i] = s;
            ws.stack.jac[m + i] = row;
            ws.stack.err[m + i] = if total > 0.0 {
                s * prior[i] / total
            } else {
                0.0
            };
        }
        m += n;
    }
    if m == 0 {
        return;
    }
    let s = level.joint_scale;
    if m == mc + n && structured::applies(ws, tick.op, mc, s) {
        return structured::structured_step(ws, tick.op, tick.gamma, (mc, s), n);
    }
    let mut free = [0.0; MAX_DOF];
    for (f, &h) in free[..n].iter_mut().zip(&ws.h[..n]) {
        *f = 1.0 - h;
    }
    let state = StackState {
        dq: &mut ws.dq,
        p: &mut ws.p,
        p_identity: &mut ws.p_identity,
        free: &free[..n],
    };
    stacked_step(&mut ws.stack, state, tick.op, tick.gamma, (m, mc));
    if ws.info.sigma_min.is_nan() {
        ws.info.sigma_min = ws.stack.sigma_min;
    }
}

fn next_target<'a>(task: &Task, targets: &mut Targets<'a>) -> Option<&'a super::Target> {
    if !task.has_target() {
        return None;
    }
    let i = targets.next;
    targets.next += 1;
    targets.overrides.map(|t| &t[i])
}

/// `ws.dq += P x`.
fn add_projected(ws: &mut ControlWorkspace, x: &[f64], n: usize) {
    if ws.p_identity {
        axpy(1.0, x, &mut ws.dq[..n]);
    } else {
        for i in 0..n {
            ws.dq[i] += dot(&ws.p.row(i)[..n], x);
        }
    }
}
