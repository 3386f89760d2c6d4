//! The iterative IK methods of thesis section 5, one file per method.
//!
//! An iterative method implements [`Method`]: given the task error, the task
//! Jacobian, `q` and the limits ([`StepInput`]) it fills one [`Step`]; the one
//! loop in [`crate::solve`] does everything else. Each method file exports
//! its [`MethodInfo`] (id, one-line description, whether it handles joint
//! limits, parameters with documented defaults) and a constructor from
//! [`Params`].
//!
//! This module holds the step methods only and imports nothing from
//! [`crate::solve`]: the registry of every solver id (these methods, `auto`
//! and the direct analytic solvers) is [`crate::solve::registry`] (see
//! ARCHITECTURE.md; moved there by issue 13, see CHANGELOG.md).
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
pub mod weighting;

use std::fmt::Debug;

pub use base::{Scratch, Step, StepInput};
pub use params::{ParamSpec, ParamValue, Params, MAX_PARAMS};

use crate::kinematics::Workspace;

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

/// Description of one solver id (an iterative method here, or a direct
/// solver of [`crate::solve::registry`]), as listed by
/// [`crate::solve::registry::all`].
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
