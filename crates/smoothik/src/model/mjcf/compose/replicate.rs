//! `<replicate>` expanded into frames (see the [parent module](super)):
//! replica `i` rotated by `i * euler`, placed at `p_i`, names suffixed.

use nalgebra::{UnitQuaternion, Vector3};

use super::{Composer, ModelCx};
use crate::error::Result;
use crate::model::mjcf::attrs::Attrs;
use crate::model::mjcf::element::Element;
use crate::model::mjcf::namespace::{
    namespace_reference, namespace_tree, referencing_inside, touching, tree_names,
};
use crate::model::mjcf::orientation;

impl Composer {
    /// The frames of a replicate whose content is expanded already.
    pub(super) fn replicate(&mut self, element: Element, cx: &mut ModelCx) -> Result<Vec<Element>> {
        let doc = self.describer();
        let attrs = Attrs::own(&doc, &element);
        if !attrs.has("count") {
            return Err(attrs.error("a replicate needs a count"));
        }
        let count = attrs.int("count", 1)?;
        if count < 1 {
            return Err(attrs.error(format!("count must be positive, got {count}")));
        }
        let count = count as usize;
        let offset = Vector3::from(attrs.floats::<3>("offset", [0.0; 3], false)?);
        let euler = attrs.floats::<3>("euler", [0.0; 3], false)?;
        let sep = element.attr("sep").unwrap_or_default().to_string();
        let compiler = self.compilers[cx.scope].clone();
        let size = element.children.iter().map(Element::size).sum::<usize>();
        self.count(count.saturating_mul(size), &element)?;
        let mut names = tree_names(&element.children);
        let digits = count.to_string().len();
        let mut position = Vector3::zeros();
        let mut frames = Vec::with_capacity(count);
        let mut copies: Vec<Vec<Element>> = vec![Vec::new(); cx.sections.len()];
        let inside = referencing_inside(&mut cx.sections, &mut names, Element::clone);
        for i in 0..count {
            let angles = euler.map(|a| compiler.angle(i as f64 * a));
            let quat = UnitQuaternion::new_normalize(orientation::euler(angles, compiler.eulerseq));
            let suffix = format!("{sep}{i:0digits$}");
            let mut frame = Element::new(
                "frame".into(),
                vec![
                    ("pos".into(), numbers(position.as_slice())),
                    ("quat".into(), numbers(&[quat.w, quat.i, quat.j, quat.k])),
                ],
                element.children.clone(),
                element.file,
                element.line,
            );
            frame.scope = element.scope;
            if let Some(class) = element.attr("childclass") {
                frame.set_attr("childclass", class.to_string());
            }
            for child in &mut frame.children {
                namespace_tree(child, "", &suffix, false);
            }
            frames.push(frame);
            for (section, list) in inside.iter().enumerate() {
                for &k in list {
                    let mut copy = cx.sections[section].children[k].clone();
                    namespace_reference(&mut copy, "", &suffix, false);
                    copies[section].push(copy);
                }
            }
            position += quat * offset;
        }
        for ((section, added), inside) in cx.sections.iter_mut().zip(copies).zip(&inside) {
            let touched = touching(section, &names);
            if let Some(&k) = touched.iter().find(|k| !inside.contains(k)) {
                let entry = &section.children[k];
                return Err(self.error(
                    entry,
                    format!(
                        "names elements of the replicate at {} and elements outside it; the \
                         replicate replaces the former by its replicas, so MuJoCo refuses this",
                        self.place(&element)
                    ),
                ));
            }
            let mut k = 0;
            section.children.retain(|_| {
                k += 1;
                !touched.contains(&(k - 1))
            });
            section.children.extend(added);
        }
        Ok(frames)
    }
}

/// Numbers as MJCF writes them, each exactly (shortest round trip).
fn numbers(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:?}"))
        .collect::<Vec<_>>()
        .join(" ")
}
