//! The layering of ARCHITECTURE.md, kept by reading the source: every
//! `crate::...` path (and every `super::` path that leaves its top module)
//! in the code of each module's files must point down the layers, generic
//! code must never name an analytic family's module or type, and the files
//! of every folder must import each other one way (no circle of files
//! anywhere in the crate; a folder's `mod.rs` re-exports are not a circle).
//! Comments and doc comments are not read (a doc link is not a dependency).
//!
//! The checker is tested on synthetic bad sources too, so that a checker
//! that finds nothing cannot pass.

mod architecture_support;

use architecture_support::{code_only, module_path, path_tails, read_sources, references, Source};
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The top modules a module may reference (besides itself and `error`).
fn allowed(top: &str) -> Option<&'static [&'static str]> {
    Some(match top {
        "error" => &[],
        "linalg" => &[],
        "model" => &[],
        "kinematics" => &["model", "linalg"],
        "methods" => &["model", "linalg", "kinematics"],
        "analytic" => &["model", "linalg", "kinematics"],
        "collision" => &["model", "linalg", "kinematics"],
        "solve" => &[
            "model",
            "linalg",
            "kinematics",
            "methods",
            "analytic",
            "collision",
        ],
        "path" => &[
            "model",
            "linalg",
            "kinematics",
            "methods",
            "analytic",
            "solve",
            "collision",
        ],
        "control" => &[
            "model",
            "linalg",
            "kinematics",
            "methods",
            "analytic",
            "solve",
            "collision",
        ],
        _ => return None,
    })
}

/// Files of `analytic/` that are generic, the shared pieces at the top
/// (every folder there but `closed_form/` is a family); `families` (the
/// recognisers), `entry` (the public entry points) and `mod` name the
/// families by design.
const ANALYTIC_GENERIC: &[&str] = &[
    "closed_form",
    "family",
    "optimise",
    "paden_kahan",
    "raw",
    "solution",
    "subproblems",
];
const ANALYTIC_HUBS: &[&str] = &["entry", "families", "mod"];

/// Solver adapters in `solve/` that wrap a family's public entry points
/// (`analytic::wam_analytic`, ...) for the registry: they may name the
/// family's functions, never its modules or types.
const SOLVE_ADAPTERS: &[&str] = &["solve/direct/", "solve/registry.rs"];

/// The analytic families' module names and the names of their items
/// re-exported by `analytic/mod.rs` (`pub use wam::{Wam, ...}`).
fn family_names(sources: &[Source]) -> (BTreeSet<String>, BTreeSet<String>) {
    let mut modules = BTreeSet::new();
    for s in sources {
        let m = module_path(&s.path);
        if m.len() >= 2 && m[0] == "analytic" {
            let name = &m[1];
            if !ANALYTIC_GENERIC.contains(&name.as_str()) && !ANALYTIC_HUBS.contains(&name.as_str())
            {
                modules.insert(name.clone());
            }
        }
    }
    let mut items = BTreeSet::new();
    if let Some(root) = sources.iter().find(|s| s.path == "analytic/mod.rs") {
        let code = code_only(&root.text);
        let chars: Vec<char> = code.chars().collect();
        let mut k = 0;
        while let Some(pos) = code[k..].find("pub use ") {
            let mut i = code[..k + pos + 8].chars().count();
            for tail in path_tails(&chars, &mut i) {
                if tail.first().is_some_and(|m| modules.contains(m)) && tail.len() >= 2 {
                    items.insert(tail.last().expect("non-empty").clone());
                }
            }
            k += pos + 8;
        }
    }
    (modules, items)
}

/// Every violation in `sources`, one line each.
fn violations(sources: &[Source]) -> Vec<String> {
    let (family_modules, family_items) = family_names(sources);
    let mut found = Vec::new();
    for s in sources {
        let here = module_path(&s.path);
        let Some(top) = here.first() else {
            continue; // lib.rs may reference everything.
        };
        let Some(ok) = allowed(top) else {
            found.push(format!(
                "{}: unknown top module `{top}` (add it to the layers)",
                s.path
            ));
            continue;
        };
        let generic_analytic = top == "analytic"
            && here
                .get(1)
                .is_some_and(|m| ANALYTIC_GENERIC.contains(&m.as_str()));
        let adapter = SOLVE_ADAPTERS.iter().any(|a| s.path.starts_with(a));
        for r in references(s) {
            let Some(target) = r.first() else { continue };
            let is_module_name = allowed(target).is_some();
            if !is_module_name {
                continue; // An item of the crate root (`crate::Error`) or a local path.
            }
            if target != top && target != "error" && !ok.contains(&target.as_str()) {
                found.push(format!(
                    "{}: `{}` points up or across",
                    s.path,
                    r.join("::")
                ));
                continue;
            }
            if target == "analytic" {
                let family_module = r.get(1).is_some_and(|m| family_modules.contains(m));
                let family_item = r[1..].iter().any(|n| family_items.contains(n));
                let generic_code = top != "analytic" || generic_analytic;
                if generic_code && (family_module || (family_item && !adapter)) {
                    found.push(format!(
                        "{}: generic code names a family: `{}`",
                        s.path,
                        r.join("::")
                    ));
                }
                if generic_analytic
                    && r.get(1)
                        .is_some_and(|m| ANALYTIC_HUBS.contains(&m.as_str()))
                {
                    found.push(format!(
                        "{}: generic file names a family through the hub: `{}`",
                        s.path,
                        r.join("::")
                    ));
                }
                if generic_code && adapter && family_item {
                    found.push(format!(
                        "{}: adapter names a family's type: `{}`",
                        s.path,
                        r.join("::")
                    ));
                }
            }
        }
    }
    for circle in circles(sources) {
        found.push(format!("import circle: {}", circle.join(" <-> ")));
    }
    found
}

