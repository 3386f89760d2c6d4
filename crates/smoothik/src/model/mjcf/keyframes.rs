//! `<keyframe><key name qpos>`: named configurations of the whole model,
//! cut down to the chain's variables.
//!
//! A key's `qpos` holds MuJoCo's `qpos` of every joint of the model in
//! MuJoCo's order (see `tree.rs`); entries it does not give take their
//! `qpos0` value (a hinge's or slide's `ref`), as in MuJoCo. The chain's
//! configuration is the entry of each variable's joint (the variable is
//! `qpos`, see `chain.rs`). An unnamed key is named `key<i>` (its index
//! among the keys). A key with more entries than the model's `qpos` is an
//! error; when the model has elements whose joints are not read
//! (`<composite>`, `<flexcomp>`), the `qpos` layout is unknown and the keys
//! are skipped with a warning. Replicated and attached joints are read
//! (`compose.rs`), so keys cover them; an attached model's own keys are
//! not attached.

use super::attrs::{parse_numbers, Attrs};
use super::element::Document;
use super::joints::Joint;
use super::tree::BodyTree;
use crate::error::Result;
use crate::model::Keyframe;

/// The keyframes of the document, as configurations of the variables whose
/// joints are `variable_joints` (one per variable, in variable order).
pub(super) fn read(
    doc: &Document,
    tree: &BodyTree<'_>,
    variable_joints: &[&Joint<'_>],
    warnings: &mut Vec<String>,
) -> Result<Vec<Keyframe>> {
    let keys: Vec<_> = doc
        .root
        .children_named("keyframe")
        .flat_map(|k| k.children_named("key"))
        .collect();
    if keys.is_empty() {
        return Ok(Vec::new());
    }
    if !tree.opaque.is_empty() {
        warnings.push(format!(
            "the model's {} keyframes are skipped: {} add joints that are not read, so their qpos \
             layout is unknown",
            keys.len(),
            crate::error::list_names(tree.opaque.iter())
        ));
        return Ok(Vec::new());
    }
    let mut out = Vec::with_capacity(keys.len());
    for (i, key) in keys.iter().enumerate() {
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
        let q: Vec<f64> = variable_joints
            .iter()
            .map(|j| values.get(j.qpos).copied().unwrap_or(j.reference))
            .collect();
        if let Some(bad) = q.iter().find(|v| !v.is_finite()) {
            return Err(attrs.error(format!("qpos must be finite, got {bad}")));
        }
        let name = key
            .attr("name")
            .map_or_else(|| format!("key{i}"), String::from);
        out.push(Keyframe { name, q });
    }
    Ok(out)
}
