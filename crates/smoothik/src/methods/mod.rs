//! The IK methods of thesis section 5, one file per method, and the registry
//! that names them.
//!
//! An iterative method implements [`Method`]: given the task error, the task
//! Jacobian, `q` and the limits ([`StepInput`]) it fills one [`Step`]; the one
//! loop in [`crate::solve`] does everything else. Each method file exports
//! its [`MethodInfo`] (id, one-line description, whether it handles joint
//! limits, parameters with documented defaults) and a constructor from
//! [`Params`].
//!
//! The registry also holds *direct* (non-iterative) solvers, such as the
//! analytic WAM solvers `wam_analytic` and `wam_analytic_theta3`: an entry
//! with [`Builder::Direct`] and a [`DirectFn`] is solved by that function
//! instead of the loop, and is listed, parametrised and benchmarked beside
//! the iterative methods. To add one, append an [`Entry`] to `REGISTRY`.
//!
//! | id | method | thesis |
//! |---|---|---|
//! | `pinv` | Jacobian pseudoinverse | 5.3.1 |
//! | `transpose` | Jacobian transpose, step of eq. (17) | 5.3.2 |
//! | `dls` | damped least squares | 5.3.3 |
//! | `filtered` | numerical filtering | 5.3.3, eq. (18) |
//! | `sdls` | selectively damped least squares | 5.3.4, eq. (19) |
//! | `gradient_projection` | secondary gradient on the kernel | 5.3.5, eq. (20) |
//! | `tp_clamping` | task priority, joint limits first | 5.3.6, eqs. (21)-(23) |
//! | `weighting` | weighted least norm | 5.3.7, eqs. (24)-(26) |
//! | `clamping` | continuous joint clamping | 5.3.8, eqs. (27)-(28) |
//! | `cont_tp_clamping` | task priority with the continuous inverse | 5.3.9, eqs. (29)-(34) |
//! | `smooth_filter` | smooth eigenvalue filtering | 5.4.1 |
//! | `cont_tp_clamping_sf` | `cont_tp_clamping` on the filtered Jacobian | 5.4.1 + 5.3.9 |
//! | `smooth` | continuous clamping, smooth filter, selective damping | 5.4.2, eqs. (35)-(38) |
//! | `auto` | DLS by Cholesky, limits, restarts in a budget (the solver to pick first) | beyond the thesis |

pub mod auto;
pub mod base;
pub mod clamping;
pub mod cont_tp_clamping;
pub mod cont_tp_clamping_sf;
pub mod dls;
pub mod filtered;
pub mod gradient_projection;
pub mod params;
pub mod pinv;
pub mod sdls;
pub mod smooth;
pub mod smooth_filter;
pub mod tp_clamping;
pub mod transpose;
pub mod wam_analytic;
pub mod wam_analytic_theta3;
pub mod weighting;

use std::fmt::Debug;

pub use base::{Scratch, Step, StepInput};
pub use params::{ParamSpec, ParamValue, Params, MAX_PARAMS};

use crate::error::{Error, Result};
use crate::kinematics::{Goal, Workspace};
use crate::model::Model;
use crate::solve::{IkResult, Options};

/// An iterative IK method: computes one joint step at the current state.
pub trait Method: Send + Sync + Debug {
    /// Fills `out` with the step `Δθ` and its trace data. `kin` holds the
    /// frames and 6-D Jacobian at `input.q` (some methods need derivatives);
    /// `scratch` is preallocated space. Must not allocate.
    fn step(
        &self,
        input: &StepInput<'_>,
        kin: &mut Workspace,
        scratch: &mut Scratch,
        out: &mut Step,
    );

    /// Values the step records per iteration: 1 (`α`) unless the method
    /// damps each of the `task_dim` directions (then one `γ_s` each).
    fn step_width(&self, task_dim: usize) -> usize {
        let _ = task_dim;
        1
    }
}

/// A solver that is not iterated by the loop (e.g. an analytic solver):
/// given the model, goal, start `q0` (e.g. the reference configuration),
/// options and its parameters, it returns the result directly.
pub type DirectFn = fn(&Model, &Goal, &[f64], &Options, &Params) -> Result<IkResult>;

/// How to build the solver of a registry entry.
#[derive(Clone, Copy)]
pub enum Builder {
    /// An iterative method run by [`crate::solve`]'s loop.
    Iterative(fn(&Params) -> Box<dyn Method>),
    /// A direct solver.
    Direct(DirectFn),
}

/// Description of one method, as listed by [`all`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MethodInfo {
    /// The identifier users type, e.g. `smooth`.
    pub id: &'static str,
    /// One line: what the method does.
    pub description: &'static str,
    /// Whether the method takes joint limits into account.
    pub handles_limits: bool,
    /// Whether the method is iterated by the solver loop.
    pub iterative: bool,
    /// Thesis section and equations.
    pub section: &'static str,
    /// Its parameters, with defaults and ranges.
    pub params: &'static [ParamSpec],
}

/// A registry entry: a method's description and its constructor.
#[derive(Clone, Copy)]
pub struct Entry {
    /// The description.
    pub info: &'static MethodInfo,
    /// The constructor.
    pub builder: Builder,
}

const REGISTRY: &[Entry] = &[
    iterative(&pinv::INFO, pinv::build),
    iterative(&transpose::INFO, transpose::build),
    iterative(&dls::INFO, dls::build),
    iterative(&filtered::INFO, filtered::build),
    iterative(&sdls::INFO, sdls::build),
    iterative(&gradient_projection::INFO, gradient_projection::build),
    iterative(&tp_clamping::INFO, tp_clamping::build),
    iterative(&weighting::INFO, weighting::build),
    iterative(&clamping::INFO, clamping::build),
    iterative(&cont_tp_clamping::INFO, cont_tp_clamping::build),
    iterative(&smooth_filter::INFO, smooth_filter::build),
    iterative(&cont_tp_clamping_sf::INFO, cont_tp_clamping_sf::build),
    iterative(&smooth::INFO, smooth::build),
    Entry {
        info: &wam_analytic::INFO,
        builder: Builder::Direct(wam_analytic::solve),
    },
    Entry {
        info: &wam_analytic_theta3::INFO,
        builder: Builder::Direct(wam_analytic_theta3::solve),
    },
    Entry {
        info: &auto::INFO,
        builder: Builder::Direct(auto::solve),
    },
];

const fn iterative(info: &'static MethodInfo, build: fn(&Params) -> Box<dyn Method>) -> Entry {
    Entry {
        info,
        builder: Builder::Iterative(build),
    }
}

/// Every registered method, in the thesis's order.
pub fn all() -> impl Iterator<Item = &'static MethodInfo> {
    REGISTRY.iter().map(|e| e.info)
}

/// The ids of every registered method, in the thesis's order.
pub fn ids() -> Vec<&'static str> {
    all().map(|i| i.id).collect()
}

/// The registry entry of `id`; [`Error::UnknownMethod`] lists the valid ids.
pub fn entry(id: &str) -> Result<&'static Entry> {
    REGISTRY
        .iter()
        .find(|e| e.info.id == id)
        .ok_or_else(|| Error::UnknownMethod {
            name: id.to_string(),
            valid: ids().into_iter().map(String::from).collect(),
        })
}

/// The description of `id`; [`Error::UnknownMethod`] lists the valid ids.
pub fn info(id: &str) -> Result<&'static MethodInfo> {
    entry(id).map(|e| e.info)
}

/// The default parameters of `id`.
pub fn default_params(id: &str) -> Result<Params> {
    info(id).map(Params::defaults)
}
