//! `<keyframe><key name qpos>`: named configurations of the whole model,
//! cut down to the chain's variables.
//!
//! A key's `qpos` holds MuJoCo's `qpos` of every joint of the model in
//! MuJoCo's order (see `tree.rs`); entries it does not give take their
//! `qpos0` value (a hinge's or slide's `ref`), as in MuJoCo. The chain's
//! configuration is the entry of each variable's joint (the variable is
//! `qpos`, see `chain.rs`). An unnamed key is named `key<i>` (its index
//! among its model's own keys). A key with more entries than its model's
//! `qpos` is an error; when a model has elements whose joints are not read
//! (`<composite>`, `<flexcomp>`), its `qpos` layout is unknown and its keys
//! are skipped with a warning. Replicated and attached joints are read
//! (`compose.rs`), so the model's own keys cover them.
//!
//! **Attached models' keys** come after the model's own, in the order of
//! the attaches, as MuJoCo's `mjs_attach` appends them: each is named the
//! attach's prefix followed by its name in the attached model, and gives
//! the attached joints the values it gives them there (over the attached
//! model's own `qpos`, the entries of joints left outside the attached
//! subtree dropped); every other joint is at its `qpos0`. A model attached
//! by an attached model brings its keys along, prefixed by both attaches
//! (MuJoCo 3.3-4.0 keeps only the inner prefix and warns that such keys
//! "will not be namespaced correctly"). A replicated attach's keys give the
//! first replica's joints, as MuJoCo's do (a warning says so).

use std::collections::HashMap;

use super::attrs::{parse_numbers, Attrs};
use super::compiler::Compilers;
use super::compose::Attached;
use super::defaults::Defaults;
use super::element::{Document, Element};
use super::joints::Joint;
use super::tree::BodyTree;
use crate::error::Result;
use crate::model::Keyframe;

/// One key over a model's whole `qpos`: its name, and the entries it gives
/// (`None`: not given, the joint's `qpos0`).
struct FullKey {
    name: String,
    values: Vec<Option<f64>>,
}

/// A model with what its keys are read against.
struct Keyed<'a, 'd> {
    doc: &'a Document,
    tree: &'a BodyTree<'d>,
    attached: &'a [Attached],
}

