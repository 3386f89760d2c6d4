//! The body tree of `<worldbody>`: bodies with their frames, joints, sites
//! and geoms, resolved against the defaults and the compiler settings.
//!
//! Bodies are numbered as MuJoCo numbers them (the world 0, then the
//! bodies in document order, depth first), and joints get MuJoCo's `qpos`
//! addresses (free 7 numbers, ball 4, hinge and slide 1), so that keyframes
//! read right. `<frame>`s disappear: their pose is composed into the pose of
//! every element they hold (bodies, joints, sites, geoms, nested frames),
//! and their `childclass` applies as a body's does. A joint's `pos` and
//! `axis` are in its body's frame (after the frames around the joint). Not
//! read: inertials, cameras, lights, plugins. `<replicate>` and `<attach>`
//! are expanded before (`compose.rs`), and an element from an attached model
//! is read with that model's compiler settings. `<composite>` and
//! `<flexcomp>` add bodies and joints by rules not read here: their content
//! is left out and listed in [`BodyTree::opaque`].

use super::attrs::Attrs;
use super::compiler::{Compiler, Compilers};
use super::defaults::{Defaults, MAIN};
use super::element::{Document, Element};
use super::geoms::{self, Geom};
use super::joints::{self, Joint};
use super::orientation;
use crate::error::Result;
use crate::model::Transform;

/// The name MuJoCo gives the world body.
pub(super) const WORLD: &str = "world";

/// A `<site>`: a named frame on a body.
#[derive(Debug, Clone)]
pub(super) struct Site {
    /// Its name (unnamed sites are kept for nothing and dropped).
    pub name: String,
    /// Pose in the body frame.
    pub pose: Transform,
}

/// One body of the tree.
#[derive(Debug, Clone)]
pub(super) struct Body<'d> {
    /// Its name; `world` for body 0, empty for an unnamed body.
    pub name: String,
    /// Index of the parent body (`None` for the world).
    pub parent: Option<usize>,
    /// Pose in the parent body's frame (frames composed in).
    pub pose: Transform,
    /// Its joints in document order.
    pub joints: Vec<Joint<'d>>,
    /// Its named sites.
    pub sites: Vec<Site>,
    /// Its geoms.
    pub geoms: Vec<Geom>,
    /// `mocap="true"`: a body the user moves (a motion target).
    pub mocap: bool,
}

/// The bodies of a document, with what could not be read.
#[derive(Debug, Clone)]
pub(super) struct BodyTree<'d> {
    /// Bodies in MuJoCo's order (0 is the world).
    pub bodies: Vec<Body<'d>>,
    /// Descriptions of the `<composite>` and `<flexcomp>` elements whose
    /// content was left out.
    pub opaque: Vec<String>,
    /// Number of `qpos` entries of the whole model.
    pub nq: usize,
}

/// What the walk needs besides the tree it builds.
struct Walk<'d, 'c> {
    doc: &'d Document,
    defaults: &'d Defaults,
    compilers: &'c Compilers,
    tree: BodyTree<'d>,
}

