//! Certified joint-space segments with configuration-dependent bounds: the
//! segment `q(s) = q0 + s (q1 - q0)`, `s in [0, 1]`, is covered by balls
//! of parameter, each proved free at its centre (LaValle, *Planning
//! Algorithms*, 5.3.4: free if the distance exceeds the most the bodies
//! can move).
//!
//! **The bound.** Along the segment joint `k` moves at the constant rate
//! `a_k = |m_k (q1 - q0)_v|` per unit `s` (`m_k` its multiplier, `v` its
//! variable). A point `p` of link `l` moves at most
//! `sum_k a_k dist(p, axis_k)` per unit `s` (revolute `k`; a prismatic one
//! adds `a_k`). At a sample `s` the distance of each proxy's farthest point
//! to each axis, `r_k`, is measured (a capsule's distance to a line is
//! largest at an end of its axis, plus its radius); over `|sigma - s| <=
//! delta` it grows at most by the motion of `p` relative to joint `k`'s own
//! frame, which only the later joints make: `c_k delta`, `c_k = sum_{j > k}
//! lever_j a_j` with `lever_j` the configuration-independent bound of
//! [`Checker::displacement_bounds`]. So within `delta` of `s` every point of
//! link `l` stays within
//!
//! `B_l(delta) = min(sum_k a_k (r_k delta + c_k delta^2 / 2), W_l delta)`
//!
//! of where it is at `s` (`W_l` the configuration-independent bound), and a
//! pair of distance `d` at `s` (one side a world object: `B = 0`) stays
//! apart by at least `d - B_a - B_b`.
//!
//! **The cover.** Each sample takes, per pair within reach, the largest
//! `delta` with `B_a + B_b <= (1 - keep) (d - margin)` (the smallest over
//! the pairs), so that the ball keeps a share `keep` of every pair's
//! clearance above the margin (for the clearance it reports); pairs beyond
//! the influence distance asked of [`Checker::contacts`] are far enough for
//! any `delta` the segment needs. Samples advance from `s = 0`: the next
//! sits 0.9 radius past the covered end (radii change slowly); where its
//! ball does not reach back, the gap is halved (the ball is kept, and joins
//! the cover once the gap closes), down to a sample at the covered end
//! itself. The verdict is [`EdgeCheck::Certified`]
//! when the balls cover `[0, 1]`, [`EdgeCheck::Colliding`] at the first
//! sample closer than the margin, and [`EdgeCheck::Uncertified`] when the
//! sample budget runs out first, or a ball's radius falls below `1e-9`.
//!
//! **Exact meshes.** A pair the proxies call closer than the margin is
//! measured on the links' exact geometry where the collision model keeps
//! it ([`Checker::refine_contacts`]): the measured axis distances bound
//! every point of the proxies, so they bound the meshes inside them, and
//! the ball is proved on the meshes' distance.
//!
//! Against [`Checker::certify_edge`] (configuration-independent levers,
//! one global test per halving): the measured distances to the axes are
//! often several times below the lever bounds (an arm folded towards its
//! base, a wrist near its own axes), and each pair is held to its own
//! distance, so near an obstacle far fewer samples prove a segment.

use nalgebra::Point3;

use super::checker::{Checker, CollisionWorkspace, EdgeCheck, PairContact, PairEnd};
use crate::error::{Error, Result};
use crate::kinematics::{fk, Workspace};
use crate::model::JointKind;

/// Default most samples of one certificate ([`Certifier::max_samples`]).
pub const MAX_SAMPLES: usize = 512;

/// Default share of each pair's clearance above the margin that a ball
/// keeps ([`Certifier::keep`]): the reported clearance is then at least
/// this share of the least sampled one.
pub const KEEP: f64 = 0.25;

/// Samples between two questions to the stop hook of
/// [`Certifier::certify_until`] (a sample is one collision query, a few
/// microseconds).
pub const STOP_INTERVAL: usize = 16;

/// Where the next sample sits past the covered end, in radii of the last
/// ball: below 1, so that a ball barely smaller than the last still reaches
/// back (radii change slowly along a segment).
const REACH: f64 = 0.9;

/// Smallest gap of parameter the cover halves down to before it gives up.
const MIN_GAP: f64 = 1e-9;

/// The certificate of one joint-space segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeCertificate {
    /// Certified (with the number of balls of the cover), colliding at a
    /// sampled parameter, or neither within the budget.
    pub verdict: EdgeCheck,
    /// Configurations sampled (collision queries made).
    pub samples: usize,
    /// A lower bound \[m\] on the signed distance of every checked pair
    /// along the whole segment: `>= margin` when certified (`-inf` when not).
    pub clearance: f64,
    /// The least signed distance \[m\] of a pair within reach at the
    /// samples: an upper bound on the segment's least distance (`inf` when
    /// no pair came within reach).
    pub least: f64,
}

