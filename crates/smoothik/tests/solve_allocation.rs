//! No allocation inside the iteration loop: with a prebuilt solver and a
//! warm workspace, the number of heap allocations of a solve does not depend
//! on the number of iterations (only the returned `q`, and the trace's
//! buffers, preallocated before the loop, are allocated).

mod allocation_common;

use allocation_common::fewest_allocations_of;
use smoothik::kinematics::{fk, Goal, TaskSpace};
use smoothik::model::robots;
use smoothik::solve::{registry, Options, Solver, SolverWorkspace};

/// For every method on the WAM, trace on and off: a solve stopped after 2
/// iterations and one stopped after 40 allocate the same number of times.
#[test]
fn allocations_do_not_grow_with_iterations() {
    let wam = robots::wam();
    let q0 = [0.2, 0.5, -0.3, 1.4, 0.1, 0.4, -0.2];
    let far = [1.2, -0.5, 0.7, 0.4, -1.0, 1.1, 0.8];
    let goal = Goal::of_pose(TaskSpace::Pose, &fk(&wam, &far).unwrap());
    let mut ws = SolverWorkspace::new(&wam);
    for id in registry::all().filter(|m| m.iterative).map(|m| m.id) {
        let solver = Solver::new(id).unwrap();
        for trace in [false, true] {
            let run = |max_iter: usize, ws: &mut SolverWorkspace| {
                let o = Options {
                    max_iter,
                    trace,
                    tol_position: 1e-12,
                    tol_orientation: 1e-12,
                    stall_window: 0,
                    min_step: 0.0,
                    ..Options::default()
                };
                let mut iterations = 0;
                let n = fewest_allocations_of(|| {
                    iterations = solver
                        .solve_with(&wam, &goal, &q0, &o, ws)
                        .unwrap()
                        .iterations;
                });
                (n, iterations)
            };
            let (short, i_short) = run(2, &mut ws);
            let (long, i_long) = run(40, &mut ws);
            assert!(i_long > i_short, "{id}: {i_short} vs {i_long} iterations");
            assert_eq!(short, long, "{id} (trace {trace}): {short} allocations for {i_short} iterations, {long} for {i_long}");
            if !trace {
                assert_eq!(short, 1, "{id}: only the returned q is allocated");
            }
        }
    }
}
