//! Bad controller input gets an error that names the field; a NaN
//! configuration is an error, not a NaN command; starting outside the
//! limits is not an error.

use nalgebra::Vector3;
use smoothik::control::{ControlOptions, Controller, InverseOperator, Limit, Target, Task};
use smoothik::model::{robots, Transform};
use smoothik::Error;

fn wam_ctl(tasks: Vec<Vec<Task>>, limits: &[Limit]) -> Result<Controller, Error> {
    Controller::new(&robots::wam(), tasks, limits, ControlOptions::default())
}

fn field(e: Error) -> String {
    match e {
        Error::UnknownFrame { field, .. }
        | Error::ControlParameter { field, .. }
        | Error::InvalidLimit { field, .. } => field,
        Error::WrongLength { what, .. } | Error::NonFinite { what, .. } => what,
        Error::TaskMismatch { reason } => reason,
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn unknown_frame_names_the_field_and_lists_the_frames() {
    let e = wam_ctl(vec![vec![Task::frame("hand", Transform::identity())]], &[]).unwrap_err();
    assert_eq!(e.kind(), "UnknownFrame");
    assert!(e.to_string().contains("tool"), "{e}");
    assert_eq!(field(e), "tasks[0][0].frame");
}

#[test]
fn negative_gains_and_weights_name_their_field() {
    let mut t = Task::frame("tool", Transform::identity());
    if let Task::Frame(f) = &mut t {
        f.gain = -1.0;
    }
    assert_eq!(
        field(wam_ctl(vec![vec![t]], &[]).unwrap_err()),
        "tasks[0][0].gain"
    );
    let t = Task::Damping { weight: -0.1 };
    assert_eq!(
        field(wam_ctl(vec![vec![], vec![t]], &[]).unwrap_err()),
        "tasks[1][0].weight"
    );
    let t = Task::JointCentring {
        gain: f64::NAN,
        weight: 1.0,
    };
    assert_eq!(
        field(wam_ctl(vec![vec![t]], &[]).unwrap_err()),
        "tasks[0][0].gain"
    );
    let mut t = Task::frame("tool", Transform::identity());
    if let Task::Frame(f) = &mut t {
        f.orientation_weight = -2.0;
    }
    assert_eq!(
        field(wam_ctl(vec![vec![t]], &[]).unwrap_err()),
        "tasks[0][0].orientation_weight"
    );
}

#[test]
fn zero_negative_or_nan_limits_are_errors() {
    for bad in [0.0, -1.0, f64::NAN] {
        let mut v = vec![1.0; 7];
        v[2] = bad;
        let e = wam_ctl(vec![], &[Limit::Velocity(v.clone())]).unwrap_err();
        assert_eq!(e.kind(), "InvalidLimit");
        assert_eq!(field(e), "limits[0].velocity[2]");
        let e = wam_ctl(vec![], &[Limit::position(), Limit::Acceleration(v)]).unwrap_err();
        assert_eq!(field(e), "limits[1].acceleration[2]");
    }
    let e = wam_ctl(vec![], &[Limit::Velocity(vec![1.0; 3])]).unwrap_err();
    assert_eq!(e.kind(), "WrongLength");
    let e = wam_ctl(
        vec![],
        &[Limit::Position {
            beta: 0.0,
            gain: 1.0,
        }],
    )
    .unwrap_err();
    assert_eq!(field(e), "limits[0].beta");
}

#[test]
fn bad_dt_and_nan_configurations_are_errors() {
    let mut ctl = wam_ctl(vec![vec![Task::frame("tool", Transform::identity())]], &[]).unwrap();
    for dt in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        let e = ctl.step(&[0.0; 7], dt).unwrap_err();
        assert_eq!(e.kind(), "ControlParameter");
        assert_eq!(field(e), "dt");
    }
    let mut q = [0.1; 7];
    q[4] = f64::NAN;
    let e = ctl.step(&q, 0.01).unwrap_err();
    assert_eq!((e.kind(), field(e)), ("NonFinite", "q[4]".to_string()));
    let e = ctl.step(&[0.0; 6], 0.01).unwrap_err();
    assert_eq!(e.kind(), "WrongLength");
}

#[test]
fn wrong_targets_are_errors() {
    let tasks = vec![
        vec![Task::frame("tool", Transform::identity())],
        vec![Task::posture(vec![0.0; 7], 1.0)],
    ];
    let mut ctl = wam_ctl(tasks, &[]).unwrap();
    let e = ctl
        .set_target(0, 0, Target::Position(Vector3::zeros()))
        .unwrap_err();
    assert_eq!(e.kind(), "TaskMismatch");
    assert!(field(e).contains("tasks[0][0]"));
    let e = ctl
        .set_target(1, 0, Target::Configuration(vec![0.0; 6]))
        .unwrap_err();
    assert_eq!(field(e), "tasks[1][0].target");
    let e = ctl
        .set_target(1, 0, Target::Configuration(vec![f64::NAN; 7]))
        .unwrap_err();
    assert_eq!(field(e), "tasks[1][0].target[0]");
    let e = ctl
        .set_target(3, 0, Target::Configuration(vec![0.0; 7]))
        .unwrap_err();
    assert_eq!(field(e), "tasks[3][0]");
    let e = ctl
        .step_batch(&[0.0; 14], 0.01, Some(&[vec![]]), None, &mut [0.0; 14])
        .unwrap_err();
    assert_eq!(e.kind(), "WrongLength");
}

#[test]
fn too_many_rows_in_a_level_and_bad_operators_are_errors() {
    // A frame and a position in one level are a weighted stack of 9 rows ...
    let tasks = vec![vec![
        Task::frame("tool", Transform::identity()),
        Task::position("j4", Vector3::zeros()),
    ]];
    assert!(wam_ctl(tasks, &[]).is_ok());
    // ... but a level has at most MAX_LEVEL_ROWS rows.
    let many = smoothik::control::controller::MAX_LEVEL_ROWS / 6 + 1;
    let tasks = vec![vec![Task::frame("tool", Transform::identity()); many]];
    let e = wam_ctl(tasks, &[]).unwrap_err();
    assert_eq!(field(e), "tasks[0]");
    let options = ControlOptions {
        inverse: InverseOperator::Damped { lambda: -1.0 },
        gamma_max: None,
    };
    let e = Controller::new(&robots::wam(), vec![], &[], options).unwrap_err();
    assert_eq!(field(e), "inverse.lambda");
}

#[test]
fn a_start_outside_the_limits_moves_back_without_error() {
    let wam = robots::wam();
    let mut q = wam.middle();
    let v = &wam.variables()[1];
    q[1] = v.upper + 0.5;
    let limits = [Limit::position(), Limit::Velocity(vec![1.0; 7])];
    let tasks = vec![vec![Task::frame(
        "tool",
        smoothik::kinematics::fk(&wam, &wam.middle()).unwrap(),
    )]];
    let mut ctl = wam_ctl(tasks, &limits).unwrap();
    for _ in 0..100 {
        let dq = ctl.step(&q, 0.01).unwrap();
        assert!(dq[1] <= 0.0);
        for (x, d) in q.iter_mut().zip(&dq) {
            *x += d * 0.01;
        }
    }
    assert!(
        q[1] <= v.upper + 1e-12,
        "q[1] = {} still above {}",
        q[1],
        v.upper
    );
}

/// A batch checks every row before it steps any, so that the first bad row
/// is the one named (a NaN in `previous` too, which would switch the
/// acceleration limit off); a cancelled batch of many chunks stops with
/// `Cancelled`, one of one chunk too.
#[test]
fn batch_rows_are_checked_first_and_a_batch_can_be_cancelled() {
    use smoothik::control::StepBatch;
    use smoothik::solve::options::Cancel;
    let wam = robots::wam();
    let ctl = wam_ctl(
        vec![vec![Task::frame("tool", Transform::identity())]],
        &[Limit::Acceleration(vec![1.0; 7])],
    )
    .unwrap();
    let rows = 100;
    let mut qs: Vec<f64> = (0..rows).flat_map(|_| wam.middle()).collect();
    let mut previous = vec![0.0; rows * 7];
    previous[7 * 61 + 3] = f64::NAN;
    qs[7 * 80 + 2] = f64::INFINITY;
    let mut out = vec![0.0; rows * 7];
    let e = ctl
        .step_batch(&qs, 0.01, None, Some(&previous), &mut out)
        .unwrap_err();
    assert_eq!(field(e), "row 61: previous[3]");
    previous[7 * 61 + 3] = 0.0;
    let e = ctl
        .step_batch(&qs, 0.01, None, Some(&previous), &mut out)
        .unwrap_err();
    assert_eq!(field(e), "row 80: q[2]");
    assert!(
        out.iter().all(|&v| v == 0.0),
        "a row was stepped before the check"
    );
    qs[7 * 80 + 2] = 0.0;
    for n in [rows, 3] {
        let batch = StepBatch {
            qs: &qs[..n * 7],
            dt: 0.01,
            targets: None,
            previous: None,
        };
        let e = ctl
            .step_batch_with(&batch, &mut out[..n * 7], &Cancel::new(|| true))
            .unwrap_err();
        assert_eq!(e, Error::Cancelled);
    }
}
