//! The hot-loop data of a [`super::Checker`]: the robot's proxies and
//! bounding spheres in flat arrays, and the world's elements with their
//! axis-aligned boxes as separate coordinate arrays (structure of arrays,
//! so that the broad phase over the world is a loop the compiler
//! vectorises). A link covered by spheres only also keeps them as
//! coordinate arrays, for the sphere fast paths (`spheres.rs`).

use nalgebra::{Point3, Vector3};

use super::bvh::Bvh;
use super::bvh::PASS_MAX;
use super::element::Local;
use super::groups::{group_spheres, SphereGroup};
use crate::collision::model::CollisionModel;
use crate::collision::scene::{Geometry, Scene};
use crate::collision::shape::{Proxy, Shape};
use crate::model::{JointKind, Model, Transform};

/// The robot's links that have proxies, flattened.
#[derive(Debug, Clone)]
pub(crate) struct RobotLayout {
    /// Per active link: its index among the collision model's links.
    pub link: Vec<usize>,
    /// Per active link: the kinematic frame it rides on.
    pub frame: Vec<usize>,
    /// Per active link: bounding-sphere centre in the kinematic frame.
    pub center: Vec<Point3<f64>>,
    /// Per active link: bounding-sphere radius (m).
    pub radius: Vec<f64>,
    /// Per active link: its proxies' range in `proxies`.
    pub range: Vec<(usize, usize)>,
    /// Every proxy in its kinematic frame (link offsets applied).
    pub proxies: Vec<Proxy>,
    /// Per active link: every proxy of it is a sphere.
    pub spheres_only: Vec<bool>,
    /// Per proxy (aligned with `proxies`): its centre in the kinematic
    /// frame (m), the middle of its axis for a capsule.
    pub sx: Vec<f64>,
    pub sy: Vec<f64>,
    pub sz: Vec<f64>,
    /// Per proxy: its radius (m).
    pub sr: Vec<f64>,
    /// Per active link: its sphere groups' range in `groups` (`groups.rs`;
    /// empty for a link of few spheres or with capsules).
    pub group_range: Vec<(usize, usize)>,
    /// The sphere groups of every such link, each over consecutive proxies.
    pub groups: Vec<SphereGroup>,
    /// Per active link and joint `k`: a bound, valid in every
    /// configuration, on the speed of any point of the link's proxies per
    /// unit speed of joint `k`'s value [m/rad or 1] (0 for joints that do
    /// not move the link); row-major `n_active x n_joints`.
    pub lever: Vec<f64>,
    /// Number of joints of the model.
    pub n_joints: usize,
    /// Pairs of active links that the robot's ACM leaves checked (`i < j`),
    /// listed once; each scene drops those it allows.
    pub acm_pairs: Vec<(u32, u32)>,
    /// The active links' names and indices, sorted by name (a scene's
    /// allowed pairs are looked up in it).
    pub sorted_names: Vec<(String, usize)>,
}

