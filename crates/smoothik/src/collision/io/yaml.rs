//! Typed access to a parsed YAML document, every error naming the file and
//! the node's path.

use nalgebra::{Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use yaml_rust2::{Yaml, YamlLoader};

use super::{file_error, MAX_NESTING};
use crate::error::{Error, Result};
use crate::model::Transform;

/// Parses `text` (the file's contents; `file` names it) into its first document.
pub(crate) fn parse(file: &str, text: &str) -> Result<Yaml> {
    let mut depth = 0usize;
    let mut deepest = 0usize;
    for b in text.bytes() {
        match b {
            b'[' | b'{' => {
                depth += 1;
                deepest = deepest.max(depth);
            }
            b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    if deepest > MAX_NESTING {
        return Err(file_error(
            file,
            format!("collections nested {deepest} deep, more than the {MAX_NESTING} accepted"),
        ));
    }
    let mut docs = YamlLoader::load_from_str(text)
        .map_err(|e| file_error(file, format!("not valid YAML: {e}")))?;
    if docs.is_empty() {
        return Ok(Yaml::Null);
    }
    Ok(docs.swap_remove(0))
}

/// A node of a document and where it is (file loaders only: each node
/// owns its path, which errors quote).
#[derive(Clone)]
pub(crate) struct Node<'a> {
    pub yaml: &'a Yaml,
    pub file: &'a str,
    path: String,
}

impl<'a> Node<'a> {
    /// The document's root node.
    pub fn root(yaml: &'a Yaml, file: &'a str) -> Node<'a> {
        Node {
            yaml,
            file,
            path: String::new(),
        }
    }

    /// `file: path` for messages.
    pub fn what(&self) -> String {
        if self.path.is_empty() {
            self.file.to_string()
        } else {
            format!("{}: {}", self.file, self.path)
        }
    }

    /// An error at this node.
    pub fn error(&self, reason: impl Into<String>) -> Error {
        file_error(self.what(), reason)
    }

    fn child(&self, yaml: &'a Yaml, step: String) -> Node<'a> {
        let path = if self.path.is_empty() || step.starts_with('[') {
            format!("{}{step}", self.path)
        } else {
            format!("{}.{step}", self.path)
        };
        Node {
            yaml,
            file: self.file,
            path,
        }
    }

    /// The child `key` of a mapping (absent or null gives `None`).
    pub fn get(&self, key: &str) -> Option<Node<'a>> {
        let child = &self.yaml[key];
        if matches!(child, Yaml::BadValue | Yaml::Null) {
            return None;
        }
        Some(self.child(child, key.to_string()))
    }

    /// The child `key`, or an error naming it.
    pub fn req(&self, key: &str) -> Result<Node<'a>> {
        self.get(key)
            .ok_or_else(|| self.error(format!("has no {key:?}")))
    }

    /// The items of a sequence (null is empty; anything else is an error).
    pub fn items(&self) -> Result<Vec<Node<'a>>> {
        match self.yaml {
            Yaml::Array(a) => Ok(a
                .iter()
                .enumerate()
                .map(|(i, y)| self.child(y, format!("[{i}]")))
                .collect()),
            Yaml::Null | Yaml::BadValue => Ok(Vec::new()),
            _ => Err(self.error("must be a list")),
        }
    }

    /// Whether this node is a sequence.
    pub fn is_list(&self) -> bool {
        matches!(self.yaml, Yaml::Array(_))
    }

    /// Whether this node is a mapping.
    pub fn is_mapping(&self) -> bool {
        matches!(self.yaml, Yaml::Hash(_))
    }

    /// The entries of a mapping with their keys as text (null is empty).
    pub fn entries(&self) -> Result<Vec<(String, Node<'a>)>> {
        match self.yaml {
            Yaml::Hash(h) => h
                .iter()
                .map(|(k, v)| {
                    let key = scalar_string(k)
                        .ok_or_else(|| self.error("has a key that is not a name"))?;
                    let node = self.child(v, key.clone());
                    Ok((key, node))
                })
                .collect(),
            Yaml::Null | Yaml::BadValue => Ok(Vec::new()),
            _ => Err(self.error("must be a mapping")),
        }
    }

    /// A string scalar (numbers and booleans are read as their text).
    pub fn string(&self) -> Result<String> {
        scalar_string(self.yaml).ok_or_else(|| self.error("must be a name (a string)"))
    }

    /// A boolean (`true`/`false`).
    pub fn boolean(&self) -> Result<bool> {
        match self.yaml {
            Yaml::Boolean(b) => Ok(*b),
            _ => Err(self.error("must be true or false")),
        }
    }

    /// A number; `nan` and `inf` parse, and are refused as non-finite
    /// ([`Error::NonFinite`] naming the node).
    pub fn number(&self) -> Result<f64> {
        let value = match self.yaml {
            Yaml::Integer(i) => Some(*i as f64),
            Yaml::Real(_) => self.yaml.as_f64(),
            Yaml::String(s) => s.trim().parse::<f64>().ok(),
            _ => None,
        };
        let value = value.ok_or_else(|| self.error("must be a number"))?;
        if !value.is_finite() {
            return Err(Error::NonFinite {
                what: self.what(),
                value,
            });
        }
        Ok(value)
    }

    /// A list of exactly `N` numbers.
    pub fn numbers<const N: usize>(&self) -> Result<[f64; N]> {
        let items = self.items()?;
        if items.len() != N {
            return Err(self.error(format!(
                "must be a list of {N} numbers, has {}",
                items.len()
            )));
        }
        let mut out = [0.0; N];
        for (slot, item) in out.iter_mut().zip(&items) {
            *slot = item.number()?;
        }
        Ok(out)
    }

    /// A list of numbers of any length.
    pub fn number_list(&self) -> Result<Vec<f64>> {
        self.items()?.iter().map(Node::number).collect()
    }

    /// A point `[x, y, z]` (m).
    pub fn point(&self) -> Result<Point3<f64>> {
        Ok(Point3::from(self.numbers::<3>()?))
    }
}

fn scalar_string(y: &Yaml) -> Option<String> {
    match y {
        Yaml::String(s) | Yaml::Real(s) => Some(s.clone()),
        Yaml::Integer(i) => Some(i.to_string()),
        Yaml::Boolean(b) => Some(b.to_string()),
        _ => None,
    }
}

/// A pose from a position and a quaternion `(x, y, z, w)`, normalised; a
/// zero quaternion is an error at `at`.
pub(crate) fn pose_from(at: &Node<'_>, position: [f64; 3], xyzw: [f64; 4]) -> Result<Transform> {
    let [x, y, z, w] = xyzw;
    let q = nalgebra::Quaternion::new(w, x, y, z);
    if q.norm() < 1e-9 {
        return Err(at.error("has a zero quaternion"));
    }
    let rotation: Rotation3<f64> = UnitQuaternion::from_quaternion(q).to_rotation_matrix();
    Ok(Transform::from_parts(
        Translation3::from(Vector3::from(position)),
        rotation,
    ))
}

/// The quaternion `(x, y, z, w)` of a pose's rotation.
pub(crate) fn xyzw(pose: &Transform) -> [f64; 4] {
    let q = UnitQuaternion::from_rotation_matrix(&pose.rotation);
    [q.i, q.j, q.k, q.w]
}
