//! Analytic inverse kinematics (thesis section 4), in three tiers:
//!
//! 1. Shared pieces, at the top: [`subproblems`] (the one-angle equation
//!    `a cos x + b sin x = c`, the two-link planar arm, the spherical wrist,
//!    the wrist-centre decoupling; singularity-safe), [`paden_kahan`] (the
//!    Paden-Kahan subproblems on rotations), [`solution`] ([`Solution`],
//!    [`Cost`], [`Interval`]), [`raw`] (raw solutions before ranking),
//!    `family` (DH rows compared joint by joint) and `optimise` (a cost over
//!    a sampled free parameter); [`closed_form`], the [`ClosedForm`] trait
//!    through which generic code reaches a family.
//! 2. One folder per family, each a solver struct built from a [`Model`](crate::model::Model)
//!    (which it checks is of the family, else
//!    [`crate::Error::AnalyticNotApplicable`]; base, flange and tool are
//!    honoured):
//!
//!    | folder | family | thesis / paper |
//!    |---|---|---|
//!    | [`planar`] | planar 3R, and 3R as a redundant arm for a position | 4.1.1, 4.4.1 |
//!    | [`laparoscopic`](mod@laparoscopic) | the laparoscopic arm through a trocar | 4.4.2 |
//!    | [`wam`](mod@wam) | the Barrett WAM over the swivel angle, bands, continuity | 4.4.3, 6.2 |
//!    | [`six_r`](mod@six_r) | 6R arms recognised from their axes: `ur`, `spherical_wrist` | 4.2; Paden-Kahan, ik-geo |
//!    | [`seven_r`](mod@seven_r) | 7R arms with one free value: `srs` (swivel), `panda` (`q7`) | 4.4.3; Shimizu 2008, He and Liu 2021 |
//!
//! 3. The entry points (`entry.rs`, re-exported here): free functions
//!    taking `(model, goal, ...)`; [`family_name`] names any model's family
//!    (docs/analytic.md lists them).
//!
//! Generic code (`solve`, path mode, the controller) reaches a family only
//! through the [`ClosedForm`] trait, got once per model from
//! [`closed_form_for`] (`families.rs` lists the recognisers).
//!
//! Every solver returns [`Solution`]s (`q`, `within_limits`, `cost`,
//! `swivel`, `branch`, `exact`), ranked best first (within limits first,
//! then by cost) and distinct; an unreachable goal gives an empty list, not
//! an error. Deviations from the printed thesis equations (typos found by
//! deriving each relation from the built-in DH tables) are stated where the
//! relation is used.

pub mod closed_form;
mod entry;
mod families;
mod family;
pub mod laparoscopic;
mod optimise;
pub mod paden_kahan;
pub mod planar;
pub mod raw;
pub mod seven_r;
pub mod six_r;
pub mod solution;
pub mod subproblems;
pub mod wam;

pub use closed_form::{
    ClosedForm, Continuity, Resolution, SeedSet, Stop, CANDIDATE_SAMPLES, MAX_SEEDS, NEVER,
};
pub use entry::*;
pub use families::closed_form_for;
pub use laparoscopic::Laparoscopic;
pub use planar::Planar3r;
pub use raw::{RankedRaw, Raw, RawSet};
pub use seven_r::{
    family7_of, seven_r_closed_form, Family7, FreeBand, SevenR, SevenRSolutions,
    SEVEN_R_BAND_SAMPLES, SEVEN_R_SEARCH_STEP,
};
pub use six_r::{family_of, FamilyName, SixR, SixRSolutions};
pub use solution::{Branch, Cost, Interval, Solution, WAM_WEIGHTS};
pub use wam::{
    Band, FixedJoint, Wam, WamDims, WAM_BAND_SAMPLES, WAM_CONTINUITY_SAMPLES,
    WAM_CONTINUITY_SUB_POSES, WAM_SEARCH_STEP, WAM_SWIVEL_SAMPLES,
};
