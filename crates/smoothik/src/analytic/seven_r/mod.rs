//! The 7R families with one free parameter (thesis section 4.4.3's
//! parametrisation, generalised): SRS arms such as the iiwa (free: the
//! swivel angle, after Shimizu et al. 2008) and Panda-like arms (free:
//! `q7`, after He and Liu 2021), recognised from the joint axes; at a fixed
//! free value each reduces to 6R subproblems.
//!
//! | file | what is inside |
//! |---|---|
//! | [`family`] | recognition from the joint axes and the structural conditions of each closed form: [`Family7`] |
//! | [`solve`] | the closed forms at one free value (product of exponentials, Paden-Kahan) |
//! | [`srs`], [`panda`] | each family's equations on constants precomputed at recognition |
//! | [`trig`] | fixed-size sub-steps with every angle as `(cos, sin)` |
//! | [`fk`] | a fixed-size FK of the recognised arm, for confirmation |
//! | `confirm`, `polish` | FK confirmation of each candidate, and the rare Newton polish |
//! | [`solver`] | the solver [`SevenR`] (recognition ends here, with the checks of [`six_r::proof`](crate::analytic::six_r::proof): [`family7_of`]): all solutions, the free value of a `q`, nearest |
//! | [`bands`] | the feasible bands of the free parameter, holes between samples found |
//! | [`closed_form`] | its [`ClosedForm`](crate::analytic::ClosedForm) for `auto`, trajectories and path mode |
//!
//! Built-ins and real URDFs: `iiwa14` and the iiwa URDF are `"srs"`,
//! `panda` and the Panda URDF are `"panda"` (docs/analytic.md).

pub mod bands;
pub mod closed_form;
mod confirm;
pub mod family;
pub mod fk;
pub mod panda;
mod polish;
pub mod solve;
pub mod solver;
pub mod srs;
pub mod trig;

pub use closed_form::seven_r_closed_form;
pub use family::Family7;
pub use solver::{
    family7_of, FreeBand, SevenR, SevenRSolutions, SEVEN_R_BAND_SAMPLES, SEVEN_R_SEARCH_STEP,
};