impl EdgeCertificate {
    /// Whether the segment is proved free.
    pub fn certified(&self) -> bool {
        matches!(self.verdict, EdgeCheck::Certified { .. })
    }
}

/// A [`Checker`] with what the certificate needs of its links: per link of
/// the collision model, its kinematic frame and the ends of its proxies'
/// axes in that frame, each with its radius.
#[derive(Debug, Clone)]
pub struct Certifier {
    checker: Checker,
    frame: Vec<usize>,
    ends: Vec<Vec<(Point3<f64>, f64)>>,
    /// Most samples of one certificate (default [`MAX_SAMPLES`]).
    pub max_samples: usize,
    /// Share of each pair's clearance above the margin a ball keeps, in
    /// `[0, 1)` (default [`KEEP`]).
    pub keep: f64,
}

/// Per-thread scratch of a [`Certifier`] (no certificate allocates).
#[derive(Debug, Clone)]
pub struct CertificateWorkspace {
    /// The checker's workspace (frames of the last sample).
    pub collision: CollisionWorkspace,
    kinematics: Workspace,
    contacts: Vec<PairContact>,
    q: Vec<f64>,
    dq: Vec<f64>,
    masked: Vec<f64>,
    /// Per joint: its rate `a_k` along the segment.
    rate: Vec<f64>,
    /// Per link: the configuration-independent bound `W_l` per unit `s`.
    whole: Vec<f64>,
    /// Per joint `k` and link `l` (row-major): `c_k` of the module.
    later: Vec<f64>,
    /// Per link at the current sample: `sum_k a_k r_k` and `sum_k a_k c_k / 2`.
    linear: Vec<f64>,
    quadratic: Vec<f64>,
}

impl Certifier {
    /// A certifier for `checker`'s robot and scene.
    pub fn new(checker: Checker) -> Certifier {
        let links = checker.collision().links();
        let frame = links.iter().map(|l| l.frame).collect();
        let ends = links
            .iter()
            .map(|l| {
                l.proxies_in_frame()
                    .flat_map(|p| {
                        let (a, b) = p.ends();
                        [(a, p.radius()), (b, p.radius())]
                    })
                    .collect()
            })
            .collect();
        Certifier {
            checker,
            frame,
            ends,
            max_samples: MAX_SAMPLES,
            keep: KEEP,
        }
    }

    /// The checker.
    pub fn checker(&self) -> &Checker {
        &self.checker
    }

    /// A workspace for this certifier.
    pub fn workspace(&self) -> CertificateWorkspace {
        let model = self.checker.model();
        let (n, links) = (model.n_joints(), self.frame.len());
        CertificateWorkspace {
            collision: self.checker.workspace(),
            kinematics: Workspace::new(model),
            contacts: Vec::new(),
            q: vec![0.0; model.dof()],
            dq: vec![0.0; model.dof()],
            masked: vec![0.0; model.dof()],
            rate: vec![0.0; n],
            whole: vec![0.0; links],
            later: vec![0.0; n * links],
            linear: vec![0.0; links],
            quadratic: vec![0.0; links],
        }
    }

    /// Certifies the segment from `q0` to `q1` (`(dof,)` each, rad or m)
    /// against the robot and the scene with clearance `margin` \[m\] (see
    /// the module).
    ///
    /// Errors: `q0` or `q1` of the wrong length or not finite; a `margin`
    /// that is not finite, or `keep` outside `[0, 1)`
    /// ([`Error::ParameterOutOfRange`]).
    pub fn certify(
        &self,
        ws: &mut CertificateWorkspace,
        q0: &[f64],
        q1: &[f64],
        margin: f64,
    ) -> Result<EdgeCertificate> {
        self.certify_until(ws, q0, q1, margin, &|| false)
    }

    /// [`Self::certify`], asking `stop` before the first sample and every
    /// [`STOP_INTERVAL`] samples (a caller's cancellation, a time budget):
    /// once it answers true the certificate ends with [`Error::Cancelled`].
    ///
    /// Errors: those of [`Self::certify`]; [`Error::Cancelled`].
    pub fn certify_until(
        &self,
        ws: &mut CertificateWorkspace,
        q0: &[f64],
        q1: &[f64],
        margin: f64,
        stop: &dyn Fn() -> bool,
    ) -> Result<EdgeCertificate> {
        let model = self.checker.model();
        model.check_q(q0)?;
        model.check_q(q1)?;
        if !margin.is_finite() {
            return Err(out_of_range("margin", margin, "must be finite"));
        }
        if !(0.0..1.0).contains(&self.keep) {
            return Err(out_of_range("keep", self.keep, "must be in [0, 1)"));
        }
        self.prepare(ws, q0, q1)?;
        self.cover(ws, q0, margin, stop)
    }

