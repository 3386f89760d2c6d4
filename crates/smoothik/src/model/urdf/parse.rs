//! Reading a URDF document: the kinematic elements only.
//!
//! The XML is parsed by `roxmltree` (document type definitions, and with them
//! entity declarations and external entities, are refused). Of the document,
//! only what kinematics needs is read: `<robot name version>`, each
//! `<link name>`, and each `<joint name type>` with its `<origin>`,
//! `<parent>`, `<child>`, `<axis>`, `<limit>` and `<mimic>`. Everything else
//! (visuals, collisions, inertials, materials and textures, transmissions,
//! gazebo tags, unknown elements) is skipped unread, so it can never make an
//! import fail. As urdfdom does, a joint's first `<origin>`, `<axis>`,
//! `<limit>` or `<mimic>` is the one used; a second one is reported as a
//! warning. Elements and attributes in a namespace are not URDF ones; a
//! prefix used without a declaration is declared as an unknown namespace
//! before parsing again (`document.rs`). Every error names the element,
//! its `name` attribute and its line.

use roxmltree::{Document, Node};

pub(super) use super::document::urdf_error;
use super::document::{tolerate_quirks, with_document};
use crate::error::{Error, Result};

/// The joint types of URDF.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
    Spherical,
}

/// A `<limit>` as written: a missing bound is `None`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct LimitDecl {
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    /// `velocity` [rad/s or m/s] as written.
    pub velocity: Option<f64>,
}

/// A `<mimic>` as written (defaults applied: multiplier 1, offset 0).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct MimicDecl {
    pub joint: String,
    pub multiplier: f64,
    pub offset: f64,
}

/// A `<joint>`: what the chain needs of it.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct JointDecl {
    pub name: String,
    pub joint_type: JointType,
    /// `<origin xyz>` [m].
    pub xyz: [f64; 3],
    /// `<origin rpy>` [rad] (converted from `quat_xyzw` in URDF 1.1 and later).
    pub rpy: [f64; 3],
    pub parent: String,
    pub child: String,
    /// `<axis xyz>`, `1 0 0` when absent (as urdfdom).
    pub axis: [f64; 3],
    pub limit: Option<LimitDecl>,
    pub mimic: Option<MimicDecl>,
    /// Line of the `<joint>` start tag (1-based).
    pub line: u32,
}

/// The kinematic content of a URDF document.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct UrdfDoc {
    pub name: String,
    /// Whether `<robot version>` is 1.2 or later (omitted limits mean infinity).
    pub v1_2: bool,
    /// `<link name>` values in document order.
    pub links: Vec<String>,
    pub joints: Vec<JointDecl>,
    /// What was accepted but looked wrong (duplicate elements, ...).
    pub warnings: Vec<String>,
}

/// The XML namespace of xacro.
const XACRO_NS: &str = "http://www.ros.org/wiki/xacro";

/// Parses `xml` and reads its kinematic elements.
pub(super) fn parse(xml: &str) -> Result<UrdfDoc> {
    let mut warnings = Vec::new();
    let xml = tolerate_quirks(xml, &mut warnings);
    with_document(&xml, &mut warnings, read_kinematics)
}

/// Reads the kinematic elements of a parsed document (`xml` its text).
fn read_kinematics(doc: &Document<'_>, xml: &str, warnings: &mut Vec<String>) -> Result<UrdfDoc> {
    let warnings = std::mem::take(warnings);
    let root = doc.root_element();
    let reader = Reader {
        newlines: xml
            .bytes()
            .enumerate()
            .filter_map(|(i, b)| (b == b'\n').then_some(i))
            .collect(),
        _doc: std::marker::PhantomData,
    };
    if uses_xacro(doc) {
        let has_link = root.children().any(|c| is_urdf(c, "link"));
        if !has_link || root.tag_name().name() != "robot" {
            return Err(urdf_error(
                "the document is a xacro file (it has xacro elements and no <link>): \
                 run xacro first (`xacro FILE.xacro > FILE.urdf`) and import its output"
                    .into(),
            ));
        }
    }
    if root.tag_name().name() != "robot" {
        return Err(urdf_error(format!(
            "malformed document: the root element is <{}> (line {}), a URDF document's is <robot>",
            root.tag_name().name(),
            reader.line(root)
        )));
    }
    let version = attribute(root, "version").unwrap_or("1.0");
    let (major, minor) = parse_version(version).ok_or_else(|| {
        urdf_error(format!(
            "<robot version=\"{version}\"> (line {}) is not a version such as \"1.0\"",
            reader.line(root)
        ))
    })?;
    let mut out = UrdfDoc {
        name: attribute(root, "name").unwrap_or_default().to_string(),
        v1_2: (major, minor) >= (1, 2),
        links: Vec::new(),
        joints: Vec::new(),
        warnings,
    };
    let quaternions = (major, minor) >= (1, 1);
    for child in root.children().filter(Node::is_element) {
        match child.tag_name().name() {
            "link" if is_urdf(child, "link") => {
                out.links.push(reader.required(child, "name")?.to_string());
            }
            "joint" if is_urdf(child, "joint") => {
                let joint = reader.joint(child, quaternions, &mut out.warnings)?;
                out.joints.push(joint);
            }
            _ => {}
        }
    }
    Ok(out)
}