impl RobotLayout {
    pub(crate) fn new(model: &Model, collision: &CollisionModel) -> RobotLayout {
        let mut out = RobotLayout {
            link: Vec::new(),
            frame: Vec::new(),
            center: Vec::new(),
            radius: Vec::new(),
            range: Vec::new(),
            proxies: Vec::new(),
            spheres_only: Vec::new(),
            sx: Vec::new(),
            sy: Vec::new(),
            sz: Vec::new(),
            sr: Vec::new(),
            group_range: Vec::new(),
            groups: Vec::new(),
            lever: Vec::new(),
            n_joints: model.n_joints(),
            acm_pairs: Vec::new(),
            sorted_names: Vec::new(),
        };
        let reach = frame_reach(model);
        for (i, link) in collision.links().iter().enumerate() {
            if link.proxies.is_empty() {
                continue;
            }
            let start = out.proxies.len();
            out.proxies.extend(link.proxies_in_frame());
            let spheres_only = out.proxies[start..]
                .iter()
                .all(|p| matches!(p, Proxy::Sphere { .. }));
            let first_group = out.groups.len();
            if spheres_only {
                let groups = group_spheres(&mut out.proxies[start..], start);
                out.groups.extend(groups);
            }
            out.group_range.push((first_group, out.groups.len()));
            let own = &out.proxies[start..];
            let (center, radius) = bounding_sphere(own);
            let far = own
                .iter()
                .map(|p| {
                    let (a, b) = p.ends();
                    a.coords.norm().max(b.coords.norm()) + p.radius()
                })
                .fold(0.0, f64::max);
            for (k, (joint, row)) in model.joints().iter().zip(&reach).enumerate() {
                let moves = k < link.frame;
                let lever = match (moves, joint.kind) {
                    (false, _) => 0.0,
                    (true, JointKind::Prismatic) => 1.0,
                    (true, JointKind::Revolute) => row[link.frame] + far,
                };
                out.lever.push(lever);
            }
            out.link.push(i);
            out.frame.push(link.frame);
            out.center.push(center);
            out.radius.push(radius);
            out.range.push((start, out.proxies.len()));
            out.spheres_only.push(spheres_only);
        }
        let names: Vec<&str> = (out.link.iter())
            .map(|&i| collision.links()[i].name.as_str())
            .collect();
        out.sorted_names = (names.iter().enumerate())
            .map(|(l, n)| (n.to_string(), l))
            .collect();
        out.sorted_names.sort_unstable();
        for i in 0..out.len() {
            for j in (i + 1)..out.len() {
                if !collision.acm().is_disabled(names[i], names[j]) {
                    out.acm_pairs.push((i as u32, j as u32));
                }
            }
        }
        for p in &out.proxies {
            let (a, b) = p.ends();
            let c = nalgebra::center(&a, &b);
            out.sx.push(c.x);
            out.sy.push(c.y);
            out.sz.push(c.z);
            out.sr.push(p.radius());
        }
        out
    }

    /// Number of links with proxies.
    pub(crate) fn len(&self) -> usize {
        self.link.len()
    }

    /// Per pair of active links: the sum of their bounding radii (m).
    fn reach_of(&self, pairs: &[(u32, u32)]) -> Vec<f64> {
        (pairs.iter())
            .map(|&(i, j)| self.radius[i as usize] + self.radius[j as usize])
            .collect()
    }
}

/// `reach[k][f]`: a bound on the distance from joint `k`'s axis origin
/// (the origin of frame `k + 1`) to the origin of frame `f > k`, valid in
/// every configuration: the sum of the origins' offsets between, plus the
/// largest travel of prismatic joints between (infinite when unbounded).
fn frame_reach(model: &Model) -> Vec<Vec<f64>> {
    let joints = model.joints();
    let n = joints.len();
    let travel: Vec<f64> = joints
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute => 0.0,
            JointKind::Prismatic => {
                let v = &model.variables()[j.variable];
                let ends = [v.lower, v.upper].map(|x| (j.multiplier * x + j.offset).abs());
                ends[0].max(ends[1])
            }
        })
        .collect();
    let mut reach = vec![vec![0.0; n + 1]; n];
    for (k, row) in reach.iter_mut().enumerate() {
        // Frame k + 1 is joint k's: its travel moves every later origin.
        let mut sum = travel[k];
        for (m, slot) in row.iter_mut().enumerate().skip(k + 2) {
            // Frame m is joint m - 1's: its origin is that joint's offset away.
            sum += joints[m - 1].origin.translation.vector.norm() + travel[m - 1];
            *slot = sum;
        }
    }
    reach
}

/// A sphere holding every proxy: centred at the middle of their axes' ends.
fn bounding_sphere(proxies: &[Proxy]) -> (Point3<f64>, f64) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for p in proxies {
        let (a, b) = p.ends();
        lo = lo.inf(&a.coords).inf(&b.coords);
        hi = hi.sup(&a.coords).sup(&b.coords);
    }
    let center = Point3::from((lo + hi) * 0.5);
    let radius = proxies
        .iter()
        .map(|p| {
            let (a, b) = p.ends();
            (a - center).norm().max((b - center).norm()) + p.radius()
        })
        .fold(0.0, f64::max);
    (center, radius)
}

/// How many world elements `geometry` gives.
fn elements_of(geometry: &Geometry) -> usize {
    match geometry {
        Geometry::Shape(_) => 1,
        Geometry::Shapes(parts) => parts.len(),
        Geometry::Spheres { centers, .. } => centers.len(),
    }
}

/// One convex piece of the world: a shape at a pose (a point cloud gives
/// one sphere element per point).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Element {
    pub shape: Shape,
    pub pose: Transform,
    /// Index of the scene object it belongs to.
    pub object: usize,
}

