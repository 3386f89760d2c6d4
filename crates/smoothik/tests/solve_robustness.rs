//! Reliability of the core (issue 11): traces that grow with the steps
//! taken, a cancellation hook that every long call obeys, capped and pooled
//! threads, empty batches, a deterministic default budget for `auto`, whole
//! counts, validated cost weights and compact range messages.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use nalgebra::Vector3;
use smoothik::analytic::{self, Cost};
use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::robots;
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::batch::{effective_threads, solve_batch, Seeds, MAX_THREADS};
use smoothik::solve::options::{Cancel, MAX_TRACE_STEPS};
use smoothik::solve::trace::PREALLOCATED_STEPS;
use smoothik::solve::trajectory::solve_trajectory;
use smoothik::solve::{solve, IkResult, Options};
use smoothik::Error;

fn unreachable() -> Goal {
    Goal::Position(Vector3::new(5.0, 5.0, 5.0))
}

fn bits(r: &IkResult) -> Vec<u64> {
    r.q.iter().map(|v| v.to_bits()).collect()
}

/// A hook that says yes from its `after`-th question on, and counts them.
fn cancel_after(after: usize) -> (Cancel, Arc<AtomicUsize>) {
    let asked = Arc::new(AtomicUsize::new(0));
    let counter = Arc::clone(&asked);
    let cancel = Cancel::new(move || counter.fetch_add(1, Ordering::Relaxed) + 1 >= after);
    (cancel, asked)
}

#[test]
fn a_trace_reserves_little_and_grows_with_the_steps() {
    let wam = robots::wam();
    let opts = Options {
        trace: true,
        max_iter: MAX_TRACE_STEPS,
        stall_window: 0,
        ..Options::default()
    };
    let goal = Goal::Pose(tool_pose(
        &wam,
        &wam.middle().iter().map(|x| x + 0.2).collect::<Vec<_>>(),
    ));
    let r = solve(&wam, &goal, "smooth", &wam.middle(), &opts).unwrap();
    let t = r.trace.as_ref().unwrap();
    assert_eq!(t.len(), r.iterations + 1);
    assert!(r.iterations < PREALLOCATED_STEPS);
    // Room for at most the preallocated steps, not for max_iter.
    assert!(t.q.capacity() <= (PREALLOCATED_STEPS + 1) * wam.dof());
    assert!(t.error.capacity() <= PREALLOCATED_STEPS + 1);
    // A solve longer than the preallocation records every step.
    let long = Options {
        max_iter: 3 * PREALLOCATED_STEPS,
        ..opts.clone()
    };
    let r = solve(&wam, &unreachable(), "dls", &wam.middle(), &long).unwrap();
    assert_eq!(r.iterations, 3 * PREALLOCATED_STEPS);
    assert_eq!(r.trace.unwrap().len(), 3 * PREALLOCATED_STEPS + 1);
}

#[test]
fn a_traced_max_iter_above_the_cap_is_an_error_and_huge_counts_are_fine() {
    let wam = robots::wam();
    for max_iter in [MAX_TRACE_STEPS + 1, 1 << 62, usize::MAX] {
        let opts = Options {
            trace: true,
            max_iter,
            ..Options::default()
        };
        let r = solve(&wam, &unreachable(), "dls", &wam.middle(), &opts);
        assert!(
            matches!(r, Err(Error::ParameterOutOfRange { ref name, .. }) if name == "max_iter")
        );
    }
    let goal = Goal::Pose(tool_pose(
        &wam,
        &wam.middle().iter().map(|x| x + 0.1).collect::<Vec<_>>(),
    ));
    let opts = Options {
        max_iter: usize::MAX,
        ..Options::default()
    };
    assert!(
        solve(&wam, &goal, "dls", &wam.middle(), &opts)
            .unwrap()
            .converged
    );
}

#[test]
fn the_cancellation_hook_stops_every_long_call() {
    let wam = robots::wam();
    let panda = robots::panda();
    let endless = |cancel: Cancel| Options {
        max_iter: usize::MAX,
        stall_window: 0,
        cancel,
        ..Options::default()
    };
    // An endless iterative solve: stopped within CANCEL_INTERVAL iterations of the yes.
    let (cancel, asked) = cancel_after(10);
    let r = solve(
        &wam,
        &unreachable(),
        "transpose",
        &wam.middle(),
        &endless(cancel),
    );
    assert_eq!(r, Err(Error::Cancelled));
    assert_eq!(asked.load(Ordering::Relaxed), 10);
    // auto with a million restarts.
    let far = Goal::Position(Vector3::new(5.0, 0.0, 0.0));
    let mut opts = endless(cancel_after(50).0);
    opts.params = vec![("max_restarts".into(), 1e6.into())];
    assert_eq!(
        solve(&panda, &far, "auto", &panda.middle(), &opts),
        Err(Error::Cancelled)
    );
    // A batch and a trajectory of endless solves.
    let goals = vec![unreachable(); 64];
    let opts = endless(cancel_after(100).0);
    let r = solve_batch(
        &wam,
        &goals,
        Seeds::One(&wam.middle()),
        "dls",
        &opts,
        Some(2),
    );
    assert_eq!(r, Err(Error::Cancelled));
    let r = solve_trajectory(&wam, &goals, &wam.middle(), "dls", &opts, None);
    assert_eq!(r, Err(Error::Cancelled));
    // A trajectory of many short solves asks at every waypoint.
    let near = Goal::Pose(tool_pose(&wam, &wam.middle()));
    let path = vec![near; 1000];
    let (cancel, _) = cancel_after(20);
    let opts = Options {
        cancel,
        ..Options::default()
    };
    let r = solve_trajectory(&wam, &path, &wam.middle(), "dls", &opts, None);
    assert_eq!(r, Err(Error::Cancelled));
}

