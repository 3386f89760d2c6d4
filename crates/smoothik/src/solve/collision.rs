//! Collision checks of a solve: the robot's proxies against themselves and
//! a scene ([`crate::collision::Checker`]), with a clearance margin.
//!
//! A solve with [`Options::collision`](super::Options::collision) set calls
//! an answer *converged* only when it also is collision-free by the
//! proxies, refined on the links' exact geometry where the collision model
//! has it (a pair the proxies call closer than the margin is decided on the
//! meshes: `collision/checker/exact.rs`): every checked pair (not disabled by the robot's ACM, not
//! allowed by the scene) has a signed distance of at least `margin` m. The
//! result carries the least signed distance less the margin
//! ([`IkResult::distance`](super::IkResult::distance): `>= 0` free, `< 0`
//! in collision) and the same at the start
//! ([`IkResult::start_distance`](super::IkResult::start_distance)). A
//! result that meets the goal but collides has status
//! [`Status::Collision`].
//!
//! `auto` keeps distances as constraints inside its local step (a
//! velocity damper, `auto/damper.rs`), filters every closed-form branch and
//! sweeps the free parameter of the 7R families (`auto/avoid.rs`); every
//! other method is judged after it stops ([`judge`]).
//!
//! Sharing: a [`CollisionCheck`] holds its compiled checker in an [`Arc`],
//! so cloning it (into every batch row's options) costs a reference count;
//! each thread keeps its scratch in a [`CollisionScratch`] (allocated once
//! per checker and thread, reused by every later query).

use std::sync::Arc;

use super::result::{IkResult, Status};
use crate::collision::{Checker, CollisionModel, CollisionWorkspace, Scene};
use crate::error::{Error, Result};
use crate::model::{Model, Transform};

/// The clearance the velocity damper keeps beyond the margin \[m\]: its
/// safety distance is `d_s = margin + SAFETY`, so that the first-order
/// constraint, which a finite step can overshoot slightly, still ends at
/// or beyond the margin.
pub const SAFETY: f64 = 1e-3;

/// What a solve checks for collisions: a compiled checker (robot proxies,
/// ACM, scene), the clearance `margin` \[m\] and the world pose of the
/// chain's root used for the checks (the model's base unless a batch row
/// gives its own).
///
/// **Deferred distances** ([`CollisionCheck::deferred`]): a solve with a
/// deferred check decides free or not by the boolean check alone (it stops
/// at the first pair closer than the margin: about 22 k instructions on
/// the UR5's covers against 39 k for the distance query) and leaves
/// [`IkResult::distance`] and [`IkResult::start_distance`] `None`; the
/// caller measures them when it needs them ([`CollisionCheck::distance`]
/// at `q` and `q0`: the Python binding on first read). Distances are still
/// measured where the search ranks colliding candidates.
#[derive(Debug, Clone)]
pub struct CollisionCheck {
    checker: Arc<Checker>,
    margin: f64,
    base: Transform,
    deferred: bool,
}

/// Two checks are equal when they share one checker, margin, base and
/// deferral.
impl PartialEq for CollisionCheck {
    fn eq(&self, other: &CollisionCheck) -> bool {
        Arc::ptr_eq(&self.checker, &other.checker)
            && self.margin == other.margin
            && self.base == other.base
            && self.deferred == other.deferred
    }
}

impl CollisionCheck {
    /// A check with `checker` (its robot's base) and clearance `margin` \[m\].
    ///
    /// Errors: [`Error::ParameterOutOfRange`] for a margin that is not finite.
    pub fn new(checker: Arc<Checker>, margin: f64) -> Result<CollisionCheck> {
        if !margin.is_finite() {
            return Err(CollisionCheck::margin_error(margin));
        }
        let base = *checker.model().base();
        Ok(CollisionCheck {
            checker,
            margin,
            base,
            deferred: false,
        })
    }

    /// The refusal of a margin that is not finite
    /// ([`Error::ParameterOutOfRange`]).
    pub fn margin_error(margin: f64) -> Error {
        Error::ParameterOutOfRange {
            name: "margin".into(),
            value: margin,
            reason: "must be finite [m] (a clearance > 0, or < 0 to allow that much \
                     overlap of the proxies)"
                .into(),
        }
    }

    /// The check of `model` with `collision` against `scene` (`None`: self
    /// only), self-collision on or off, clearance `margin`; `None` when
    /// nothing is left to check (no scene and self-collision off).
    /// Self-collision off is compiled as a scene that allows every pair of
    /// links.
    ///
    /// Errors: as [`Checker::new`] and [`CollisionCheck::new`].
    pub fn build(
        model: &Model,
        collision: &CollisionModel,
        scene: Option<&Scene>,
        self_collision: bool,
        margin: f64,
    ) -> Result<Option<CollisionCheck>> {
        let checker = match (scene, self_collision) {
            (None, false) => return Ok(None),
            (scene, true) => Checker::new(model, collision, scene)?,
            (Some(scene), false) => {
                Checker::new(model, collision, Some(&world_only(collision, scene)))?
            }
        };
        CollisionCheck::new(Arc::new(checker), margin).map(Some)
    }

    /// The same check with the chain's root at `base` (world frame).
    pub fn with_base(&self, base: Transform) -> CollisionCheck {
        CollisionCheck {
            base,
            ..self.clone()
        }
    }

    /// The same check with its distances deferred (see the type's
    /// documentation).
    pub fn deferred(&self) -> CollisionCheck {
        CollisionCheck {
            deferred: true,
            ..self.clone()
        }
    }

    /// Whether the distances are deferred ([`CollisionCheck::deferred`]).
    pub fn is_deferred(&self) -> bool {
        self.deferred
    }