/// The world of one scene, and which pairs the robot and the scene leave unchecked.
#[derive(Debug, Clone, Default)]
pub(crate) struct WorldLayout {
    pub elements: Vec<Element>,
    /// Each element's inverse pose and sphere closed form.
    pub local: Vec<Local>,
    /// The hierarchy over the elements' boxes (nearest-pair search; empty
    /// up to [`PASS_MAX`] elements).
    pub bvh: Bvh,
    /// Axis-aligned box of each element: centre and half extents (infinite
    /// for a half-space), one array per coordinate.
    pub cx: Vec<f64>,
    pub cy: Vec<f64>,
    pub cz: Vec<f64>,
    pub hx: Vec<f64>,
    pub hy: Vec<f64>,
    pub hz: Vec<f64>,
    /// The same boxes, one row per element (centre, then half extents):
    /// one bounds check per element in the hot loops.
    pub boxes: Vec<[f64; 6]>,
    /// Per element: the radius (m) of a ball about its origin that holds
    /// it (infinite for a half-space).
    pub ball: Vec<f64>,
    /// Object names, by object index.
    pub objects: Vec<String>,
    /// `skip[active_link * words + object / 64]` bit `object % 64`: the
    /// scene allows that link and object to touch.
    pub skip: Vec<u64>,
    pub words: usize,
    /// Pairs of active links to check (neither the robot's ACM nor the
    /// scene allows them).
    pub self_pairs: Vec<(u32, u32)>,
    /// Per self pair: the sum of its links' bounding radii (m).
    pub self_reach: Vec<f64>,
}

impl WorldLayout {
    /// The world of `scene` for `robot` (whose layout carries the pairs
    /// its ACM leaves checked); `None`: no world, every such pair checked.
    pub(crate) fn new(robot: &RobotLayout, scene: Option<&Scene>) -> WorldLayout {
        let mut out = WorldLayout::default();
        let Some(scene) = scene else {
            out.self_pairs.clone_from(&robot.acm_pairs);
            out.self_reach = robot.reach_of(&out.self_pairs);
            return out;
        };
        let n_elements: usize = scene
            .objects()
            .iter()
            .map(|o| elements_of(&o.geometry))
            .sum();
        out.reserve(n_elements);
        out.objects.reserve(scene.len());
        for (index, object) in scene.objects().iter().enumerate() {
            out.objects.push(object.name.clone());
            match &object.geometry {
                Geometry::Shape(shape) => out.push(*shape, object.pose, index),
                Geometry::Shapes(parts) => {
                    for (pose, shape) in parts {
                        out.push(*shape, object.pose * pose, index);
                    }
                }
                Geometry::Spheres { centers, radius } => {
                    for c in centers {
                        let pose = object.pose * Transform::translation(c.x, c.y, c.z);
                        out.push(Shape::Sphere { radius: *radius }, pose, index);
                    }
                }
            }
        }
        if out.elements.len() > PASS_MAX {
            out.bvh = Bvh::new([&out.cx, &out.cy, &out.cz], [&out.hx, &out.hy, &out.hz]);
        }
        out.words = out.objects.len().div_ceil(64);
        out.skip = vec![0; out.words * robot.len()];
        let allowed_self = out.scene_allowed(robot, scene);
        let n = robot.len();
        out.self_pairs = (robot.acm_pairs.iter())
            .filter(|&&(i, j)| !allowed_self[i as usize * n + j as usize])
            .copied()
            .collect();
        out.self_reach = robot.reach_of(&out.self_pairs);
        out
    }

    /// Room for `n` elements in every per-element array.
    fn reserve(&mut self, n: usize) {
        self.elements.reserve(n);
        self.local.reserve(n);
        for v in [&mut self.cx, &mut self.cy, &mut self.cz] {
            v.reserve(n);
        }
        for v in [&mut self.hx, &mut self.hy, &mut self.hz, &mut self.ball] {
            v.reserve(n);
        }
        self.boxes.reserve(n);
    }

