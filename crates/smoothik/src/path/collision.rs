//! Path mode in a scene: collision-free nodes and certified edges.
//!
//! With a [`PathCollision`] ([`super::solve_path_avoiding`]):
//!
//! - **Nodes** are collision-free: the reference paths' configurations that
//!   collide are dropped ([`PathCollision::filter_nodes`]), and the
//!   candidate sources' answers are filtered (`super::free_source`; an analytic
//!   family filters every sampled branch before thinning). Every other node
//!   is the end of a certified edge.
//! - **Edges**: every sub-step the verifier accepts ([`super::edges`]: the
//!   Cartesian steps with their inserted midpoints, and the self-motion
//!   steps) is also certified collision-free over its whole joint
//!   interpolation ([`crate::collision::Certifier`]: the bound measured at
//!   each sample). Where the chord is not certified, the solved midpoint is
//!   inserted, as for a deviation (the halves follow the Cartesian path
//!   more closely); a midpoint in collision refutes the edge, and so does a
//!   chord still uncertified at the last halving: the break's reason is
//!   [`BreakReason::Collision`].
//! - **The result** holds, per row, the certificate of the step into it
//!   ([`Clearances`], [`PathCollision::annotate`]): certified or not, a
//!   lower bound on the distance along it, the distance at the row.
//!
//! Where the numeric source's answers collide, it is asked again
//! ([`super::candidates::FILTER_ROUNDS`]): rejection, not a collision-aware
//! solve. A solver that keeps distances as constraints would replace
//! that filter.

use super::budget::Budget;
use super::result::{BreakReason, Clearances, PathResult, Reconfiguration};
use crate::collision::{
    CertificateWorkspace, Certifier, Checker, CollisionModel, EdgeCertificate, EdgeCheck, Scene,
};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::solve::CollisionCheck;

/// A scene and a robot's collision model, compiled for path mode.
#[derive(Debug, Clone)]
pub struct PathCollision {
    certifier: Certifier,
    margin: f64,
}

impl PathCollision {
    /// Checks `model` with `collision` against `scene` (`None`: the robot
    /// alone), its own links too when `self_collision`, every certificate
    /// holding clearance `margin` \[m\].
    ///
    /// Errors: a collision model made for another robot
    /// ([`Error::CollisionModelMismatch`]); a `margin` that is not finite.
    pub fn new(
        model: &Model,
        collision: &CollisionModel,
        scene: Option<&Scene>,
        self_collision: bool,
        margin: f64,
    ) -> Result<PathCollision> {
        // Without self-collision, an empty scene stands for "no scene": a
        // check of nothing.
        let empty = Scene::new();
        let scene = scene.or((!self_collision).then_some(&empty));
        match CollisionCheck::build(model, collision, scene, self_collision, margin)? {
            Some(check) => PathCollision::from_check(&check),
            // Not reached (a scene is always given without self-collision).
            None => Err(CollisionCheck::margin_error(margin)),
        }
    }

    /// The checks of a solver's [`CollisionCheck`] (its checker, scene,
    /// allowed pairs and margin), so that path mode and the solves resolve
    /// `scene`, `self_collision` and `margin` alike.
    ///
    /// Errors: a `margin` that is not finite ([`Error::ParameterOutOfRange`]).
    pub fn from_check(check: &CollisionCheck) -> Result<PathCollision> {
        PathCollision::from_checker(check.checker().clone(), check.margin())
    }

    /// A compiled checker (its scene and allowed pairs), every certificate
    /// holding clearance `margin` \[m\].
    ///
    /// Errors: a `margin` that is not finite ([`Error::ParameterOutOfRange`]).
    pub fn from_checker(checker: Checker, margin: f64) -> Result<PathCollision> {
        if !margin.is_finite() {
            return Err(Error::ParameterOutOfRange {
                name: "margin".into(),
                value: margin,
                reason: "must be finite".into(),
            });
        }
        Ok(PathCollision {
            certifier: Certifier::new(checker),
            margin,
        })
    }

    /// The clearance every check holds \[m\].
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// The certifier (and through it the checker).
    pub fn certifier(&self) -> &Certifier {
        &self.certifier
    }

    /// A workspace for the checks.
    pub fn workspace(&self) -> CertificateWorkspace {
        self.certifier.workspace()
    }

    /// Whether `q` (`(dof,)`, finite) is free: no checked pair closer than the margin.
    pub fn free(&self, ws: &mut CertificateWorkspace, q: &[f64]) -> bool {
        let checker = self.certifier.checker();
        let base = *checker.model().base();
        !checker.in_collision_unchecked(&mut ws.collision, &base, q, self.margin)
    }

    /// The certificate of the joint interpolation from `qa` to `qb`,
    /// asking `stop` every few samples
    /// ([`crate::collision::Certifier::certify_until`]).
    ///
    /// Errors: configurations of the wrong length or not finite;
    /// [`Error::Cancelled`] once `stop` answers true.
    pub fn chord(
        &self,
        ws: &mut CertificateWorkspace,
        qa: &[f64],
        qb: &[f64],
        stop: &dyn Fn() -> bool,
    ) -> Result<EdgeCertificate> {
        self.certifier.certify_until(ws, qa, qb, self.margin, stop)
    }

    /// Marks every configuration of a reference path (`qs`, per waypoint)
    /// in collision as not reaching its waypoint (it leaves the ladder).
    pub fn filter_nodes(&self, qs: &[Vec<f64>], reached: &mut [bool]) {
        let mut ws = self.workspace();
        for (q, r) in qs.iter().zip(reached.iter_mut()) {
            *r = *r && self.free(&mut ws, q);
        }
    }