#[test]
fn thread_counts_are_capped_and_empty_batches_are_empty() {
    assert!(effective_threads(Some(0)).is_err());
    assert!(effective_threads(Some(MAX_THREADS + 1)).is_err());
    assert!(effective_threads(Some(1_000_000)).is_err());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert_eq!(effective_threads(Some(MAX_THREADS)).unwrap(), cores);
    assert_eq!(effective_threads(None).unwrap(), cores);
    let wam = robots::wam();
    let goals = vec![Goal::Pose(tool_pose(&wam, &wam.middle())); 3];
    let opts = Options::default();
    let one = Seeds::One(&wam.middle());
    // Many calls reuse the pools (a pool per call would take minutes here).
    for _ in 0..500 {
        let r = solve_batch(&wam, &goals, one, "auto", &opts, Some(MAX_THREADS)).unwrap();
        assert!(r.iter().all(|r| r.converged));
    }
    assert_eq!(
        solve_batch(&wam, &[], one, "auto", &opts, None).unwrap(),
        vec![]
    );
    assert_eq!(
        solve_batch(&wam, &[], Seeds::Each(&[]), "dls", &opts, Some(1)).unwrap(),
        vec![]
    );
}

#[test]
fn auto_by_default_reads_no_clock_and_gives_the_same_bits_on_any_thread_count() {
    let panda = robots::panda();
    let params = smoothik::solve::registry::default_params("auto").unwrap();
    assert_eq!(params.get("time_budget"), Some(0.0));
    let mut rng = SplitMix64::new(5);
    let mut q = vec![0.0; panda.dof()];
    let goals: Vec<Goal> = (0..40)
        .map(|i| {
            rng.configuration(&panda, &mut q);
            let mut pose = tool_pose(&panda, &q);
            if i % 8 == 0 {
                pose.translation.vector.x += 3.0;
            }
            Goal::Pose(pose)
        })
        .collect();
    let opts = Options::default();
    let seeds = Seeds::One(&panda.middle());
    let runs: Vec<Vec<IkResult>> = [Some(1), Some(2), None]
        .into_iter()
        .map(|t| solve_batch(&panda, &goals, seeds, "auto", &opts, t).unwrap())
        .collect();
    for run in &runs[1..] {
        for (a, b) in run.iter().zip(&runs[0]) {
            assert_eq!(bits(a), bits(b));
            assert_eq!((a.status, a.iterations), (b.status, b.iterations));
        }
    }
    assert!(runs[0]
        .iter()
        .enumerate()
        .all(|(i, r)| r.converged == (i % 8 != 0)));
}

#[test]
fn auto_honours_max_iter_and_whole_counts() {
    let wam = robots::wam();
    let q0 = wam.middle();
    let goal = Goal::Pose(tool_pose(
        &wam,
        &q0.iter().map(|x| x + 0.3).collect::<Vec<_>>(),
    ));
    let zero = Options {
        max_iter: 0,
        ..Options::default()
    };
    let r = solve(&wam, &goal, "auto", &q0, &zero).unwrap();
    assert_eq!((r.iterations, r.converged), (0, false));
    assert_eq!(r.q, q0);
    let at_goal = Goal::Pose(tool_pose(&wam, &q0));
    assert!(solve(&wam, &at_goal, "auto", &q0, &zero).unwrap().converged);
    for (name, value) in [("max_restarts", 2.5), ("local_iter", 7.5), ("seed", 0.5)] {
        let opts = Options {
            params: vec![(name.into(), value.into())],
            ..Options::default()
        };
        let r = solve(&wam, &goal, "auto", &q0, &opts);
        assert!(
            matches!(r, Err(Error::ParameterOutOfRange { .. })),
            "{name}"
        );
    }
}

#[test]
fn negative_cost_weights_are_rejected_and_messages_stay_short() {
    let wam = robots::wam();
    let goal = tool_pose(&wam, &wam.middle());
    let weights = [-1.0; 7];
    let cost = Cost::Weighted {
        reference: &[0.0; 7],
        weights: &weights,
    };
    let r = analytic::wam_with_cost(&wam, &goal, &cost, 72);
    assert!(matches!(r, Err(Error::ParameterOutOfRange { ref name, .. }) if name == "weights[0]"));
    let e = Error::ParameterOutOfRange {
        name: "gamma_max".into(),
        value: f64::MAX,
        reason: "r".into(),
    };
    assert_eq!(
        e.to_string(),
        "gamma_max = 1.7976931348623157e308 is out of range: r"
    );
    let opts = Options {
        params: vec![("gamma_max".into(), (-f64::MAX).into())],
        ..Options::default()
    };
    let msg = solve(&wam, &Goal::Pose(goal), "smooth", &wam.middle(), &opts)
        .unwrap_err()
        .to_string();
    assert!(msg.len() < 200, "{msg}");
}