/// The keyframes of the document (its own, then its attached models'), as
/// configurations of the variables whose joints are `variable_joints` (one
/// per variable, in variable order).
pub(super) fn read(
    doc: &Document,
    tree: &BodyTree<'_>,
    attached: &[Attached],
    compilers: &Compilers,
    variable_joints: &[&Joint<'_>],
    warnings: &mut Vec<String>,
) -> Result<Vec<Keyframe>> {
    let model = Keyed {
        doc,
        tree,
        attached,
    };
    let keys = model_keys(&model, compilers, warnings)?;
    let mut out = Vec::with_capacity(keys.len());
    for key in keys {
        let q: Vec<f64> = variable_joints
            .iter()
            .map(|j| {
                key.values
                    .get(j.qpos)
                    .copied()
                    .flatten()
                    .unwrap_or(j.reference)
            })
            .collect();
        if let Some(bad) = q.iter().find(|v| !v.is_finite()) {
            return Err(crate::error::Error::Mjcf {
                reason: format!("key {:?}: qpos must be finite, got {bad}", key.name),
            });
        }
        out.push(Keyframe { name: key.name, q });
    }
    Ok(out)
}

/// The `<key>` elements of a document's own `<keyframe>` sections.
fn own_elements(doc: &Document) -> Vec<&Element> {
    doc.root
        .children_named("keyframe")
        .flat_map(|k| k.children_named("key"))
        .collect()
}

/// Every key of `model` over its whole `qpos`: its own, then each attached
/// model's; none (and a warning) when its `qpos` layout is unknown.
fn model_keys(
    model: &Keyed<'_, '_>,
    compilers: &Compilers,
    warnings: &mut Vec<String>,
) -> Result<Vec<FullKey>> {
    let own = own_elements(model.doc);
    if own.is_empty() && model.attached.is_empty() {
        return Ok(Vec::new());
    }
    if !model.tree.opaque.is_empty() {
        warnings.push(format!(
            "the keyframes of model {:?} are skipped: {} add joints that are not read, so its \
             qpos layout is unknown",
            model.doc.root.attr("model").unwrap_or("mjcf"),
            crate::error::list_names(model.tree.opaque.iter())
        ));
        return Ok(Vec::new());
    }
    let mut out = Vec::with_capacity(own.len());
    for (i, key) in own.iter().enumerate() {
        out.push(own_key(model.doc, model.tree, key, i)?);
    }
    for a in model.attached {
        out.extend(attached_keys(a, model.tree, compilers, warnings)?);
    }
    Ok(out)
}

/// One of a model's own keys, the `i`-th.
fn own_key(doc: &Document, tree: &BodyTree<'_>, key: &Element, i: usize) -> Result<FullKey> {
    let attrs = Attrs::own(doc, key);
    let values = match attrs.text("qpos") {
        None => Vec::new(),
        Some(text) => {
            parse_numbers(text).ok_or_else(|| attrs.bad("qpos", text, "a list of numbers"))?
        }
    };
    if values.len() > tree.nq {
        return Err(attrs.error(format!(
            "qpos has {} entries, more than the model's {} (nq)",
            values.len(),
            tree.nq
        )));
    }
    let mut full = vec![None; tree.nq];
    for (slot, v) in full.iter_mut().zip(values) {
        *slot = Some(v);
    }
    let name = key
        .attr("name")
        .map_or_else(|| format!("key{i}"), String::from);
    Ok(FullKey { name, values: full })
}

/// The keys attached model `a` brings, over the `qpos` of the attaching
/// model (whose tree is `tree`), named with `a`'s prefix.
fn attached_keys(
    a: &Attached,
    tree: &BodyTree<'_>,
    compilers: &Compilers,
    warnings: &mut Vec<String>,
) -> Result<Vec<FullKey>> {
    let defaults = Defaults::read(&a.doc)?;
    let inner_tree = BodyTree::read(&a.doc, &defaults, compilers)?;
    let inner = Keyed {
        doc: &a.doc,
        tree: &inner_tree,
        attached: &a.nested,
    };
    let keys = model_keys(&inner, compilers, warnings)?;
    if keys.is_empty() {
        return Ok(Vec::new());
    }
    let (copies, replicated) = copied_entries(a, &inner_tree, tree);
    if replicated {
        warnings.push(format!(
            "the keys attached with prefix {:?} are replicated: as in MuJoCo, they give the \
             first replica's joints",
            a.prefix
        ));
    }
    Ok(keys
        .into_iter()
        .map(|key| {
            let mut values = vec![None; tree.nq];
            for &(to, from, n) in &copies {
                for k in 0..n {
                    values[to + k] = key.values.get(from + k).copied().flatten();
                }
            }
            FullKey {
                name: format!("{}{}", a.prefix, key.name),
                values,
            }
        })
        .collect())
}

/// The `qpos` entries an attach copies: `(address in the attaching model,
/// address in the attached one, count)` per attached joint (the first copy
/// of a replicated one), and whether some joint was replicated.
fn copied_entries(
    a: &Attached,
    inner: &BodyTree<'_>,
    outer: &BodyTree<'_>,
) -> (Vec<(usize, usize, usize)>, bool) {
    let stamped = |tree: &BodyTree<'_>| -> Vec<(String, usize, usize)> {
        let joints = tree.bodies.iter().flat_map(|b| &b.joints);
        joints
            .filter_map(|j| {
                let stamp = j.element.attr(&a.stamp)?;
                Some((stamp.to_string(), j.qpos, j.kind.nq()))
            })
            .collect()
    };
    let inner_at: HashMap<String, usize> = stamped(inner)
        .into_iter()
        .map(|(stamp, qpos, _)| (stamp, qpos))
        .collect();
    let mut seen = HashMap::new();
    let mut replicated = false;
    let mut copies = Vec::new();
    for (stamp, qpos, n) in stamped(outer) {
        let Some(&from) = inner_at.get(&stamp) else {
            continue;
        };
        if seen.insert(stamp, qpos).is_some() {
            replicated = true;
            continue;
        }
        copies.push((qpos, from, n));
    }
    (copies, replicated)
}
