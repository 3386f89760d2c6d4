//! Profiling aid for issue 25 item 5: the WAM's paths with a large step or an
//! unreachable waypoint. `cargo run --release --example wam_path_profile -- CASE`.

use std::time::Instant;

use smoothik::kinematics::fk::tool_pose;
use smoothik::kinematics::Goal;
use smoothik::model::{robots, Model, Transform};
use smoothik::path::{solve_path, PathOptions, PathResult};
use smoothik::solve::trajectory::{solve_trajectory, TrajectoryResult};
use smoothik::solve::{solve, Options};

fn shifted(p: &Transform, d: [f64; 3]) -> Transform {
    let v = p.translation.vector + nalgebra::Vector3::new(d[0], d[1], d[2]);
    Transform::from_parts(v.into(), p.rotation)
}

fn main() {
    let case = std::env::args().nth(1).unwrap_or_else(|| "step".into());
    let wam = robots::wam();
    let q0 = vec![0.052, 0.123, 0.05, 0.905, -1.614, 0.067, -0.081];
    let t0 = tool_pose(&wam, &q0);
    let goals: Vec<Goal> = match case.as_str() {
        "step" => vec![Goal::Pose(t0), Goal::Pose(shifted(&t0, [0.0, 0.0, -0.24]))],
        "far" => vec![Goal::Pose(t0), Goal::Pose(shifted(&t0, [3.0, 0.0, 0.0]))],
        // Issue 26 E6: 13 waypoints along a line, 3 of them moved 5 m away.
        "e6" => (0..13)
            .map(|k| {
                let far = if [3, 7, 10].contains(&k) { 5.0 } else { 0.0 };
                Goal::Pose(shifted(&t0, [far, 0.01 * k as f64, -0.01 * k as f64]))
            })
            .collect(),
        c if c.starts_with("d=") => {
            let d: Vec<f64> = c[2..].split(',').map(|x| x.parse().unwrap()).collect();
            vec![Goal::Pose(t0), Goal::Pose(shifted(&t0, [d[0], d[1], d[2]]))]
        }
        _ => {
            let n: usize = case.trim_start_matches("circle").parse().unwrap_or(40);
            (0..n)
                .map(|i| {
                    let a = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
                    let r = 0.12;
                    Goal::Pose(shifted(&t0, [0.0, r * a.cos() - r, r * a.sin()]))
                })
                .collect()
        }
    };
    let o = Options::default();
    let runs: usize = std::env::var("RUNS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(5);
    let mid = wam.middle();
    let singles = shortest(runs, || singles(&wam, &goals, &mid, &o));
    let reached = goals
        .iter()
        .filter(|g| solve(&wam, g, "auto", &mid, &o).unwrap().converged)
        .count();
    eprintln!(
        "{case}: {} waypoints, {reached} reached; singles {singles:.3e} s",
        goals.len()
    );
    let what = std::env::args().nth(2).unwrap_or_else(|| "both".into());
    if what != "path" {
        let t = shortest(runs, || {
            trajectory(&wam, &goals, &q0, &o);
        });
        let r = trajectory(&wam, &goals, &q0, &o);
        eprintln!(
            "  trajectory {t:.3e} s ({:.1}x singles), switches {:?}",
            t / singles,
            r.switches
        );
    }
    if what != "trajectory" {
        let p = PathOptions {
            threads: Some(1),
            ..PathOptions::default()
        };
        let t = shortest(runs, || {
            path(&wam, &goals, &q0, &o, &p);
        });
        let r = path(&wam, &goals, &q0, &o, &p);
        eprintln!(
            "  path {t:.3e} s ({:.1}x singles), reconfigurations {}, unreachable {:?}, complete {}",
            t / singles,
            r.reconfigurations.len(),
            r.unreachable,
            r.complete
        );
    }
}

// One function per measured call, never inlined, so that callgrind's
// inclusive counts of `singles`, `trajectory` and `path` compare the same
// work in any build (`valgrind --tool=callgrind`, then
// `callgrind_annotate --inclusive=yes`; RUNS=1 calls each twice, singles
// once more for the count of reached waypoints).

/// One `auto` solve per waypoint from the middle of the ranges (`wam.ik(T)`).
#[inline(never)]
fn singles(wam: &Model, goals: &[Goal], mid: &[f64], o: &Options) {
    for g in goals {
        solve(wam, g, "auto", mid, o).unwrap();
    }
}

#[inline(never)]
fn trajectory(wam: &Model, goals: &[Goal], q0: &[f64], o: &Options) -> TrajectoryResult {
    solve_trajectory(wam, goals, q0, "auto", o, None).unwrap()
}

#[inline(never)]
fn path(wam: &Model, goals: &[Goal], q0: &[f64], o: &Options, p: &PathOptions) -> PathResult {
    solve_path(wam, goals, Some(q0), o, p).unwrap()
}

/// The shortest wall time of `runs` calls of `f` \[s\]: on a loaded
/// machine the run least disturbed by other processes.
fn shortest(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..runs.max(1))
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[0]
}