    /// Whether `q` (`dof` finite values) is free, with its padded distance
    /// when the check measures distances (`None` when deferred: then the
    /// boolean check decides).
    pub fn assess(&self, ws: &mut CollisionWorkspace, q: &[f64]) -> (bool, Option<f64>) {
        if self.deferred {
            (!self.collides(ws, q), None)
        } else {
            let d = self.distance(ws, q);
            (d >= 0.0, Some(d))
        }
    }

    /// The padded distance at the start `q0` for a result: `None` when
    /// deferred.
    pub fn start_distance(&self, ws: &mut CollisionWorkspace, q0: &[f64]) -> Option<f64> {
        (!self.deferred).then(|| self.distance(ws, q0))
    }

    /// The padded distance of a result's `q` (`-inf` when not finite: a
    /// solve that diverged), whether deferred or not: what
    /// [`IkResult::distance`] holds when measured.
    pub fn result_distance(&self, ws: &mut CollisionWorkspace, q: &[f64]) -> f64 {
        if q.iter().all(|x| x.is_finite()) {
            self.distance(ws, q)
        } else {
            f64::NEG_INFINITY
        }
    }

    /// The compiled checker.
    pub fn checker(&self) -> &Checker {
        &self.checker
    }

    /// The shared checker.
    pub fn shared_checker(&self) -> &Arc<Checker> {
        &self.checker
    }

    /// The clearance \[m\].
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// The world pose of the chain's root used by the checks.
    pub fn base(&self) -> &Transform {
        &self.base
    }

    /// The least signed distance at `q` (`dof` finite values) over every
    /// checked pair less the margin \[m\]: `>= 0` collision-free, `< 0` in
    /// collision; `inf` when no pair is checked. Pairs the proxies call
    /// closer than the margin are measured on the links' exact geometry
    /// when both ends have it ([`Checker::distance_within`]).
    pub fn distance(&self, ws: &mut CollisionWorkspace, q: &[f64]) -> f64 {
        self.checker
            .distance_within(ws, &self.base, q, self.margin)
            .map_or(f64::INFINITY, |p| p.contact.distance - self.margin)
    }

    /// Whether `q` (`dof` finite values) is in collision: some checked pair
    /// closer than the margin (stops at the first).
    pub fn collides(&self, ws: &mut CollisionWorkspace, q: &[f64]) -> bool {
        self.checker
            .in_collision_unchecked(ws, &self.base, q, self.margin)
    }
}

/// `scene` with every pair of `collision`'s links allowed: the world alone.
fn world_only(collision: &CollisionModel, scene: &Scene) -> Scene {
    let mut out = scene.clone();
    let names = collision.link_names();
    for (i, a) in names.iter().enumerate() {
        for b in &names[i + 1..] {
            out.set_allowed(a, b, true);
        }
    }
    out
}

/// Per-thread scratch of the collision checks: the workspace of the last
/// checker's robot (kept while the checker it was made for is alive, so
/// that a check against another scene of the same robot reuses it).
#[derive(Debug, Clone, Default)]
pub struct CollisionScratch {
    /// The checker the workspace was made for (held, so that its robot
    /// part cannot be freed and its address reused by another).
    owner: Option<Arc<Checker>>,
    ws: Option<CollisionWorkspace>,
}

impl CollisionScratch {
    /// An empty scratch (allocates nothing until first used).
    pub fn new() -> CollisionScratch {
        CollisionScratch::default()
    }

    /// The workspace for `check`'s robot (made on first use, and again
    /// only for another robot or collision model).
    pub fn workspace(&mut self, check: &CollisionCheck) -> &mut CollisionWorkspace {
        let same = self.owner.as_ref().is_some_and(|o| {
            std::ptr::eq(o.collision(), check.checker.collision())
                && std::ptr::eq(o.model(), check.checker.model())
        });
        if !same || self.ws.is_none() {
            self.ws = Some(check.checker.workspace());
            self.owner = Some(Arc::clone(&check.checker));
        }
        self.ws.as_mut().expect("filled above")
    }
}

/// Judges a finished solve by the proxies: the distances at `q0` and at
/// the answer into the result (unless deferred), and a converged answer that collides
/// becomes [`Status::Collision`] (not converged). Used for every method but
/// `auto`, which avoids collisions while it searches.
pub fn judge(
    check: &CollisionCheck,
    scratch: &mut CollisionScratch,
    q0: &[f64],
    result: &mut IkResult,
) {
    let ws = scratch.workspace(check);
    result.start_distance = check.start_distance(ws, q0);
    let free = if !result.q.iter().all(|x| x.is_finite()) {
        result.distance = (!check.deferred).then_some(f64::NEG_INFINITY);
        false
    } else {
        let (free, distance) = check.assess(ws, &result.q);
        result.distance = distance;
        free
    };
    if result.converged && !free {
        result.status = Status::Collision;
        result.converged = false;
    }
}

/// The configurations of `solutions` (`dof` values each, finite) that are
/// collision-free by `check`, in their order, each with its padded
/// distance (`>= 0`): the filter of closed-form branches
/// (`analytic.solve(robot, pose, scene=...)`, and `auto`'s).
pub fn free_solutions<'a>(
    check: &CollisionCheck,
    scratch: &mut CollisionScratch,
    solutions: impl IntoIterator<Item = &'a [f64]>,
) -> Vec<(Vec<f64>, f64)> {
    let ws = scratch.workspace(check);
    solutions
        .into_iter()
        .filter_map(|q| {
            let d = check.distance(ws, q);
            (d >= 0.0).then(|| (q.to_vec(), d))
        })
        .collect()
}