/// Whether a file is a folder's hub (`mod.rs`) or the crate root: a
/// parent's re-exports of its children are not a circle.
fn is_hub(path: &str) -> bool {
    path == "lib.rs" || path.ends_with("/mod.rs") || path == "mod.rs"
}

/// The files each (non-hub) file imports: every referenced path resolved to
/// the longest module prefix that is a file of its own, hubs left out.
fn file_imports(sources: &[Source]) -> BTreeMap<String, BTreeSet<String>> {
    let files: BTreeMap<Vec<String>, &str> = sources
        .iter()
        .filter(|s| !is_hub(&s.path))
        .map(|s| (module_path(&s.path), s.path.as_str()))
        .collect();
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for s in sources.iter().filter(|s| !is_hub(&s.path)) {
        let edges = graph.entry(s.path.clone()).or_default();
        for r in references(s) {
            let target = (1..=r.len()).rev().find_map(|k| files.get(&r[..k]));
            if let Some(t) = target.filter(|t| **t != s.path) {
                edges.insert(t.to_string());
            }
        }
    }
    graph
}

/// The import circles among the crate's files (strongly connected
/// components of two or more files, by Tarjan's algorithm), each sorted.
fn circles(sources: &[Source]) -> Vec<Vec<String>> {
    struct Tarjan<'a> {
        graph: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        out: Vec<Vec<String>>,
    }
    impl<'a> Tarjan<'a> {
        fn visit(&mut self, v: &'a str) {
            let n = self.index.len();
            self.index.insert(v, n);
            self.low.insert(v, n);
            self.stack.push(v);
            for w in self.graph.get(v).into_iter().flatten() {
                let w = w.as_str();
                if !self.index.contains_key(w) {
                    self.visit(w);
                    let lw = self.low[w];
                    let lv = self.low.get_mut(v).expect("visited");
                    *lv = (*lv).min(lw);
                } else if self.stack.contains(&w) {
                    let iw = self.index[w];
                    let lv = self.low.get_mut(v).expect("visited");
                    *lv = (*lv).min(iw);
                }
            }
            if self.low[v] == self.index[v] {
                let mut component = Vec::new();
                while let Some(w) = self.stack.pop() {
                    component.push(w.to_string());
                    if w == v {
                        break;
                    }
                }
                if component.len() > 1 {
                    component.sort();
                    self.out.push(component);
                }
            }
        }
    }
    let graph = file_imports(sources);
    let mut t = Tarjan {
        graph: &graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        out: Vec::new(),
    };
    for v in graph.keys() {
        if !t.index.contains_key(v.as_str()) {
            t.visit(v);
        }
    }
    t.out
}

fn synthetic(files: &[(&str, &str)]) -> Vec<Source> {
    let mut s: Vec<Source> = files
        .iter()
        .map(|(p, t)| Source {
            path: p.to_string(),
            text: t.to_string(),
        })
        .collect();
    s.push(Source {
        path: "analytic/mod.rs".into(),
        text: "pub mod wam;\npub use wam::{Wam, WamDims};\npub use solution::{Cost, Solution};"
            .into(),
    });
    s.push(Source {
        path: "analytic/wam/mod.rs".into(),
        text: String::new(),
    });
    s
}

#[test]
fn the_crate_keeps_its_layers() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut sources = Vec::new();
    read_sources(&root, &root, &mut sources);
    assert!(sources.len() > 50, "read the crate's sources");
    let found = violations(&sources);
    assert!(
        found.is_empty(),
        "layering violations (see ARCHITECTURE.md):\n{}",
        found.join("\n")
    );
}

#[test]
fn the_checker_finds_imports_that_point_up_or_across() {
    let bad = [
        ("methods/foo.rs", "use crate::solve::Options;"),
        (
            "kinematics/fk.rs",
            "use crate::{model::Model, methods::Params};",
        ),
        ("linalg/svd.rs", "fn f() { crate::kinematics::fk::fk(); }"),
        (
            "methods/a/b.rs",
            "use super::super::super::solve::IkResult;",
        ),
        (
            "analytic/wam/solver.rs",
            "use crate::solve::LIMIT_TOLERANCE;",
        ),
        ("path/mod.rs", "use crate::control::Controller;"),
        ("model/dh.rs", "use crate::analytic::Cost;"),
        ("collision/checker/mod.rs", "use crate::solve::Options;"),
        ("collision/scene.rs", "use crate::methods::Params;"),
        ("kinematics/task.rs", "use crate::collision::Scene;"),
        ("model/urdf/links.rs", "use crate::collision::Shape;"),
    ];
    for (path, text) in bad {
        let found = violations(&synthetic(&[(path, text)]));
        assert_eq!(found.len(), 1, "{path}: {text} gives {found:?}");
        assert!(found[0].contains("points up or across"), "{found:?}");
    }
}