/// Whether any element is in the xacro namespace (or spelled `xacro:...`
/// without declaring it, which the XML parser would already have refused).
fn uses_xacro(doc: &Document<'_>) -> bool {
    doc.descendants()
        .any(|n| n.is_element() && n.tag_name().namespace() == Some(XACRO_NS))
}

/// The attribute `name` without a namespace (`drake:lower` is not `lower`).
fn attribute<'a>(node: Node<'a, '_>, name: &str) -> Option<&'a str> {
    node.attributes()
        .find(|a| a.namespace().is_none() && a.name() == name)
        .map(|a| a.value())
}

/// Whether `node` is the URDF element `tag` (no namespace: `<drake:limit>`
/// is not `<limit>`).
fn is_urdf(node: Node<'_, '_>, tag: &str) -> bool {
    node.is_element() && node.tag_name().namespace().is_none() && node.tag_name().name() == tag
}

fn parse_version(text: &str) -> Option<(u32, u32)> {
    let (major, minor) = text.trim().split_once('.')?;
    Some((major.parse().ok()?, minor.parse().ok()?))
}

/// Reads elements of one document; knows where its lines start.
struct Reader<'x> {
    /// Byte offsets of the document's newlines, for line numbers in O(log n).
    newlines: Vec<usize>,
    _doc: std::marker::PhantomData<&'x str>,
}

impl<'x> Reader<'x> {
    /// The 1-based line of the node's start.
    fn line(&self, node: Node<'_, '_>) -> u32 {
        let before = self.newlines.partition_point(|&n| n < node.range().start);
        u32::try_from(before + 1).unwrap_or(u32::MAX)
    }

    /// `<tag name="..."> (line N)`, the way every message names an element.
    fn describe(&self, node: Node<'_, '_>) -> String {
        let tag = node.tag_name().name();
        match attribute(node, "name") {
            Some(name) => format!("<{tag} name=\"{name}\"> (line {})", self.line(node)),
            None => format!("<{tag}> (line {})", self.line(node)),
        }
    }

    /// `<child> of <joint name="j"> (line N)`.
    fn describe_in(&self, node: Node<'_, '_>, owner: Node<'_, '_>) -> String {
        if node == owner {
            return self.describe(owner);
        }
        format!(
            "<{}> (line {}) of {}",
            node.tag_name().name(),
            self.line(node),
            self.describe(owner)
        )
    }

    fn required<'n>(&self, node: Node<'n, 'x>, name: &str) -> Result<&'n str> {
        attribute(node, name).ok_or_else(|| {
            urdf_error(format!(
                "malformed document: {} has no {name} attribute",
                self.describe(node)
            ))
        })
    }

