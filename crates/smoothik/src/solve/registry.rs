//! The registry of every solver id: the iterative methods of
//! [`crate::methods`] (run by the one loop), method `auto`
//! ([`crate::solve::auto`]) and the analytic WAM solvers `wam_analytic` and
//! `wam_analytic_theta3` ([`crate::solve::direct`]), each with its
//! [`MethodInfo`] (id, description, whether it handles joint limits,
//! parameters with documented defaults) and how to build it.
//!
//! A *direct* (non-iterative) solver is an entry with [`Builder::Direct`]
//! and a [`DirectFn`]: it is solved by that function instead of the loop,
//! and is listed, parametrised and benchmarked beside the iterative methods.
//! To add a solver, append an [`Entry`] to `REGISTRY`.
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
//! | `wam_analytic` | WAM closed form, `theta1` fixed and searched | 4.4.3 |
//! | `wam_analytic_theta3` | WAM closed form, `theta3` fixed and searched | 4.4.3 |
//! | `analytic` | closed form of a recognised 6R family, nearest solution | 4, 7 |
//! | `ur_analytic` | UR family closed form (axes 2-4 parallel) | 4, 7 |
//! | `spherical_wrist_analytic` | spherical-wrist closed form (intersecting shoulder) | 4.2, 7 |
//! | `srs_analytic` | S-R-S 7R closed form (iiwa), swivel searched | 4.4.3, 7 |
//! | `panda_analytic` | Panda-like 7R closed form, `q7` searched | 4, 7 |
//! | `auto` | DLS by Cholesky, limits, restarts in a budget (the solver to pick first) | beyond the thesis |
//!
//! (Moved here from `crate::methods` by issue 13; see CHANGELOG.md.)

use super::auto::entry as auto;
use super::direct::{seven_r_analytic, six_r_analytic, wam_analytic, wam_analytic_theta3};
use super::{IkResult, Options};
use crate::error::{Error, Result};
use crate::kinematics::Goal;
use crate::methods::{
    clamping, cont_tp_clamping, cont_tp_clamping_sf, dls, filtered, gradient_projection, pinv,
    sdls, smooth, smooth_filter, tp_clamping, transpose, weighting, Method, MethodInfo, Params,
};
use crate::model::Model;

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

/// A registry entry: a method's description and its constructor.
#[derive(Clone, Copy)]
pub struct Entry {
    /// The description.
    pub info: &'static MethodInfo,
    /// The constructor.
    pub builder: Builder,
    /// Whether the solver avoids collisions itself while it searches
    /// (`auto`); the others are judged when they stop
    /// ([`super::collision::judge`]).
    pub avoids_collision: bool,
}

impl std::fmt::Debug for Entry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.info.id)
    }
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
    direct(&wam_analytic::INFO, wam_analytic::solve),
    direct(&wam_analytic_theta3::INFO, wam_analytic_theta3::solve),
    direct(&six_r_analytic::INFO, six_r_analytic::solve),
    direct(&six_r_analytic::UR_INFO, six_r_analytic::solve_ur),
    direct(
        &six_r_analytic::SPHERICAL_INFO,
        six_r_analytic::solve_spherical,
    ),
    direct(&seven_r_analytic::SRS_INFO, seven_r_analytic::solve_srs),
    direct(&seven_r_analytic::PANDA_INFO, seven_r_analytic::solve_panda),
    Entry {
        info: &auto::INFO,
        builder: Builder::Direct(auto::solve),
        avoids_collision: true,
    },
];

const fn direct(info: &'static MethodInfo, solve: DirectFn) -> Entry {
    Entry {
        info,
        builder: Builder::Direct(solve),
        avoids_collision: false,
    }
}

const fn iterative(info: &'static MethodInfo, build: fn(&Params) -> Box<dyn Method>) -> Entry {
    Entry {
        info,
        builder: Builder::Iterative(build),
        avoids_collision: false,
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