    /// The scene's allowed pairs, read once by name: link-object pairs
    /// into `skip` (the objects already listed), and the link pairs it
    /// allows as the returned `n x n` table over active links (both
    /// orders set). One pass over the allowed pairs, names looked up in
    /// maps: no string is built and no pair is searched per link and object.
    fn scene_allowed(&mut self, robot: &RobotLayout, scene: &Scene) -> Vec<bool> {
        let n = robot.len();
        let mut allowed_self = vec![false; n * n];
        if scene.allowed().is_empty() {
            return allowed_self;
        }
        // Names sorted (the links' once per robot, the objects' only when
        // a pair names a link and something else), looked up by binary
        // search: no hashing and no allocation per lookup.
        let links = &robot.sorted_names;
        let find = |sorted: &[(&str, usize)], name: &str| -> (usize, usize) {
            let first = sorted.partition_point(|(n, _)| *n < name);
            let end = first + sorted[first..].partition_point(|(n, _)| *n == name);
            (first, end)
        };
        let sorted: Vec<(&str, usize)> = links.iter().map(|(n, l)| (n.as_str(), *l)).collect();
        let mut objects: Option<Vec<(&str, usize)>> = None;
        for (a, b) in scene.allowed() {
            for (x, y) in [(a, b), (b, a)] {
                let (l0, l1) = find(&sorted, x);
                if l0 == l1 {
                    continue;
                }
                let (m0, m1) = find(&sorted, y);
                for &(_, l) in &sorted[l0..l1] {
                    for &(_, m) in &sorted[m0..m1] {
                        allowed_self[l * n + m] = true;
                        allowed_self[m * n + l] = true;
                    }
                }
                let objects = objects.get_or_insert_with(|| {
                    let mut v: Vec<(&str, usize)> = (self.objects.iter().enumerate())
                        .map(|(o, name)| (name.as_str(), o))
                        .collect();
                    v.sort_unstable();
                    v
                });
                let (o0, o1) = find(objects, y);
                for &(_, l) in &sorted[l0..l1] {
                    for &(_, o) in &objects[o0..o1] {
                        self.skip[l * self.words + o / 64] |= 1 << (o % 64);
                    }
                }
            }
        }
        allowed_self
    }

    fn push(&mut self, shape: Shape, pose: Transform, object: usize) {
        let c = pose.translation.vector;
        let h = shape.world_half_extents(&pose);
        self.cx.push(c.x);
        self.cy.push(c.y);
        self.cz.push(c.z);
        self.hx.push(h.x);
        self.hy.push(h.y);
        self.hz.push(h.z);
        self.boxes.push([c.x, c.y, c.z, h.x, h.y, h.z]);
        self.ball.push(match shape {
            Shape::Sphere { radius } => radius,
            Shape::Capsule { radius, length } => radius + 0.5 * length,
            Shape::Box { size } => 0.5 * Vector3::from(size).norm(),
            Shape::Cylinder { radius, length } => radius.hypot(0.5 * length),
            Shape::HalfSpace { .. } => f64::INFINITY,
        });
        self.local.push(Local::new(&shape, &pose));
        self.elements.push(Element {
            shape,
            pose,
            object,
        });
    }

    /// Whether the point `c` (world) is at least `reach` (m) from element
    /// `e`'s axis-aligned box, which holds the element: then nothing within
    /// `reach` of `c` touches it. Inside the box nothing is decided (`false`).
    #[inline(always)]
    pub(crate) fn box_clear(&self, c: &Vector3<f64>, reach: f64, e: usize) -> bool {
        box_clear(&self.boxes[e], c, reach)
    }

    /// Whether the scene allows active link `link` and object `object` to touch.
    #[inline]
    pub(crate) fn skipped(&self, link: usize, object: usize) -> bool {
        self.words > 0 && self.skip[link * self.words + object / 64] & (1 << (object % 64)) != 0
    }
}

/// Whether the point `c` is at least `reach` (m) from the axis-aligned box
/// `b` (centre, then half extents); inside the box, `false`.
#[inline(always)]
pub(crate) fn box_clear(b: &[f64; 6], c: &Vector3<f64>, reach: f64) -> bool {
    let dx = ((c.x - b[0]).abs() - b[3]).max(0.0);
    let dy = ((c.y - b[1]).abs() - b[4]).max(0.0);
    let dz = ((c.z - b[2]).abs() - b[5]).max(0.0);
    let outside = dx * dx + dy * dy + dz * dz;
    outside > 0.0 && (reach <= 0.0 || outside >= reach * reach)
}
