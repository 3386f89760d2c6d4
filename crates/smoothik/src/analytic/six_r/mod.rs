//! The 6R families (thesis section 4.2's decoupling, generalised; the
//! Paden-Kahan subproblems after ik-geo, Elias and Wen 2024): arms whose
//! joint axes make the closed form possible, recognised from the axes (and
//! proven to fit: the structural conditions, rank 6, reproduction), for DH
//! and URDF models alike.
//!
//! | file | what is inside |
//! |---|---|
//! | [`family`] | recognition from the joint axes: [`FamilyName`] (`ur`: three parallel axes; `spherical_wrist`) and the structural conditions of each closed form |
//! | [`proof`] | what recognition proves beyond the pattern (shared with the 7R families): rank 6, and the closed form reproduces sampled configurations |
//! | [`solve`] | the reference closed forms, every solution, in product-of-exponentials form |
//! | [`fast`] (+ `fast_forms`, `chain`, `axis`) | the same equations on precomputed axis data, angles as `(cos, sin)`, no allocation ([`fast::Fast6`]); its FK in joint frames |
//! | [`solver`] | the solver [`SixR`]: every solution ranked and fitted into the limits, and the nearest within-limits one for `auto` |
//! | [`closed_form`] | its [`ClosedForm`](crate::analytic::ClosedForm) for `auto`, trajectories and path mode (recognition ends here: [`family_of`]) |
//!
//! Built-ins and real URDFs: `ur5` and the UR5 URDF are `"ur"`, `puma560`
//! is `"spherical_wrist"` (docs/analytic.md).

mod axis;
mod chain;
pub mod closed_form;
pub mod family;
pub mod fast;
mod fast_forms;
pub mod proof;
pub mod solve;
pub mod solver;

pub use closed_form::{family_of, SixR, SixRSolutions};
pub use family::FamilyName;