    /// Fills `out.collision` with the certificate of every step
    /// ([`Clearances`]), from `q0` into row 0 when given. A waypoint whose
    /// row collides is no longer reached (it joins `unreachable`), and a
    /// break from a `q0` in collision has reason `collision`. A step the
    /// search verified but whose certificate fails here (in neither
    /// direction: the search certified it in one) would be made a break
    /// with reason `collision`, so that every continuous step is certified.
    ///
    /// The certificates are asked of `budget`: once it runs out, the rows
    /// left are not certified (no samples), their steps are breaks with
    /// reason `collision` (not certified), and the result is incomplete
    /// (the caller clears [`PathResult::complete`]).
    ///
    /// Errors: the caller's cancellation ([`Error::Cancelled`]).
    pub fn annotate(
        &self,
        out: &mut PathResult,
        q0: Option<&[f64]>,
        budget: &Budget,
    ) -> Result<()> {
        let mut ws = self.workspace();
        let checker = self.certifier.checker();
        let mut c = Clearances {
            certified: Vec::with_capacity(out.q.len()),
            clearance: Vec::with_capacity(out.q.len()),
            distance: Vec::with_capacity(out.q.len()),
            samples: Vec::with_capacity(out.q.len()),
            margin: self.margin,
        };
        let mut broken = Vec::new();
        for (row, q) in out.q.iter().enumerate() {
            let from = if row == 0 {
                q0
            } else {
                Some(&out.q[row - 1][..])
            };
            let cert = budget
                .settle(self.step_certificate(&mut ws, from, q, out.steps[row].continuous, budget))?
                .unwrap_or(UNCERTIFIED);
            let nearest = checker.distance(&mut ws.collision, q)?;
            c.distance
                .push(nearest.map_or(f64::INFINITY, |p| p.contact.distance));
            c.certified.push(cert.certified());
            c.clearance.push(cert.clearance);
            c.samples.push(cert.samples);
            if out.steps[row].continuous && from.is_some() && !cert.certified() {
                out.steps[row].continuous = false;
                broken.push(row);
            }
        }
        self.drop_colliding_waypoints(out, &c, &mut broken);
        self.mark_breaks(out, &broken, q0, &mut ws);
        out.collision = Some(c);
        Ok(())
    }

    /// The certificate of the step from `from` (`None`: the row alone) to
    /// `q`: forward, and backward too where the step is continuous and the
    /// forward one fails (the search certified it in one direction).
    fn step_certificate(
        &self,
        ws: &mut CertificateWorkspace,
        from: Option<&[f64]>,
        q: &[f64],
        continuous: bool,
        budget: &Budget,
    ) -> Result<EdgeCertificate> {
        let stop = || budget.spent();
        let Some(p) = from else {
            return self.chord(ws, q, q, &stop);
        };
        let forward = self.chord(ws, p, q, &stop)?;
        if forward.certified() || !continuous {
            return Ok(forward);
        }
        self.chord(ws, q, p, &stop)
    }

    /// Waypoints whose rows collide are not reached, and their rows are
    /// breaks with reason `collision` (added to `broken`): a waypoint whose
    /// every solution collides (a pose inside an obstacle) ends as such a
    /// break, its row holding a colliding solution.
    fn drop_colliding_waypoints(
        &self,
        out: &mut PathResult,
        c: &Clearances,
        broken: &mut Vec<usize>,
    ) {
        for (k, &row) in out.rows.iter().enumerate() {
            if c.distance[row] < self.margin {
                out.steps[row].continuous = false;
                broken.push(row);
                if out.reached[k] {
                    out.reached[k] = false;
                    out.unreachable.push(k);
                }
            }
        }
        broken.sort_unstable();
        broken.dedup();
        out.unreachable.sort_unstable();
        out.unreachable.dedup();
    }

    /// Reason `collision` for a break out of a `q0` in collision, and a
    /// break with reason `collision` at each row in `broken` (the reason of
    /// a break already there).
    fn mark_breaks(
        &self,
        out: &mut PathResult,
        broken: &[usize],
        q0: Option<&[f64]>,
        ws: &mut CertificateWorkspace,
    ) {
        let start_collides = q0.is_some_and(|q| !self.free(ws, q));
        for r in &mut out.reconfigurations {
            if r.row == 0 && start_collides {
                r.reason = BreakReason::Collision;
            }
        }
        let self_motion = out.reconfigurations.first().is_some_and(|r| r.self_motion);
        for &row in broken {
            if let Some(r) = out.reconfigurations.iter_mut().find(|r| r.row == row) {
                r.reason = BreakReason::Collision;
                continue;
            }
            let waypoint = out.source[row].ceil().max(0.0) as usize;
            out.reconfigurations.push(Reconfiguration {
                row,
                waypoint: waypoint.min(out.rows.len() - 1),
                reason: BreakReason::Collision,
                established: super::result::Established::Exhaustive,
                self_motion,
            });
        }
        out.reconfigurations.sort_by_key(|r| r.row);
    }
}

/// The certificate of a step left unchecked when the budget ran out.
const UNCERTIFIED: EdgeCertificate = EdgeCertificate {
    verdict: EdgeCheck::Uncertified { at: 0.0 },
    samples: 0,
    clearance: f64::NEG_INFINITY,
    least: f64::INFINITY,
};