#[test]
fn the_checker_finds_generic_code_that_names_a_family() {
    let bad = [
        (
            "solve/trajectory.rs",
            "use crate::analytic::wam::solver::WamParts;",
        ),
        ("solve/auto/seeds.rs", "use crate::analytic::{Cost, Wam};"),
        (
            "solve/direct/x.rs",
            "fn f() { crate::analytic::Wam::new(m); }",
        ),
        ("path/mod.rs", "use crate::analytic::{self, wam::{Wam}};"),
        ("analytic/closed_form.rs", "use super::wam::Wam;"),
        (
            "analytic/solution.rs",
            "pub use super::families::closed_form_for;",
        ),
    ];
    for (path, text) in bad {
        let found = violations(&synthetic(&[(path, text)]));
        assert!(!found.is_empty(), "{path}: {text} passed");
        assert!(found.iter().all(|f| f.contains("family")), "{found:?}");
    }
}

#[test]
fn the_checker_finds_a_circle_between_any_files() {
    let circles_of = |files: &[(&str, &str)]| -> Vec<String> {
        violations(&synthetic(files))
            .into_iter()
            .filter(|f| f.contains("import circle"))
            .collect()
    };
    // The two circles of issue 27, as they were.
    let urdf = circles_of(&[
        ("model/urdf/import.rs", "use super::mimic::{self, Role};"),
        ("model/urdf/mimic.rs", "use super::import::urdf_error;"),
    ]);
    assert_eq!(urdf.len(), 1, "{urdf:?}");
    let control = circles_of(&[
        (
            "control/stacked.rs",
            "fn f() { let g = [0.0; super::controller::MAX_LEVEL_ROWS]; }",
        ),
        ("control/controller.rs", "use super::priority::apply_level;"),
        (
            "control/priority.rs",
            "use super::stacked::{stacked_step, StackState};",
        ),
    ]);
    assert_eq!(control.len(), 1, "{control:?}");
    assert!(control[0].contains("control/priority.rs"), "{control:?}");
    // Across folders and through a nested file.
    let nested = circles_of(&[
        ("path/edges.rs", "use crate::path::dp::ladder::cheapest;"),
        ("path/dp/mod.rs", "pub use ladder::cheapest;"),
        ("path/dp/ladder.rs", "use super::super::edges::verify;"),
    ]);
    assert_eq!(nested.len(), 1, "{nested:?}");
    // One way is no circle, and a hub's re-exports are not one either.
    let one_way = circles_of(&[
        (
            "control/stacked.rs",
            "use super::stack_scratch::MAX_LEVEL_ROWS;",
        ),
        (
            "control/controller.rs",
            "pub use super::stack_scratch::MAX_LEVEL_ROWS;",
        ),
        (
            "control/mod.rs",
            "pub use controller::Controller; pub use stacked::StackScratch;",
        ),
        ("control/stack_scratch.rs", "use crate::linalg::MAX_DOF;"),
    ]);
    assert!(one_way.is_empty(), "{one_way:?}");
}

#[test]
fn the_checker_finds_a_cycle_between_family_files() {
    let found = violations(&synthetic(&[
        ("analytic/wam/swivel.rs", "use super::solver::Wam;"),
        (
            "analytic/wam/geometry.rs",
            "use super::swivel::SwivelFrame;",
        ),
        ("analytic/wam/solver.rs", "use super::geometry::WamRaw;"),
    ]));
    assert!(found.iter().any(|f| f.contains("circle")), "{found:?}");
}

#[test]
fn the_checker_accepts_what_the_layers_allow() {
    let good = [
        ("solve/trajectory.rs", "use crate::analytic::{closed_form_for, ClosedForm};\nuse super::options::Options;"),
        ("solve/direct/wam_analytic.rs", "fn f() { analytic::wam_analytic(m, g, q); crate::analytic::wam_analytic(m, g, q); }"),
        ("methods/dls.rs", "// use crate::solve::Options;\n/// [`crate::solve`]\nuse crate::{kinematics::Workspace, linalg::mat};\nlet s = \"crate::solve\";"),
        ("analytic/wam/fixed.rs", "use super::solver::Wam;\nuse crate::model::Transform;"),
        ("path/mod.rs", "use crate::solve::Solver;\nuse crate::analytic::Solution;"),
        ("kinematics/fk.rs", "use crate::Error;\nuse crate::error::Result;"),
    ];
    for (path, text) in good {
        let found = violations(&synthetic(&[(path, text)]));
        assert!(found.is_empty(), "{path}: {found:?}");
    }
}
