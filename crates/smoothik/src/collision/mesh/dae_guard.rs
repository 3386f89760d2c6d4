//! The COLLADA scenes the reader gets right, and a typed refusal of the rest.
//!
//! `mesh-loader` 0.1 composes a node's transform with its parents' in the
//! reverse order (child times parent) and applies `<unit meter>` before the
//! nodes' transforms instead of after them, and it places each geometry once
//! (at its first instance). Where these make no difference its vertices are
//! exact, so only such scenes are read:
//!
//! - no transformed node (`translate`, `rotate`, `scale`, `matrix`, `lookat`,
//!   `skew`, other than the identity) inside another transformed node;
//! - with a unit other than 1 m, no transformed node at all;
//! - every geometry instanced at most once, and no `<instance_node>`.
//!
//! Anything else is an error that says to convert the file (to STL, for
//! example), never a silently misplaced mesh. Collision meshes of robot
//! descriptions are nearly always single nodes in metres.

use roxmltree::{Document, Node, ParsingOptions};

/// Transform elements of a COLLADA `<node>`.
const TRANSFORMS: &[&str] = &["translate", "rotate", "scale", "matrix", "lookat", "skew"];

/// `Err(reason)` when the COLLADA text `text` is a scene the reader would
/// misplace (see the [module doc](self)); parse errors are left to the reader.
pub fn check_scene(text: &str) -> Result<(), String> {
    let options = ParsingOptions {
        allow_dtd: false,
        ..ParsingOptions::default()
    };
    let Ok(doc) = Document::parse_with_options(text, options) else {
        return Ok(());
    };
    let root = doc.root_element();
    let unit = child(root, "asset")
        .and_then(|a| child(a, "unit"))
        .and_then(|u| u.attribute("meter"))
        .and_then(|m| m.trim().parse::<f64>().ok())
        .unwrap_or(1.0);
    let mut instances = std::collections::HashMap::new();
    let mut transformed = 0usize;
    for scene in root
        .descendants()
        .filter(|n| n.has_tag_name("visual_scene"))
    {
        for node in scene.children().filter(|n| n.has_tag_name("node")) {
            walk(node, false, &mut instances, &mut transformed)?;
        }
    }
    if unit != 1.0 && transformed > 0 {
        return Err(refusal(&format!(
            "its <unit meter=\"{unit}\"> and its node transforms"
        )));
    }
    if let Some((url, n)) = instances.iter().find(|(_, n)| **n > 1) {
        return Err(refusal(&format!("geometry {url} instanced {n} times")));
    }
    Ok(())
}

/// Visits `node` and its sub-nodes, counting geometry instances and
/// transformed nodes; `under_transform` says an ancestor is transformed.
fn walk<'a>(
    node: Node<'a, 'a>,
    under_transform: bool,
    instances: &mut std::collections::HashMap<&'a str, usize>,
    transformed: &mut usize,
) -> Result<(), String> {
    let has_transform = node
        .children()
        .any(|c| TRANSFORMS.iter().any(|t| c.has_tag_name(*t)) && !is_identity(c));
    if has_transform {
        if under_transform {
            return Err(refusal("nested node transforms"));
        }
        *transformed += 1;
    }
    for c in node.children().filter(|c| c.is_element()) {
        match c.tag_name().name() {
            "instance_geometry" => {
                let url = c.attribute("url").unwrap_or("");
                *instances.entry(url).or_insert(0) += 1;
            }
            "instance_node" => return Err(refusal("an <instance_node>")),
            "node" => walk(c, under_transform || has_transform, instances, transformed)?,
            _ => {}
        }
    }
    Ok(())
}

/// Whether the transform element `t` is the identity (a zero translation or
/// rotation angle, a unit scale, an identity matrix); anything unreadable is not.
fn is_identity(t: Node<'_, '_>) -> bool {
    let values: Option<Vec<f64>> = t
        .text()
        .unwrap_or("")
        .split_whitespace()
        .map(|v| v.parse().ok())
        .collect();
    let Some(v) = values else { return false };
    match (t.tag_name().name(), v.as_slice()) {
        ("translate", [x, y, z]) => [x, y, z].iter().all(|c| **c == 0.0),
        ("rotate", [_, _, _, angle]) => *angle == 0.0,
        ("scale", [x, y, z]) => [x, y, z].iter().all(|c| **c == 1.0),
        ("matrix", m) if m.len() == 16 => {
            (0..16).all(|i| m[i] == if i % 5 == 0 { 1.0 } else { 0.0 })
        }
        _ => false,
    }
}

fn child<'a>(node: Node<'a, 'a>, name: &str) -> Option<Node<'a, 'a>> {
    node.children().find(|c| c.has_tag_name(name))
}

fn refusal(what: &str) -> String {
    format!(
        "this COLLADA scene has {what}, which the reader (mesh-loader 0.1) would place wrongly; \
         convert the mesh to STL or OBJ (for example with trimesh or MeshLab)"
    )
}
