//! Generated and mutated URDF documents for fuzzing the importer, and the
//! property every one of them must satisfy: no panic, and a model that
//! round-trips through `to_urdf` when the import succeeds.
//!
//! Used by `tests/model_urdf_fuzz.rs` and by `examples/fuzz_urdf.rs`.
#![allow(dead_code)]

use proptest::prelude::*;
use smoothik::kinematics::fk;
use smoothik::model::urdf;

/// A document and the links asked for.
#[derive(Debug, Clone)]
pub struct FuzzCase {
    /// The URDF text.
    pub xml: String,
    /// `base_link` argument.
    pub base: Option<String>,
    /// `tip_link` argument.
    pub tip: Option<String>,
}

const LINKS: usize = 8;

/// Numbers as they may be written: ordinary, special and malformed.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        200 => (-3.0..3.0f64).prop_map(|v| format!("{v}")),
        1 => prop::sample::select(vec![
            "nan", "inf", "-inf", "1e308", "-1e308", "1e-320", "0", "-0", "", "abc", "1e", "+.5",
        ])
        .prop_map(String::from),
    ]
}

fn vector() -> impl Strategy<Value = String> {
    prop_oneof![
        100 => (number(), number(), number()).prop_map(|(a, b, c)| format!("{a} {b} {c}")),
        1 => prop::sample::select(vec!["0 0 0", "1 2", "1 2 3 4", "", "0 0 1"]).prop_map(String::from),
    ]
}

fn joint_type() -> impl Strategy<Value = &'static str> {
    prop_oneof![
        30 => prop::sample::select(vec!["revolute", "revolute", "continuous", "prismatic", "fixed"]),
        1 => prop::sample::select(vec!["floating", "planar", "spherical", "hinge"]),
    ]
}

fn limit() -> impl Strategy<Value = String> {
    prop_oneof![
        1 => (number(), number()).prop_map(|(lo, hi)| {
            format!("<limit lower=\"{lo}\" upper=\"{hi}\" effort=\"1\" velocity=\"1\"/>")
        }),
        12 => (-3.0..0.0f64, 0.1..3.0f64).prop_map(|(lo, hi)| {
            format!("<limit lower=\"{lo}\" upper=\"{hi}\" effort=\"1\" velocity=\"1\"/>")
        }),
        1 => Just("<limit/>".to_string()),
        1 => Just(String::new()),
    ]
}

fn mimic() -> impl Strategy<Value = String> {
    prop_oneof![
        20 => Just(String::new()),
        1 => (0..LINKS + 1, number(), number()).prop_map(|(j, m, o)| {
            format!("<mimic joint=\"j{j}\" multiplier=\"{m}\" offset=\"{o}\"/>")
        }),
        1 => (0..LINKS + 1).prop_map(|j| format!("<mimic joint=\"j{j}\"/>")),
    ]
}

/// One `<joint>`; `child` is usually `l{index + 1}` and `parent` an earlier
/// link, so that most documents are trees, but not always.
fn joint(index: usize) -> impl Strategy<Value = String> {
    let parent = prop_oneof![12 => Just(index), 4 => 0..index + 1, 1 => 0..LINKS + 1];
    let child = prop_oneof![40 => Just(index + 1), 1 => 0..LINKS + 1];
    (
        parent,
        child,
        joint_type(),
        vector(),
        vector(),
        vector(),
        limit(),
        mimic(),
    )
        .prop_map(move |(p, c, kind, xyz, rpy, axis, limit, mimic)| {
            format!(
                "<joint name=\"j{index}\" type=\"{kind}\"><parent link=\"l{p}\"/>\
                 <child link=\"l{c}\"/><origin xyz=\"{xyz}\" rpy=\"{rpy}\"/>\
                 <axis xyz=\"{axis}\"/>{limit}{mimic}</joint>"
            )
        })
}

/// A generated document: up to `LINKS` links joined by mostly valid joints.
pub fn generated_case() -> impl Strategy<Value = FuzzCase> {
    let version = prop::sample::select(vec!["", " version=\"1.0\"", " version=\"1.2\""]);
    (1..LINKS, version)
        .prop_flat_map(|(n, version)| {
            let joints: Vec<_> = (0..n).map(joint).collect();
            let extra_link = prop::bool::weighted(0.1);
            (
                joints,
                extra_link,
                link_choice(),
                link_choice(),
                Just((n, version)),
            )
        })
        .prop_map(|(joints, extra, base, tip, (n, version))| {
            let count = n + 1 + usize::from(extra);
            let links: String = (0..count)
                .map(|i| format!("<link name=\"l{i}\"/>"))
                .collect();
            FuzzCase {
                xml: format!(
                    "<robot name=\"fuzz\"{version}>{links}{}</robot>",
                    joints.concat()
                ),
                base,
                tip,
            }
        })
}