impl<'d> BodyTree<'d> {
    /// Reads every `<worldbody>` of the document.
    pub fn read(
        doc: &'d Document,
        defaults: &'d Defaults,
        compilers: &Compilers,
    ) -> Result<BodyTree<'d>> {
        let world = Body {
            name: WORLD.to_string(),
            parent: None,
            pose: Transform::identity(),
            joints: Vec::new(),
            sites: Vec::new(),
            geoms: Vec::new(),
            mocap: false,
        };
        let mut walk = Walk {
            doc,
            defaults,
            compilers,
            tree: BodyTree {
                bodies: vec![world],
                opaque: Vec::new(),
                nq: 0,
            },
        };
        for worldbody in doc.root.children_named("worldbody") {
            walk.children(worldbody, 0, &Transform::identity(), MAIN)?;
        }
        let mut tree = walk.tree;
        tree.nq = assign_qpos(&mut tree.bodies);
        Ok(tree)
    }

    /// Index of the body named `name`.
    pub fn body(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// The bodies from the world down to `body`, root first (both included).
    pub fn ancestry(&self, body: usize) -> Vec<usize> {
        let mut out = vec![body];
        let mut current = body;
        while let Some(parent) = self.bodies[current].parent {
            out.push(parent);
            current = parent;
        }
        out.reverse();
        out
    }

    /// Whether `ancestor` is `body` or above it.
    pub fn is_at_or_above(&self, ancestor: usize, body: usize) -> bool {
        let mut current = Some(body);
        while let Some(b) = current {
            if b == ancestor {
                return true;
            }
            current = self.bodies[b].parent;
        }
        false
    }

    /// Whether `body` can follow any pose by itself: it is a mocap body,
    /// or a free joint not among `chain_bodies` is above it (a floating
    /// object), so a weld or connect to it does not hold a chain.
    pub fn can_follow(&self, body: usize, chain_bodies: &[usize]) -> bool {
        self.ancestry(body).iter().any(|&b| {
            let body = &self.bodies[b];
            body.mocap
                || (!chain_bodies.contains(&b)
                    && body
                        .joints
                        .iter()
                        .any(|j| j.kind == super::joints::JointType::Free))
        })
    }

    /// Every joint of the model, in MuJoCo's order, with its body.
    pub fn all_joints(&self) -> impl Iterator<Item = (usize, &Joint<'d>)> + '_ {
        self.bodies
            .iter()
            .enumerate()
            .flat_map(|(b, body)| body.joints.iter().map(move |j| (b, j)))
    }
}

impl<'d> Walk<'d, '_> {
    /// Reads the children of `element` (a body, frame or worldbody) into
    /// body `body`; `frame` is the pose of the enclosing frames in the body
    /// frame, `class` the class the children inherit.
    fn children(
        &mut self,
        element: &'d Element,
        body: usize,
        frame: &Transform,
        class: &'d str,
    ) -> Result<()> {
        let (doc, defaults) = (self.doc, self.defaults);
        for child in &element.children {
            let compiler = self.compilers.of(child);
            match child.tag.as_str() {
                "body" => self.body(child, body, frame, class)?,
                "frame" => {
                    let inner = defaults.childclass(doc, child, class)?;
                    let pose = orientation::pose(&Attrs::own(doc, child), compiler)?;
                    self.children(child, body, &(frame * pose), inner)?;
                }
                "joint" | "freejoint" => {
                    if body == 0 {
                        return Err(doc.error(child, "the world body cannot have joints"));
                    }
                    let joint = joints::read(doc, defaults, compiler, child, class, frame)?;
                    self.tree.bodies[body].joints.push(joint);
                }
                "site" => {
                    let attrs =
                        Attrs::new(doc, child, defaults.class_of(doc, child, class)?.of("site"));
                    let pose = frame * site_pose(&attrs, compiler)?;
                    if let Some(name) = child.attr("name") {
                        let site = Site {
                            name: name.to_string(),
                            pose,
                        };
                        self.tree.bodies[body].sites.push(site);
                    }
                }
                "geom" => {
                    let geom = geoms::read(doc, defaults, compiler, child, class, frame)?;
                    self.tree.bodies[body].geoms.push(geom);
                }
                "composite" | "flexcomp" => {
                    self.tree.opaque.push(doc.describe(child));
                }
                _ => {}
            }
        }
        Ok(())
    }

    fn body(
        &mut self,
        element: &'d Element,
        parent: usize,
        frame: &Transform,
        class: &'d str,
    ) -> Result<()> {
        let inner = self.defaults.childclass(self.doc, element, class)?;
        let pose = orientation::pose(&Attrs::own(self.doc, element), self.compilers.of(element))?;
        let index = self.tree.bodies.len();
        self.tree.bodies.push(Body {
            name: element.attr("name").unwrap_or_default().to_string(),
            parent: Some(parent),
            pose: frame * pose,
            joints: Vec::new(),
            sites: Vec::new(),
            geoms: Vec::new(),
            mocap: Attrs::own(self.doc, element).boolean("mocap", false)?,
        });
        self.children(element, index, &Transform::identity(), inner)
    }
}

/// A site's pose: as any frame, or from `fromto` (the segment's middle, z
/// along it) when given.
fn site_pose(attrs: &Attrs<'_>, compiler: &Compiler) -> Result<Transform> {
    match geoms::fromto(attrs)? {
        Some((pose, _)) => Ok(pose),
        None => orientation::pose(attrs, compiler),
    }
}

/// Numbers the joints as MuJoCo does (by body, then in order within the
/// body), names unnamed ones `joint<id>`, sets every joint's `qpos`
/// address, and returns the size of `qpos`.
fn assign_qpos(bodies: &mut [Body<'_>]) -> usize {
    let (mut id, mut adr) = (0, 0);
    for body in bodies.iter_mut() {
        for joint in &mut body.joints {
            joint.id = id;
            joint.qpos = adr;
            if !joint.named {
                joint.name = format!("joint{id}");
            }
            id += 1;
            adr += joint.kind.nq();
        }
    }
    adr
}
