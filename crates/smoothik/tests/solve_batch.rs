//! `solve_batch`: the same results as solving one goal at a time, whatever
//! the number of threads, with one seed or one seed per goal.

use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, Model};
use smoothik::solve::auto::seeds::SplitMix64;
use smoothik::solve::batch::{solve_batch, Seeds};
use smoothik::solve::{solve, IkResult, Options};
use smoothik::Error;

/// `count` reachable goals and a flat array of random seeds (`count x dof`).
fn goals_and_seeds(model: &Model, count: usize) -> (Vec<Goal>, Vec<f64>) {
    let mut rng = SplitMix64::new(99);
    let n = model.dof();
    let mut q = vec![0.0; n];
    let mut seeds = vec![0.0; count * n];
    let goals = (0..count)
        .map(|i| {
            rng.configuration(model, &mut q);
            rng.configuration(model, &mut seeds[i * n..(i + 1) * n]);
            Goal::Pose(tool_pose(model, &q))
        })
        .collect();
    (goals, seeds)
}

fn options() -> Options {
    Options {
        params: vec![("time_budget".into(), 60.0.into())],
        ..Options::default()
    }
}

fn same(a: &[IkResult], b: &[IkResult]) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        let bits = |r: &IkResult| r.q.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(x), bits(y));
        assert_eq!((x.status, x.iterations), (y.status, y.iterations));
        assert_eq!(x.position_error.to_bits(), y.position_error.to_bits());
    }
}

#[test]
fn batch_equals_sequential_for_any_thread_count() {
    for name in ["panda", "wam"] {
        let model = robots::load(name).unwrap();
        let n = model.dof();
        let (goals, seeds) = goals_and_seeds(&model, 40);
        let opts = options();
        let sequential: Vec<IkResult> = goals
            .iter()
            .enumerate()
            .map(|(i, g)| solve(&model, g, "auto", &seeds[i * n..(i + 1) * n], &opts).unwrap())
            .collect();
        assert!(sequential.iter().all(|r| r.converged && r.within_limits));
        for threads in [None, Some(1), Some(2), Some(3)] {
            let batch =
                solve_batch(&model, &goals, Seeds::Each(&seeds), "auto", &opts, threads).unwrap();
            same(&batch, &sequential);
        }
    }
}

#[test]
fn one_seed_for_all_goals_and_iterative_methods() {
    let model = robots::iiwa14();
    let (goals, _) = goals_and_seeds(&model, 25);
    let q0 = model.middle();
    for method in ["auto", "dls"] {
        let opts = if method == "auto" {
            options()
        } else {
            Options::default()
        };
        let sequential: Vec<IkResult> = goals
            .iter()
            .map(|g| solve(&model, g, method, &q0, &opts).unwrap())
            .collect();
        let batch = solve_batch(&model, &goals, Seeds::One(&q0), method, &opts, Some(2)).unwrap();
        same(&batch, &sequential);
    }
}

#[test]
fn bad_batches_are_errors() {
    let model = robots::ur5();
    let (goals, seeds) = goals_and_seeds(&model, 4);
    let opts = options();
    let short = &seeds[..seeds.len() - 1];
    let r = solve_batch(&model, &goals, Seeds::Each(short), "auto", &opts, None);
    assert!(matches!(r, Err(Error::WrongLength { .. })));
    let r = solve_batch(&model, &goals, Seeds::One(&seeds[..5]), "auto", &opts, None);
    assert!(matches!(r, Err(Error::WrongLength { .. })));
    let r = solve_batch(&model, &goals, Seeds::Each(&seeds), "auto", &opts, Some(0));
    assert!(matches!(r, Err(Error::ParameterOutOfRange { .. })));
    let r = solve_batch(&model, &goals, Seeds::Each(&seeds), "nope", &opts, None);
    assert!(matches!(r, Err(Error::UnknownMethod { .. })));
    let mut nan = seeds.clone();
    nan[7] = f64::NAN;
    let r = solve_batch(&model, &goals, Seeds::Each(&nan), "auto", &opts, Some(2));
    assert!(matches!(r, Err(Error::NonFinite { .. })));
    let empty = solve_batch(&model, &[], Seeds::Each(&[]), "auto", &opts, None).unwrap();
    assert!(empty.is_empty());
}
