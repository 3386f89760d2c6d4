//! [`CollisionModel`]: a robot's links with their proxies, and its
//! allowed-collision matrix.

use nalgebra::Point3;

use std::sync::Arc;

use super::acm::{unknown_link, Acm, DisabledPair, Reason};
use super::exact::ExactGeometry;
use super::link::CollisionLink;
use super::shape::Proxy;
use crate::error::{Error, Result};
use crate::model::{Model, Transform};

/// The collision geometry of one robot: its links (each riding on a
/// kinematic frame of the [`Model`], with spheres and capsules in the
/// link's frame) and the pairs of links never checked ([`Acm`]).
///
/// Immutable once built and shareable across threads; queries go through
/// [`super::Checker`]. Built from a URDF (`urdf.rs`), a sphere file
/// (`io/spheres.rs`), a built-in robot's data (`robots/`), or the segments
/// of any model ([`CollisionModel::from_segments`]).
///
/// **Exact geometry.** A link may also carry its collision geometry as it
/// is ([`ExactGeometry`]: its meshes as triangle meshes, its primitives),
/// which the URDF and MJCF importers keep whenever they cover a mesh. Its
/// proxies then cover it (conservatively), and the checker decides every
/// pair the proxies call colliding on the exact geometry when both ends
/// have it (`checker/exact.rs`). [`CollisionModel::without_exact`] drops it.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionModel {
    robot: String,
    n_frames: usize,
    links: Vec<CollisionLink>,
    acm: Acm,
    /// Per link: its exact geometry, if any.
    exact: Vec<Option<Arc<ExactGeometry>>>,
}

impl CollisionModel {
    /// A model of `links` for a robot with `n_frames` kinematic frames
    /// (`n_joints + 1`). The ACM starts with every adjacent pair (links
    /// joined by a joint, looking through links without proxies as
    /// MoveIt does) and every pair on the same frame (`Rigid`).
    ///
    /// Errors: a link's invalid offset or proxy ([`Error::NonFinite`],
    /// [`Error::NotRigidTransform`], [`Error::InvalidShape`]), a frame
    /// beyond `n_frames`, a duplicate name or a bad parent
    /// ([`Error::CollisionModelMismatch`]).
    pub fn new(
        robot: impl Into<String>,
        n_frames: usize,
        links: Vec<CollisionLink>,
    ) -> Result<CollisionModel> {
        let robot = robot.into();
        let bad = |reason: String| Error::CollisionModelMismatch {
            robot: robot.clone(),
            reason,
        };
        for (i, link) in links.iter().enumerate() {
            link.check()?;
            if link.frame >= n_frames {
                return Err(bad(format!(
                    "link {:?} rides on frame {}, the robot has frames 0..{}",
                    link.name,
                    link.frame,
                    n_frames - 1
                )));
            }
            if links[..i].iter().any(|l| l.name == link.name) {
                return Err(bad(format!("link name {:?} appears twice", link.name)));
            }
            if link.parent.is_some_and(|p| p >= links.len() || p == i) {
                return Err(bad(format!("link {:?} has a bad parent index", link.name)));
            }
        }
        let mut model = CollisionModel {
            robot,
            n_frames,
            exact: vec![None; links.len()],
            links,
            acm: Acm::new(),
        };
        model.acm = model.structural_acm();
        Ok(model)
    }

    /// Capsules along the link segments of any model: for each kinematic
    /// frame, one capsule from its origin to the foot of the next joint's
    /// axis and one from there to the next joint's origin (the `a` and `d`
    /// of a DH row), or to the flange for the last frame; a segment shorter
    /// than 1 mm becomes a sphere. Links are named `link0 ... linkN`, each
    /// the parent of the next. `radius` (m) > 0.
    pub fn from_segments(model: &Model, radius: f64) -> Result<CollisionModel> {
        let n = model.n_joints();
        let links = (0..=n)
            .map(|k| {
                let mut link = CollisionLink::new(format!("link{k}"), k, Transform::identity());
                link.parent = k.checked_sub(1);
                link.proxies = segment_proxies(model, k, radius);
                link
            })
            .collect();
        CollisionModel::new(model.name(), n + 1, links)
    }

    /// The robot's name this model was made for.
    pub fn robot(&self) -> &str {
        &self.robot
    }

    /// Number of kinematic frames (`n_joints + 1`) of the robot.
    pub fn n_frames(&self) -> usize {
        self.n_frames
    }

    /// The links, in order.
    pub fn links(&self) -> &[CollisionLink] {
        &self.links
    }

    /// The names of the links, in order.
    pub fn link_names(&self) -> Vec<&str> {
        self.links.iter().map(|l| l.name.as_str()).collect()
    }

