//! A method configured with its parameters, ready to solve many goals.

use super::collision::{judge, CollisionScratch};
use super::iterate::iterate;
use super::options::Options;
use super::registry::{self, Builder, Entry};
use super::result::IkResult;
use super::trace::Trace;
use super::validate::check_inputs;
use super::workspace::SolverWorkspace;
use crate::error::Result;
use crate::kinematics::Goal;
use crate::methods::{Method, MethodInfo, ParamValue, Params};
use crate::model::Model;

/// A registered method (iterative or direct) with its parameters.
///
/// Build once with [`Solver::new`] / [`Solver::with_params`], then call
/// [`Solver::solve_with`] with a [`SolverWorkspace`] for allocation-free
/// repeated solves.
#[derive(Debug)]
pub struct Solver {
    entry: &'static Entry,
    params: Params,
    method: Option<Box<dyn Method>>,
}

impl Solver {
    /// The method `id` with its default parameters; [`crate::Error::UnknownMethod`]
    /// lists the valid ids.
    pub fn new(id: &str) -> Result<Solver> {
        let entry = registry::entry(id)?;
        Ok(Solver::build(entry, Params::defaults(entry.info)))
    }

    /// The method `id` with parameter overrides by name (errors:
    /// [`crate::Error::UnknownMethod`], [`crate::Error::UnknownParameter`],
    /// [`crate::Error::ParameterOutOfRange`]).
    pub fn with_params(id: &str, overrides: &[(String, ParamValue)]) -> Result<Solver> {
        let entry = registry::entry(id)?;
        let params = Params::with_overrides(entry.info, overrides)?;
        Ok(Solver::build(entry, params))
    }

    /// The method that `params` belong to, with those parameters.
    pub fn from_params(params: Params) -> Result<Solver> {
        let entry = registry::entry(params.method().id)?;
        Ok(Solver::build(entry, params))
    }

    fn build(entry: &'static Entry, params: Params) -> Solver {
        let method = match entry.builder {
            Builder::Iterative(build) => Some(build(&params)),
            Builder::Direct(_) => None,
        };
        Solver {
            entry,
            params,
            method,
        }
    }

    /// Sets one parameter and rebuilds the method.
    pub fn set(&mut self, name: &str, value: impl Into<ParamValue>) -> Result<()> {
        self.params.set(name, value)?;
        *self = Solver::build(self.entry, self.params);
        Ok(())
    }

    /// The method's description.
    pub fn info(&self) -> &'static MethodInfo {
        self.entry.info
    }

    /// The parameters in use.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Solves from `q0` with a fresh workspace (allocates it; a direct
    /// method needs none and gets none).
    pub fn solve(
        &self,
        model: &Model,
        goal: &Goal,
        q0: &[f64],
        options: &Options,
    ) -> Result<IkResult> {
        if let Builder::Direct(solve) = self.entry.builder {
            check_inputs(model, goal, q0, options)?;
            let result = solve(model, goal, q0, options, &self.params)?;
            return Ok(self.judged(q0, options, &mut CollisionScratch::new(), result));
        }
        self.solve_with(model, goal, q0, options, &mut SolverWorkspace::new(model))
    }

    /// `result` judged by `options.collision` ([`judge`]) unless the method
    /// avoids collisions itself (`auto`) or nothing is checked.
    fn judged(
        &self,
        q0: &[f64],
        options: &Options,
        scratch: &mut CollisionScratch,
        mut result: IkResult,
    ) -> IkResult {
        if let Some(check) = options.collision.as_ref() {
            if !self.entry.avoids_collision {
                judge(check, scratch, q0, &mut result);
            }
        }
        result
    }

    /// Solves from `q0` reusing `ws` (resized if made for another model's size).
    ///
    /// Errors (before any iteration): see [`super::validate::check_inputs`].
    /// `q0` outside the limits is allowed and flagged in
    /// [`IkResult::q0_within_limits`].
    pub fn solve_with(
        &self,
        model: &Model,
        goal: &Goal,
        q0: &[f64],
        options: &Options,
        ws: &mut SolverWorkspace,
    ) -> Result<IkResult> {
        check_inputs(model, goal, q0, options)?;
        let method = match (&self.method, self.entry.builder) {
            (Some(method), _) => method.as_ref(),
            (None, Builder::Direct(solve)) => {
                let result = solve(model, goal, q0, options, &self.params)?;
                return Ok(self.judged(q0, options, &mut ws.collision, result));
            }
            (None, Builder::Iterative(_)) => unreachable!("iterative solvers hold their method"),
        };
        ws.fit(model);
        let n = model.dof();
        ws.q[..n].copy_from_slice(q0);
        let mut trace = options.trace.then(|| {
            Trace::with_capacity(n, method.step_width(goal.task().dim()), options.max_iter)
        });
        let stop = iterate(model, goal, method, options, ws, trace.as_mut())?;
        let q = ws.q[..n].to_vec();
        let result = IkResult::new(model, goal, q, q0, stop, self.params, trace);
        Ok(self.judged(q0, options, &mut ws.collision, result))
    }
}