    /// The bound `B_l(delta)` \[m\] of the module for every link of the
    /// collision model (0 for links without proxies) into `out`: how far
    /// any point of link `l` can move between `q(s)` and any `q(sigma)`,
    /// `|sigma - s| <= delta`, on the segment from `q0` to `q1`.
    ///
    /// Errors: configurations of the wrong length or not finite, an `out`
    /// of the wrong length.
    pub fn local_bounds(
        &self,
        ws: &mut CertificateWorkspace,
        q0: &[f64],
        q1: &[f64],
        s: f64,
        delta: f64,
        out: &mut [f64],
    ) -> Result<()> {
        let model = self.checker.model();
        model.check_q(q0)?;
        model.check_q(q1)?;
        crate::error::check_length("out", out, self.frame.len())?;
        self.prepare(ws, q0, q1)?;
        for ((x, a), d) in ws.q.iter_mut().zip(q0).zip(&ws.dq) {
            *x = a + s * d;
        }
        self.measure(ws);
        for (l, o) in out.iter_mut().enumerate() {
            *o = self.reach(ws, l, delta);
        }
        Ok(())
    }

    /// The rates, the configuration-independent bounds and the `c_k` of
    /// the segment (module doc).
    fn prepare(&self, ws: &mut CertificateWorkspace, q0: &[f64], q1: &[f64]) -> Result<()> {
        let joints = self.checker.model().joints();
        for (d, (a, b)) in ws.dq.iter_mut().zip(q0.iter().zip(q1)) {
            *d = b - a;
        }
        for (r, j) in ws.rate.iter_mut().zip(joints) {
            *r = (j.multiplier * ws.dq[j.variable]).abs();
        }
        self.checker.displacement_bounds(&ws.dq, &mut ws.whole)?;
        let links = self.frame.len();
        for k in 0..joints.len() {
            // The variables of the joints after k (a variable that also
            // drives an earlier joint only adds to the bound).
            ws.masked.fill(0.0);
            for j in &joints[k + 1..] {
                ws.masked[j.variable] = ws.dq[j.variable];
            }
            let row = &mut ws.later[k * links..(k + 1) * links];
            self.checker.displacement_bounds(&ws.masked, row)?;
        }
        Ok(())
    }

    /// The bound `B_l(delta)` of link `l` at the current sample.
    fn reach(&self, ws: &CertificateWorkspace, l: usize, delta: f64) -> f64 {
        let local = (ws.linear[l] + ws.quadratic[l] * delta) * delta;
        local.min(ws.whole[l] * delta)
    }

    /// `sum_k a_k r_k` and `sum_k a_k c_k / 2` of every link at `q`
    /// (frames of `ws.kinematics`).
    fn measure(&self, ws: &mut CertificateWorkspace) {
        let model = self.checker.model();
        fk::update_frames(model, &mut ws.kinematics, &ws.q);
        let joints = model.joints();
        let links = self.frame.len();
        for l in 0..links {
            let (mut lin, mut quad) = (0.0, 0.0);
            let f = self.frame[l];
            if !self.ends[l].is_empty() {
                let pose = ws.kinematics.frames[f];
                for (k, joint) in joints.iter().enumerate().take(f) {
                    let a = ws.rate[k];
                    if a == 0.0 {
                        continue;
                    }
                    if joint.kind == JointKind::Prismatic {
                        lin += a;
                        continue;
                    }
                    let axis_frame = &ws.kinematics.frames[k + 1];
                    let z = axis_frame.rotation * joint.axis.into_inner();
                    let o = axis_frame.translation.vector;
                    let r = self.ends[l]
                        .iter()
                        .map(|(e, radius)| {
                            let v = (pose * e).coords - o;
                            (v - z * v.dot(&z)).norm() + radius
                        })
                        .fold(0.0, f64::max);
                    lin += a * r;
                    quad += 0.5 * a * ws.later[k * links + l];
                }
            }
            ws.linear[l] = lin;
            ws.quadratic[l] = quad;
        }
    }