    /// The index of the link named `name`, or [`Error::UnknownLink`].
    pub fn link_index(&self, name: &str) -> Result<usize> {
        self.links
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| unknown_link(name, &self.link_names()))
    }

    /// The allowed-collision matrix.
    pub fn acm(&self) -> &Acm {
        &self.acm
    }

    /// Number of proxies over all links.
    pub fn n_proxies(&self) -> usize {
        self.links.iter().map(|l| l.proxies.len()).sum()
    }

    /// A copy with another ACM: the structural pairs (`Adjacent`, `Rigid`)
    /// are always kept; [`Error::UnknownLink`] for a name not in the model.
    pub fn with_acm(&self, acm: &Acm) -> Result<CollisionModel> {
        acm.check_links(&self.link_names())?;
        let mut out = self.clone();
        out.acm = self.structural_acm();
        out.acm.merge(acm);
        Ok(out)
    }

    /// A copy with `proxies` for link `name` (replacing its own), for
    /// bringing your own spheres; [`Error::UnknownLink`] or a proxy error.
    pub fn with_link_proxies(&self, name: &str, proxies: Vec<Proxy>) -> Result<CollisionModel> {
        let i = self.link_index(name)?;
        let mut links = self.links.clone();
        links[i].proxies = proxies;
        let mut out = CollisionModel::new(self.robot.clone(), self.n_frames, links)?;
        out.acm.merge(&self.acm);
        // The new proxies need not cover the link's exact geometry, so it
        // is dropped for that link: its pairs keep the proxies' verdict.
        out.exact.clone_from(&self.exact);
        out.exact[i] = None;
        Ok(out)
    }

    /// Link `link`'s exact geometry (index among [`CollisionModel::links`]),
    /// if it has one.
    pub fn exact(&self, link: usize) -> Option<&ExactGeometry> {
        self.exact.get(link)?.as_deref()
    }

    /// Whether some link has exact geometry (the checker then refines the
    /// proxies' collisions on it).
    pub fn has_exact(&self) -> bool {
        self.exact.iter().any(Option::is_some)
    }

    /// A copy without exact geometry: every verdict is the proxies' (the
    /// covers alone, conservative).
    pub fn without_exact(&self) -> CollisionModel {
        let mut out = self.clone();
        out.exact.fill(None);
        out
    }

    /// A copy where link `name` has the exact geometry `geometry` (`None`
    /// drops it). The link's proxies must hold every point of it (as the
    /// fitted covers of its meshes do): a pair the proxies call apart is
    /// never looked at again. [`Error::UnknownLink`] for a name not in the
    /// model.
    pub fn with_exact(
        &self,
        name: &str,
        geometry: Option<Arc<ExactGeometry>>,
    ) -> Result<CollisionModel> {
        let i = self.link_index(name)?;
        let mut out = self.clone();
        out.exact[i] = geometry.filter(|g| !g.is_empty());
        Ok(out)
    }

    /// Checks that the model fits `model` (same number of kinematic frames):
    /// [`Error::CollisionModelMismatch`] otherwise.
    pub fn check_fits(&self, model: &Model) -> Result<()> {
        if model.n_joints() + 1 != self.n_frames {
            return Err(Error::CollisionModelMismatch {
                robot: model.name().to_string(),
                reason: format!(
                    "it was made for {} kinematic frames ({:?}), the robot has {}",
                    self.n_frames,
                    self.robot,
                    model.n_joints() + 1
                ),
            });
        }
        Ok(())
    }

    /// The pairs disabled by structure alone: adjacent links and links on
    /// the same frame. Adjacency is MoveIt's: a joint joins parent and
    /// child, and the neighbours of a link without proxies are joined to
    /// each other (so a geometry-less link in between makes its neighbours
    /// adjacent).
    fn structural_acm(&self) -> Acm {
        let n = self.links.len();
        let mut adjacent = vec![false; n * n];
        for (i, link) in self.links.iter().enumerate() {
            if let Some(p) = link.parent {
                adjacent[i * n + p] = true;
                adjacent[p * n + i] = true;
            }
        }
        for (k, link) in self.links.iter().enumerate() {
            if !link.proxies.is_empty() {
                continue;
            }
            let neighbours: Vec<usize> = (0..n).filter(|&j| adjacent[k * n + j]).collect();
            for &a in &neighbours {
                for &b in &neighbours {
                    if a != b {
                        adjacent[a * n + b] = true;
                    }
                }
            }
        }
        let mut acm = Acm::new();
        for (i, a) in self.links.iter().enumerate() {
            for (j, b) in self.links.iter().enumerate().skip(i + 1) {
                if a.proxies.is_empty() || b.proxies.is_empty() {
                    continue;
                }
                if adjacent[i * n + j] {
                    acm.disable(&a.name, &b.name, DisabledPair::because(Reason::Adjacent));
                } else if a.frame == b.frame {
                    acm.disable(&a.name, &b.name, DisabledPair::because(Reason::Rigid));
                }
            }
        }
        acm
    }
}

/// The proxies along frame `k`'s segment (see [`CollisionModel::from_segments`]).
fn segment_proxies(model: &Model, k: usize, radius: f64) -> Vec<Proxy> {
    let joints = model.joints();
    let o = Point3::origin();
    let (end, bend) = match joints.get(k) {
        Some(next) => {
            let t = next.origin.translation.vector;
            let z = next.origin.rotation * next.axis.into_inner();
            (Point3::from(t), Point3::from(t - z * t.dot(&z)))
        }
        None => {
            let t = model.flange().translation.vector;
            (Point3::from(t), Point3::from(t))
        }
    };
    let mut out = Vec::new();
    for (a, b) in [(o, bend), (bend, end)] {
        if (b - a).norm() >= 1e-3 {
            out.push(Proxy::Capsule { a, b, radius });
        }
    }
    if out.is_empty() {
        out.push(Proxy::Sphere { center: o, radius });
    }
    out
}
