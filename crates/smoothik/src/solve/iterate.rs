//! The one iteration loop shared by every iterative method (thesis Figure 13:
//! error, inverse operator, joint update, forward kinematics).

use super::options::{Options, CANCEL_INTERVAL};
use super::result::{Status, Stop};
use super::stop::StallDetector;
use super::trace::Trace;
use super::workspace::SolverWorkspace;
use crate::error::{Error, Result};
pub use crate::kinematics::task::fill_task_jacobian;
use crate::kinematics::task::{goal_distance, task_error};
use crate::kinematics::{compute_jacobian, update_frames, Goal};
use crate::linalg::mat::{norm, norm_inf};
use crate::methods::{Method, StepInput};
use crate::model::Model;

/// Runs `method` from the state already in `ws.q` until a stop rule fires.
///
/// Per iteration: FK, weighted task error, convergence check (by the
/// unweighted [`goal_distance`]), stop rules, task Jacobian, the method's
/// step, update `q += Δθ`. A non-finite step is not applied. Nothing here
/// allocates (the trace grows only past its preallocated room). Every
/// [`CANCEL_INTERVAL`] iterations (the first included) it asks `options.cancel`: a yes ends the
/// solve with [`Error::Cancelled`].
pub(crate) fn iterate(
    model: &Model,
    goal: &Goal,
    method: &dyn Method,
    options: &Options,
    ws: &mut SolverWorkspace,
    mut trace: Option<&mut Trace>,
) -> Result<Stop> {
    let (n, task) = (model.dof(), goal.task());
    let m = task.dim();
    ws.scratch.reset();
    let mut stall = StallDetector::new(options.stall_window);
    let mut last_step = f64::INFINITY;
    let mut k = 0;
    let status = loop {
        if k % CANCEL_INTERVAL == 0 && options.cancel.requested() {
            return Err(Error::Cancelled);
        }
        update_frames(model, &mut ws.kin, &ws.q[..n]);
        task_error(goal, &ws.kin.tool, &options.weights, &mut ws.error[..m]);
        let error = norm(&ws.error[..m]);
        if let Some(t) = trace.as_deref_mut() {
            t.push_state(&ws.q[..n], error);
        }
        if !error.is_finite() {
            break Status::NonFinite;
        }
        let (dp, dr) = goal_distance(goal, &ws.kin.tool);
        if dp <= options.tol_position && dr <= options.tol_orientation {
            break Status::Converged;
        }
        if last_step <= options.min_step || stall.stalled(k, error) {
            break Status::Stalled;
        }
        if k >= options.max_iter {
            break Status::IterationLimit;
        }

        compute_jacobian(model, &mut ws.kin);
        fill_task_jacobian(task, &options.weights, &ws.kin.jacobian, &mut ws.jacobian);
        let input = StepInput {
            model,
            task,
            weights: options.weights,
            q: &ws.q[..n],
            error: &ws.error[..m],
            jacobian: &ws.jacobian,
            diagnostics: trace.is_some(),
        };
        method.step(&input, &mut ws.kin, &mut ws.scratch, &mut ws.step);
        let dq = &ws.step.dq[..n];
        last_step = norm_inf(dq);
        if !last_step.is_finite() {
            break Status::NonFinite;
        }
        if let Some(t) = trace.as_deref_mut() {
            t.push_step(&ws.step);
        }
        if ws.q[..n].iter().zip(dq).any(|(q, d)| !(q + d).is_finite()) {
            break Status::NonFinite;
        }
        for (q, d) in ws.q[..n].iter_mut().zip(dq) {
            *q += d;
        }
        k += 1;
    };
    Ok(Stop {
        status,
        iterations: k,
    })
}