fn link_choice() -> impl Strategy<Value = Option<String>> {
    prop_oneof![
        6 => Just(None),
        2 => (0..LINKS).prop_map(|i| Some(format!("l{i}"))),
        1 => Just(Some("missing".to_string())),
    ]
}

/// Snippets inserted by mutation.
const TOKENS: &[&str] = &[
    "<",
    ">",
    "/>",
    "\"",
    "=",
    "<joint",
    "</joint>",
    "<link name=\"x\"/>",
    "type=\"fixed\"",
    "type=\"continuous\"",
    "nan",
    "inf",
    "-",
    "<mimic joint=\"panda_joint1\"/>",
    "<!--",
    "-->",
    "&amp;",
    "&",
    "<![CDATA[",
    "]]>",
    "\u{0}",
    "\u{feff}",
    "version=\"1.2\"",
    "<limit/>",
];

/// How to mutate a seed document.
#[derive(Debug, Clone)]
pub enum Mutation {
    /// Remove `len` chars at `at` (fractions of the length).
    Delete(f64, f64),
    /// Copy the range `[at, at + len)` to just after it.
    Duplicate(f64, f64),
    /// Insert `TOKENS[token]` at `at`.
    Insert(f64, usize),
    /// Keep only the first fraction of the document.
    Truncate(f64),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (0.0..1.0f64, 0.0..0.05f64).prop_map(|(a, l)| Mutation::Delete(a, l)),
        (0.0..1.0f64, 0.0..0.05f64).prop_map(|(a, l)| Mutation::Duplicate(a, l)),
        (0.0..1.0f64, 0..TOKENS.len()).prop_map(|(a, t)| Mutation::Insert(a, t)),
        (0.0..1.0f64).prop_map(Mutation::Truncate),
    ]
}

/// Applies `mutations` to `seed`, on char boundaries.
pub fn mutate(seed: &str, mutations: &[Mutation]) -> String {
    let mut chars: Vec<char> = seed.chars().collect();
    for m in mutations {
        let n = chars.len();
        let at = |f: f64| ((f * n as f64) as usize).min(n);
        match *m {
            Mutation::Delete(a, l) => {
                let start = at(a);
                let end = (start + at(l)).min(n);
                chars.drain(start..end);
            }
            Mutation::Duplicate(a, l) => {
                let start = at(a);
                let end = (start + at(l)).min(n);
                let copy: Vec<char> = chars[start..end].to_vec();
                chars.splice(end..end, copy);
            }
            Mutation::Insert(a, t) => {
                let pos = at(a);
                chars.splice(pos..pos, TOKENS[t].chars());
            }
            Mutation::Truncate(f) => chars.truncate(at(f)),
        }
    }
    chars.into_iter().collect()
}

/// A mutated copy of one of `seeds`, with default links or a named tip.
pub fn mutated_case(seeds: Vec<String>) -> impl Strategy<Value = FuzzCase> {
    let count = seeds.len();
    (
        0..count,
        prop::collection::vec(mutation(), 1..5),
        link_choice(),
    )
        .prop_map(move |(s, mutations, tip)| FuzzCase {
            xml: mutate(&seeds[s], &mutations),
            base: None,
            tip,
        })
}

/// Runs the importer on `case`: it must return, without panicking; an
/// imported model with finite moderate FK must round-trip through
/// `to_urdf` with the same FK. Returns whether the import succeeded, or a
/// description of the broken property.
pub fn check_case(case: &FuzzCase) -> Result<bool, String> {
    let Ok(model) = urdf::from_urdf_str(&case.xml, case.base.as_deref(), case.tip.as_deref())
    else {
        return Ok(false);
    };
    let q = model.middle();
    let pose = fk(&model, &q).map_err(|e| format!("fk failed on an imported model: {e}"))?;
    let moderate = pose.to_homogeneous().iter().all(|v| v.abs() < 1e6);
    if !moderate {
        return Ok(true);
    }
    let again = urdf::from_urdf_str(&urdf::to_urdf(&model), None, None)
        .map_err(|e| format!("re-import of to_urdf failed: {e}"))?;
    let back = fk(&again, &q).map_err(|e| format!("re-imported model: {e}"))?;
    let err = (back.to_homogeneous() - pose.to_homogeneous()).abs().max();
    let scale = 1.0 + pose.translation.vector.abs().max();
    if err > 1e-9 * scale || again.dof() != model.dof() {
        return Err(format!(
            "round trip changed FK by {err:e} (dof {} -> {})",
            model.dof(),
            again.dof()
        ));
    }
    Ok(true)
}
