//! MoveIt planning-scene YAML (the format of MotionBenchMaker's
//! `scene*.yaml`): `world.collision_objects`, each with an `id`, an
//! optional `pose` (position `x y z`, orientation `x y z w`), and
//! `primitives` (`type` box, sphere, cylinder or their `SolidPrimitive`
//! numbers 1, 2, 3; `dimensions`: box `x y z`, sphere `radius`, cylinder
//! `height radius`) with one `primitive_poses` entry each, composed with
//! the object's own pose. The scene's `allowed_collision_matrix`
//! (`entry_names`, `entry_values`) becomes [`Scene::allowed`].
//!
//! Meshes, planes, cones and `default_entry_values` that allow anything
//! are refused with a typed error rather than dropped.

use super::yaml::{parse, pose_from, Node};
use crate::collision::scene::{Geometry, Scene};
use crate::collision::shape::Shape;
use crate::error::{Error, Result};
use crate::model::Transform;

/// The primitive types read, as MoveIt names them.
const TYPES: &[&str] = &["box", "sphere", "cylinder"];

/// Reads a MoveIt planning scene (see the [module documentation](self)).
///
/// Errors: [`Error::CollisionFile`] for malformed YAML or missing fields,
/// [`Error::UnknownShapeType`] for a primitive type other than box,
/// sphere and cylinder (and for meshes and planes),
/// [`Error::NonFinite`] and [`Error::InvalidShape`] for bad numbers,
/// [`Error::UnknownObject`] for an id used twice.
pub fn read_moveit_scene(file: &str, text: &str) -> Result<Scene> {
    let doc = parse(file, text)?;
    let root = Node::root(&doc, file);
    let world = root.req("world")?;
    let mut scene = Scene::new();
    if let Some(objects) = world.get("collision_objects") {
        for object in objects.items()? {
            let (id, geometry, pose) = read_object(&object)?;
            scene.add(&id, geometry, pose)?;
        }
    }
    if let Some(acm) = root.get("allowed_collision_matrix") {
        read_allowed(&acm, &mut scene)?;
    }
    Ok(scene)
}

/// A position and an orientation (each optional), each either a mapping
/// (`{x, y, z}`, `{x, y, z, w}`; a missing key is 0, `w` 1) or a list
/// (`[x, y, z]`, `[x, y, z, w]`: MotionBenchMaker writes lists). Anything
/// else is an error, never read as the identity.
pub(super) fn read_pose(node: &Node<'_>) -> Result<Transform> {
    let position = match node.get("position") {
        Some(p) => coordinates(&p, ["x", "y", "z"], [0.0; 3])?,
        None => [0.0; 3],
    };
    let orientation = match node.get("orientation") {
        Some(o) => coordinates(&o, ["x", "y", "z", "w"], [0.0, 0.0, 0.0, 1.0])?,
        None => [0.0, 0.0, 0.0, 1.0],
    };
    pose_from(node, position, orientation)
}

/// `N` numbers from a list of exactly `N`, or from a mapping by `keys` (a
/// missing key takes its default).
fn coordinates<const N: usize>(
    node: &Node<'_>,
    keys: [&str; N],
    defaults: [f64; N],
) -> Result<[f64; N]> {
    if node.is_list() {
        return node.numbers::<N>();
    }
    if !node.is_mapping() {
        return Err(node.error(format!(
            "must be a mapping {keys:?} or a list of {N} numbers"
        )));
    }
    let mut out = defaults;
    for (slot, key) in out.iter_mut().zip(keys) {
        if let Some(v) = node.get(key) {
            *slot = v.number()?;
        }
    }
    Ok(out)
}

fn read_object(object: &Node<'_>) -> Result<(String, Geometry, Transform)> {
    let id = object.req("id")?.string()?;
    for refused in ["meshes", "planes"] {
        if let Some(n) = object.get(refused) {
            if !n.items()?.is_empty() {
                return Err(Error::UnknownShapeType {
                    what: n.what(),
                    got: refused.trim_end_matches('s').into(),
                    valid: TYPES.iter().map(|t| t.to_string()).collect(),
                });
            }
        }
    }
    let pose = match object.get("pose") {
        Some(p) => read_pose(&p)?,
        None => Transform::identity(),
    };
    let primitives = object
        .get("primitives")
        .map_or(Ok(Vec::new()), |p| p.items())?;
    let poses = object
        .get("primitive_poses")
        .map_or(Ok(Vec::new()), |p| p.items())?;
    if poses.len() != primitives.len() {
        return Err(object.error(format!(
            "has {} primitives and {} primitive_poses; each primitive needs its pose",
            primitives.len(),
            poses.len()
        )));
    }
    let mut parts = Vec::with_capacity(primitives.len());
    for (primitive, p) in primitives.iter().zip(&poses) {
        parts.push((read_pose(p)?, read_primitive(primitive)?));
    }
    let geometry = match parts.as_slice() {
        [(p, shape)] if *p == Transform::identity() => Geometry::Shape(*shape),
        [(p, shape)] => return Ok((id, Geometry::Shape(*shape), pose * p)),
        _ => Geometry::Shapes(parts),
    };
    Ok((id, geometry, pose))
}

/// A `SolidPrimitive`: its type (by name or number) and dimensions.
fn read_primitive(node: &Node<'_>) -> Result<Shape> {
    let kind = node.req("type")?;
    let name = match kind.string()?.to_ascii_lowercase().as_str() {
        "1" | "box" => "box",
        "2" | "sphere" => "sphere",
        "3" | "cylinder" => "cylinder",
        other => {
            return Err(Error::UnknownShapeType {
                what: kind.what(),
                got: other.to_string(),
                valid: TYPES.iter().map(|t| t.to_string()).collect(),
            })
        }
    };
    let dims = node.req("dimensions")?;
    let what = node.what();
    let shape = match name {
        "box" => Shape::Box {
            size: dims.numbers::<3>()?,
        },
        "sphere" => Shape::Sphere {
            radius: dims.numbers::<1>()?[0],
        },
        _ => {
            let [height, radius] = dims.numbers::<2>()?;
            Shape::Cylinder {
                radius,
                length: height,
            }
        }
    };
    shape.checked(&what)
}

/// `entry_names` and the square matrix `entry_values` of booleans: each
/// `true` allows that pair.
fn read_allowed(acm: &Node<'_>, scene: &mut Scene) -> Result<()> {
    let names: Vec<String> = match acm.get("entry_names") {
        Some(n) => n.items()?.iter().map(Node::string).collect::<Result<_>>()?,
        None => Vec::new(),
    };
    let rows = acm
        .get("entry_values")
        .map_or(Ok(Vec::new()), |v| v.items())?;
    if rows.len() != names.len() {
        return Err(acm.error(format!(
            "has {} entry_names and {} rows of entry_values",
            names.len(),
            rows.len()
        )));
    }
    for (i, row) in rows.iter().enumerate() {
        let values = row.items()?;
        if values.len() != names.len() {
            return Err(row.error(format!(
                "has {} values, entry_names has {}",
                values.len(),
                names.len()
            )));
        }
        for (j, v) in values.iter().enumerate() {
            if v.boolean()? && i != j {
                scene.set_allowed(&names[i], &names[j], true);
            }
        }
    }
    if let Some(defaults) = acm.get("default_entry_values") {
        for v in defaults.items()? {
            if v.boolean()? {
                return Err(v.error(
                    "a default entry that allows a name to touch everything is not read: \
                     list its pairs in entry_names and entry_values",
                ));
            }
        }
    }
    Ok(())
}