    /// The cover of the module: balls of parameter from `s = 0` on.
    fn cover(
        &self,
        ws: &mut CertificateWorkspace,
        q0: &[f64],
        margin: f64,
        stop: &dyn Fn() -> bool,
    ) -> Result<EdgeCertificate> {
        let base = *self.checker.model().base();
        let shrink = 1.0 - self.keep;
        let mut out = EdgeCertificate {
            verdict: EdgeCheck::Uncertified { at: 0.0 },
            samples: 0,
            clearance: f64::INFINITY,
            least: f64::INFINITY,
        };
        let (mut covered, mut next) = (0.0f64, 0.0f64);
        // A ball proved but not yet joined to the cover: (from, to).
        let mut island: Option<(f64, f64)> = None;
        let mut pieces = 0;
        while out.samples < self.max_samples {
            if out.samples % STOP_INTERVAL == 0 && stop() {
                return Err(Error::Cancelled);
            }
            let s = next.min(1.0);
            out.samples += 1;
            for ((x, a), d) in ws.q.iter_mut().zip(q0).zip(&ws.dq) {
                *x = a + s * d;
            }
            self.measure(ws);
            let need = (s - covered).max(1.0 - s);
            let far = self.farthest(ws, need);
            let influence = margin + 2.0 * far / shrink;
            let mut contacts = std::mem::take(&mut ws.contacts);
            self.checker.contacts_unchecked(
                &mut ws.collision,
                &base,
                &ws.q,
                influence,
                &mut contacts,
            );
            // Pairs the proxies call closer than the margin, measured on the
            // exact meshes (sound: the bounds hold for every proxy point).
            self.checker
                .refine_contacts(&ws.collision, &mut contacts, margin);
            let ball = self.ball(ws, &contacts, margin, need, influence);
            ws.contacts = contacts;
            let (radius, clearance, least) = match ball {
                Ok(b) => b,
                Err(least) => {
                    out.least = out.least.min(least);
                    out.verdict = EdgeCheck::Colliding { at: s };
                    out.clearance = f64::NEG_INFINITY;
                    return Ok(out);
                }
            };
            out.least = out.least.min(least);
            if radius < MIN_GAP {
                break;
            }
            out.clearance = out.clearance.min(clearance);
            if s - radius <= covered {
                pieces += 1;
                covered = s + radius;
                if let Some((from, to)) = island {
                    if from <= covered {
                        covered = covered.max(to);
                        island = None;
                        pieces += 1;
                    }
                }
                if covered >= 1.0 {
                    out.verdict = EdgeCheck::Certified { pieces };
                    return Ok(out);
                }
                next = covered + REACH * radius;
            } else {
                island = Some((s - radius, s + radius));
                let gap = s - radius - covered;
                // A sample at the covered end always joins the cover.
                next = if gap < MIN_GAP {
                    covered
                } else {
                    covered + 0.5 * gap
                };
            }
        }
        out.verdict = EdgeCheck::Uncertified { at: covered };
        out.clearance = f64::NEG_INFINITY;
        Ok(out)
    }

    /// The largest `B_l(delta)` over the links.
    fn farthest(&self, ws: &CertificateWorkspace, delta: f64) -> f64 {
        (0..self.frame.len())
            .map(|l| self.reach(ws, l, delta))
            .fold(0.0, f64::max)
    }

    /// The ball at the current sample: its radius (at most `need`), the
    /// clearance it proves, and the least distance seen; or, when a pair is
    /// closer than the margin, `Err` with that distance.
    fn ball(
        &self,
        ws: &CertificateWorkspace,
        contacts: &[PairContact],
        margin: f64,
        need: f64,
        influence: f64,
    ) -> std::result::Result<(f64, f64, f64), f64> {
        let shrink = 1.0 - self.keep;
        let least = contacts
            .iter()
            .map(|c| c.contact.distance)
            .fold(f64::INFINITY, f64::min);
        if least < margin {
            return Err(least);
        }
        let other = |c: &PairContact| match c.other {
            PairEnd::Link(j) => Some(j),
            PairEnd::Object(_) => None,
        };
        let mut radius = need;
        for c in contacts {
            let budget = shrink * (c.contact.distance - margin);
            let (a, b) = (c.link, other(c));
            let pick = |v: &[f64]| v[a] + b.map_or(0.0, |b| v[b]);
            let (lin, quad, whole) = (pick(&ws.linear), pick(&ws.quadratic), pick(&ws.whole));
            // The largest delta with quad delta^2 + lin delta <= budget
            // (the stable root), or with whole delta <= budget.
            let local = 2.0 * budget / (lin + (lin * lin + 4.0 * quad * budget).sqrt());
            let global = budget / whole;
            let delta = local.max(global) * (1.0 - 1e-12);
            radius = radius.min(if delta.is_nan() { 0.0 } else { delta });
        }
        let mut clearance = influence - 2.0 * self.farthest(ws, radius);
        for c in contacts {
            let b = match other(c) {
                Some(j) => self.reach(ws, j, radius),
                None => 0.0,
            };
            clearance = clearance.min(c.contact.distance - self.reach(ws, c.link, radius) - b);
        }
        Ok((radius, clearance, least))
    }
}

fn out_of_range(name: &str, value: f64, reason: &str) -> Error {
    Error::ParameterOutOfRange {
        name: name.into(),
        value,
        reason: reason.into(),
    }
}
