//! A warm `auto` solve allocates only the `IkResult` it returns (its own
//! test binary: the allocation counter is global, so nothing else may run
//! while it measures).

mod allocation_common;

use allocation_common::fewest_allocations_of;
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, Model};
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::{self, IkResult, Options, Solver, SolverWorkspace};

/// Allocations of each warm solve (the first, cold one fills `auto`'s
/// per-thread cache and is not counted) of `goals` from `starts`, and the
/// results.
fn warm_allocations(
    model: &Model,
    solver: &Solver,
    goals: &[Goal],
    starts: &[Vec<f64>],
) -> Vec<(usize, IkResult)> {
    let mut ws = SolverWorkspace::new(model);
    let options = Options::default();
    let _cold = solver.solve_with(model, &goals[0], &starts[0], &options, &mut ws);
    goals
        .iter()
        .zip(starts)
        .map(|(goal, q0)| {
            let mut result = None;
            let n = fewest_allocations_of(|| {
                result = Some(solver.solve_with(model, goal, q0, &options, &mut ws));
            });
            (n, result.unwrap().unwrap())
        })
        .collect()
}

/// A warm `auto` solve allocates exactly once: the `q` of the returned
/// `IkResult` (which holds no other heap data: no trace, `params` inline).
/// Goals by FK of random configurations, from random starts, plus goals moved
/// out of reach; in mode `distance` every seed is tried (the WAM's analytic
/// seeds, the middle of the ranges, random ones), and the unreachable goals
/// also run the WAM's proof of unreachability. The UR5's reachable goals
/// are answered in closed form (its unreachable ones search and are proved
/// unreachable by it). The time budget is lifted so
/// that the seeds tried do not depend on the clock.
#[test]
fn warm_auto_solve_allocates_only_its_result() {
    for model in [robots::wam(), robots::panda(), robots::ur5()] {
        let mut rng = SplitMix64::new(3);
        let (mut goals, mut starts) = (Vec::new(), Vec::new());
        for i in 0..10 {
            let mut q = vec![0.0; model.dof()];
            rng.configuration(&model, &mut q);
            let mut pose = tool_pose(&model, &q);
            if i % 5 == 4 {
                pose.translation.vector *= 3.0;
            }
            goals.push(Goal::Pose(pose));
            rng.configuration(&model, &mut q);
            starts.push(q);
        }
        for mode in ["speed", "distance"] {
            let options = Options {
                params: vec![
                    ("time_budget".into(), 3600.0.into()),
                    ("max_restarts".into(), 12.0.into()),
                    ("mode".into(), mode.into()),
                ],
                ..Options::default()
            };
            let solver = Solver::with_params("auto", &options.params).unwrap();
            let solved = warm_allocations(&model, &solver, &goals, &starts);
            let (goal, q0) = (&goals[1], &starts[1]);
            let n = fewest_allocations_of(|| {
                solve::solve(&model, goal, "auto", q0, &options).unwrap();
            });
            assert_eq!(
                n,
                1,
                "{} {mode}: solve::solve, only the result's q expected",
                model.name()
            );
            for (i, (n, result)) in solved.iter().enumerate() {
                assert_eq!(
                    *n,
                    1,
                    "{} {mode}, goal {i} ({:?}): only the result's q expected",
                    model.name(),
                    result.status
                );
                assert_eq!(
                    result.converged,
                    i % 5 != 4,
                    "{} {mode}, goal {i}",
                    model.name()
                );
            }
        }
    }
}
