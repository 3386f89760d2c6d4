//! Collision geometry: shapes, link proxies, the allowed-collision matrix,
//! scenes, and signed distances with their gradients.
//!
//! Uses [`crate::model`] and [`crate::kinematics`] only; the solvers use it.
//!
//! - [`Shape`]: the world's shapes (sphere, capsule, box, cylinder,
//!   half-space) in their own frames; [`Proxy`]: the robot's spheres and
//!   capsules in link frames.
//! - [`distance`]: closed-form signed distances, witness points and normals
//!   of every pair that occurs ([`Contact`]).
//! - [`CollisionModel`]: a robot's links ([`CollisionLink`]) with their
//!   proxies, and its allowed-collision matrix ([`Acm`]).
//! - [`Scene`]: named world objects with poses, and the pairs it allows.
//! - [`Checker`]: a collision model and a scene compiled for queries
//!   (boolean checks, distances with gradients, contacts, batches, and
//!   certified joint-space segments).
//! - [`Certifier`]: certified joint-space segments with bounds measured at
//!   each sample (the distance of every proxy to every joint axis), for
//!   path edges.
//!
//! Units: metres and radians. Poses are [`crate::Transform`]s in the world
//! frame (the frame of [`crate::Model::base`]). A signed distance is > 0
//! when apart and < 0 when overlapping; for a capsule overlapping a shape
//! it is the depth of the capsule axis's deepest point plus the radius (the
//! signed distance field of the shape at that point), which for spheres,
//! half-spaces and capsule pairs is the penetration depth, and is never
//! deeper than it for the others.

pub mod acm;
pub mod acm_sample;
pub mod certificate;
pub mod checker;
pub mod distance;
pub mod exact;
mod exact_hull;
pub mod exact_import;
mod exact_tree;
pub mod io;
pub mod link;
pub mod mesh;
pub mod mesh_hook;
pub mod mjcf;
pub mod model;
pub mod robots;
pub mod scene;
pub mod shape;
pub mod urdf;

pub use acm::{Acm, DisabledPair, Reason};
pub use certificate::{CertificateWorkspace, Certifier, EdgeCertificate};
pub use checker::{Checker, CollisionWorkspace, EdgeCheck, PairContact, PairEnd};
pub use distance::Contact;
pub use exact::{ExactGap, ExactGeometry};
pub use link::CollisionLink;
pub use mjcf::MjcfProxies;
pub use model::CollisionModel;
pub use scene::{Geometry, Scene, SceneObject};
pub use shape::{check_pose, Proxy, Shape};
