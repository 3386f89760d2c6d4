//! The direct (non-iterative) solvers of the registry
//! ([`crate::solve::registry`]) that wrap a closed form: the analytic WAM
//! solvers `wam_analytic` and `wam_analytic_theta3` (thesis section 4.4.3),
//! and the 6R families' `analytic`, `ur_analytic`, `spherical_wrist_analytic`.
//! Each calls a public entry point of [`crate::analytic`] and wraps its
//! answer in an [`crate::solve::IkResult`] measured by independent FK.
//!
//! These are the registry adapters of solver ids that name a robot; the rest
//! of `solve` reaches analytic families only through
//! [`crate::analytic::ClosedForm`] (see ARCHITECTURE.md).

pub mod seven_r_analytic;
pub mod six_r_analytic;
pub mod wam_analytic;
pub mod wam_analytic_theta3;