    /// The first child element `tag`; later ones are reported in `warnings`.
    fn first_child<'n>(
        &self,
        joint: Node<'n, 'x>,
        tag: &str,
        warnings: &mut Vec<String>,
    ) -> Option<Node<'n, 'x>> {
        let mut found = joint.children().filter(|c| is_urdf(*c, tag));
        let first = found.next()?;
        for extra in found {
            warnings.push(format!(
                "{} has a second <{tag}> (line {}); the first one (line {}) is used, as urdfdom does",
                self.describe(joint),
                self.line(extra),
                self.line(first)
            ));
        }
        Some(first)
    }

    /// A float attribute (`None` when absent); the error names where it is.
    fn float(&self, node: Node<'_, '_>, owner: Node<'_, '_>, attr: &str) -> Result<Option<f64>> {
        let Some(text) = attribute(node, attr) else {
            return Ok(None);
        };
        parse_float(text)
            .map(Some)
            .ok_or_else(|| self.number_error(node, owner, attr, text, "a number"))
    }

    /// `<limit velocity>`, which never fails an import (it is not
    /// kinematic): an empty value reads as not given, another value that is
    /// not a number is dropped with a warning.
    fn speed(
        &self,
        limit: Node<'_, '_>,
        owner: Node<'_, '_>,
        warnings: &mut Vec<String>,
    ) -> Option<f64> {
        let text = attribute(limit, "velocity")?;
        let value = parse_float(text);
        if value.is_none() && !text.trim().is_empty() {
            warnings.push(format!(
                "{}: <limit velocity=\"{text}\"> is not a number; the joint gets no velocity limit",
                self.describe(owner)
            ));
        }
        value
    }

    /// A whitespace-separated list of `N` floats (`None` when absent).
    fn floats<const N: usize>(
        &self,
        node: Node<'_, '_>,
        owner: Node<'_, '_>,
        attr: &str,
    ) -> Result<Option<[f64; N]>> {
        let Some(text) = attribute(node, attr) else {
            return Ok(None);
        };
        let values: Option<Vec<f64>> = text.split_whitespace().map(parse_float).collect();
        match values.map(<[f64; N]>::try_from) {
            Some(Ok(array)) => Ok(Some(array)),
            _ => Err(self.number_error(node, owner, attr, text, &format!("{N} numbers"))),
        }
    }

    fn number_error(
        &self,
        node: Node<'_, '_>,
        owner: Node<'_, '_>,
        attr: &str,
        text: &str,
        expected: &str,
    ) -> Error {
        let hint = if text.contains("${") || text.contains("$(") {
            " (a xacro expression: run xacro first and import its output)"
        } else {
            ""
        };
        urdf_error(format!(
            "{}: attribute {attr}=\"{text}\" is not {expected}{hint}",
            self.describe_in(node, owner)
        ))
    }

    fn joint(
        &self,
        node: Node<'_, 'x>,
        quaternions: bool,
        warnings: &mut Vec<String>,
    ) -> Result<JointDecl> {
        let name = self.required(node, "name")?.to_string();
        let type_text = self.required(node, "type")?;
        let joint_type = joint_type(type_text).ok_or_else(|| {
            urdf_error(format!(
                "malformed document: {} has type \"{type_text}\"; URDF joint types are \
                 revolute, continuous, prismatic, fixed, floating, planar",
                self.describe(node)
            ))
        })?;
        let link_of = |tag: &str| -> Result<String> {
            let mut ignored = Vec::new();
            let element = self.first_child(node, tag, &mut ignored).ok_or_else(|| {
                urdf_error(format!(
                    "malformed document: {} has no <{tag} link>",
                    self.describe(node)
                ))
            })?;
            Ok(self.required(element, "link")?.to_string())
        };
        let (parent, child) = (link_of("parent")?, link_of("child")?);
        let (xyz, angles) = match self.first_child(node, "origin", warnings) {
            None => ([0.0; 3], [0.0; 3]),
            Some(origin) => self.origin(origin, node, quaternions)?,
        };
        let axis = match self.first_child(node, "axis", warnings) {
            None => None,
            Some(axis) => self.floats::<3>(axis, node, "xyz")?,
        };
        let limit = match self.first_child(node, "limit", warnings) {
            None => None,
            Some(limit) => Some(LimitDecl {
                lower: self.float(limit, node, "lower")?,
                upper: self.float(limit, node, "upper")?,
                velocity: self.speed(limit, node, warnings),
            }),
        };
        let mimic = match self.first_child(node, "mimic", warnings) {
            None => None,
            Some(m) => Some(MimicDecl {
                joint: self.required(m, "joint")?.to_string(),
                multiplier: self.float(m, node, "multiplier")?.unwrap_or(1.0),
                offset: self.float(m, node, "offset")?.unwrap_or(0.0),
            }),
        };
        Ok(JointDecl {
            name,
            joint_type,
            xyz,
            rpy: angles,
            parent,
            child,
            axis: axis.unwrap_or([1.0, 0.0, 0.0]),
            limit,
            mimic,
            line: self.line(node),
        })
    }

    /// `xyz` and `rpy` of an `<origin>`; `quat_xyzw` (URDF 1.1) becomes rpy.
    fn origin(
        &self,
        origin: Node<'_, '_>,
        joint: Node<'_, '_>,
        quaternions: bool,
    ) -> Result<([f64; 3], [f64; 3])> {
        let xyz = self.floats::<3>(origin, joint, "xyz")?.unwrap_or([0.0; 3]);
        let angles = self.floats::<3>(origin, joint, "rpy")?;
        let quat = if quaternions {
            self.floats::<4>(origin, joint, "quat_xyzw")?
        } else {
            None
        };
        let angles = match (angles, quat) {
            (Some(_), Some(_)) => {
                return Err(urdf_error(format!(
                    "{}: give rpy or quat_xyzw, not both",
                    self.describe_in(origin, joint)
                )))
            }
            (Some(a), None) => a,
            (None, Some(q)) => quaternion_to_rpy(q),
            (None, None) => [0.0; 3],
        };
        Ok((xyz, angles))
    }
}

/// A number as urdfdom reads one (the whole text, C locale); `nan` and
/// `inf` parse, and are refused by the checks that name the field.
fn parse_float(text: &str) -> Option<f64> {
    text.trim().parse::<f64>().ok()
}

fn joint_type(text: &str) -> Option<JointType> {
    Some(match text {
        "revolute" => JointType::Revolute,
        "continuous" => JointType::Continuous,
        "prismatic" => JointType::Prismatic,
        "fixed" => JointType::Fixed,
        "floating" => JointType::Floating,
        "planar" => JointType::Planar,
        "spherical" => JointType::Spherical,
        _ => return None,
    })
}

/// Roll, pitch, yaw of a quaternion (x, y, z, w), normalised first (the
/// identity for a zero quaternion); the rotation is the same as `rpy`'s.
fn quaternion_to_rpy([x, y, z, w]: [f64; 4]) -> [f64; 3] {
    let norm = (x * x + y * y + z * z + w * w).sqrt();
    if !(norm.is_finite() && norm > 0.0) {
        return [0.0; 3];
    }
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
    let (roll, pitch, yaw) = q.euler_angles();
    [roll, pitch, yaw]
}
