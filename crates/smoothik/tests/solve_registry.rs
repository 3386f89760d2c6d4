//! The method registry and the prebuilt-solver path: listing, parameters
//! recorded in results, workspace reuse.

mod methods_common;

use methods_common::*;
use smoothik::kinematics::TaskSpace;
use smoothik::methods::{ParamValue, Params};
use smoothik::model::robots;
use smoothik::solve::registry::{self, Builder};
use smoothik::solve::{solve, Options, Solver, SolverWorkspace};

/// The thirteen iterative methods of section 5, in the thesis's order, with
/// the joint-limit flag the thesis's tables use (direct solvers, e.g. the
/// analytic WAM solvers, may be registered after them).
#[test]
fn lists_the_thirteen_methods() {
    let ids: Vec<&str> = registry::all()
        .filter(|m| m.iterative)
        .map(|m| m.id)
        .collect();
    assert_eq!(
        ids,
        [
            "pinv",
            "transpose",
            "dls",
            "filtered",
            "sdls",
            "gradient_projection",
            "tp_clamping",
            "weighting",
            "clamping",
            "cont_tp_clamping",
            "smooth_filter",
            "cont_tp_clamping_sf",
            "smooth"
        ]
    );
    let limits: Vec<&str> = registry::all()
        .filter(|m| m.iterative && m.handles_limits)
        .map(|m| m.id)
        .collect();
    assert_eq!(
        limits,
        [
            "tp_clamping",
            "weighting",
            "clamping",
            "cont_tp_clamping",
            "cont_tp_clamping_sf",
            "smooth"
        ]
    );
    for info in registry::all() {
        assert!(!info.description.is_empty() && !info.section.is_empty());
        let builder = registry::entry(info.id).unwrap().builder;
        assert_eq!(info.iterative, matches!(builder, Builder::Iterative(_)));
        for spec in info.params {
            assert!(
                !spec.doc.is_empty(),
                "{}.{} undocumented",
                info.id,
                spec.name
            );
        }
    }
}

/// Documented defaults of the thesis: `sdls` γ_max = π/4, the smooth filter's
/// ν = 10 and σ0 = 0.005, gradient projection's μ = 0.2.
#[test]
fn thesis_defaults() {
    let get = |id: &str, name: &str| registry::default_params(id).unwrap().get(name).unwrap();
    assert_eq!(get("sdls", "gamma_max"), std::f64::consts::FRAC_PI_4);
    assert_eq!(
        (get("smooth_filter", "nu"), get("smooth_filter", "sigma0")),
        (10.0, 0.005)
    );
    assert_eq!(get("gradient_projection", "mu"), 0.2);
    assert_eq!(
        registry::default_params("gradient_projection")
            .unwrap()
            .choice("secondary"),
        Some("manipulability")
    );
    assert_eq!(get("pinv", "alpha"), 1.0);
}

/// The result records the method and every parameter used: defaults plus
/// the overrides.
#[test]
fn results_record_parameters() {
    let arm = robots::planar4r();
    let (q0, goal) = nearby_cases(&arm, TaskSpace::PlanarPosition, 1, 0.2, 3).remove(0);
    let o = Options {
        params: vec![
            ("gamma_max".into(), ParamValue::Number(0.5)),
            ("beta".into(), ParamValue::Number(0.2)),
        ],
        ..Options::default()
    };
    let r = solve(&arm, &goal, "smooth", &q0, &o).unwrap();
    assert_eq!(r.method, "smooth");
    let used: Vec<(&str, f64)> = r.params.iter().collect();
    assert_eq!(
        used,
        [
            ("gamma_max", 0.5),
            ("lambda_jl", 0.5),
            ("beta", 0.2),
            ("nu", 10.0),
            ("sigma0", 0.005),
            ("joint_limit_error", 0.0),
            ("secondary", 0.0),
            ("mu", 0.2)
        ]
    );
    assert_eq!(r.params.method().id, "smooth");
}

/// A prebuilt solver with one workspace, reused across goals and robots of
/// different sizes, gives the same results as `solve`.
#[test]
fn solver_with_workspace_matches_solve() {
    let mut solver = Solver::new("dls").unwrap();
    solver.set("lambda", 0.01).unwrap();
    let arm = robots::planar4r();
    let mut ws = SolverWorkspace::new(&arm);
    let o = Options {
        params: params(&[("lambda", 0.01)]),
        ..Options::default()
    };
    for (model, task) in [
        (robots::planar4r(), TaskSpace::PlanarPosition),
        (robots::wam(), TaskSpace::Pose),
        (robots::planar4r(), TaskSpace::PlanarPosition),
    ] {
        for (q0, goal) in nearby_cases(&model, task, 3, 0.2, 5) {
            let a = solver
                .solve_with(&model, &goal, &q0, &Options::default(), &mut ws)
                .unwrap();
            let b = solve(&model, &goal, "dls", &q0, &o).unwrap();
            assert_eq!(a, b);
        }
    }
    assert_eq!(solver.params().get("lambda"), Some(0.01));
    let p = Params::with_overrides(
        registry::info("dls").unwrap(),
        &[("lambda".into(), ParamValue::Number(0.01))],
    )
    .unwrap();
    assert_eq!(Solver::from_params(p).unwrap().params(), solver.params());
}
