//! Criterion benchmarks of the controller: one `step_into` on the WAM, the
//! iiwa and the Panda (7 DOF) with a frame task, a posture task and position
//! and velocity limits (target: under 10 µs per step), with the default
//! smooth operator and with `dls`; the same tasks as one weighted level
//! (`stacked`: 13 rows); the WAM with an acceleration limit too (`accel`:
//! the braking-distance bounds of every joint, from a moving previous
//! command); and `step_batch` of 256 robots (throughput on the machine's
//! cores, the calling thread working too).
//!
//! Bench ids: `control_step/<robot>/<operator>`, `control_step/<robot>/stacked`,
//! `control_step/wam/accel`, `control_batch/wam/256`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use smoothik::control::{
    ControlOptions, ControlWorkspace, Controller, InverseOperator, Limit, Task,
};
use smoothik::kinematics::fk;
use smoothik::model::{robots, Model};

fn controller(model: &Model, q: &[f64], op: InverseOperator) -> Controller {
    let goal: Vec<f64> = q.iter().map(|x| x + 0.1).collect();
    let tasks = vec![
        vec![Task::frame("tool", fk(model, &goal).unwrap())],
        vec![Task::posture(q.to_vec(), 1.0)],
    ];
    let limits = [Limit::position(), Limit::Velocity(vec![2.0; model.dof()])];
    let options = ControlOptions {
        inverse: op,
        gamma_max: None,
    };
    Controller::new(model, tasks, &limits, options).unwrap()
}

/// A start inside the limits (the Panda's elbow range is negative).
fn start(model: &Model) -> [f64; 7] {
    if model.name() == "panda" {
        [0.2, 0.5, -0.3, -1.4, 0.1, 1.4, -0.2]
    } else {
        [0.2, 0.5, -0.3, 1.4, 0.1, 0.4, -0.2]
    }
}

fn bench_step(c: &mut Criterion) {
    for model in [robots::wam(), robots::iiwa14(), robots::panda()] {
        let q = start(&model);
        for op in [
            InverseOperator::default(),
            InverseOperator::Damped { lambda: 0.01 },
        ] {
            let ctl = controller(&model, &q, op);
            let mut ws = ControlWorkspace::new(&model);
            let mut out = vec![0.0; 7];
            c.bench_function(
                &format!("control_step/{}/{}", model.name(), op.name()),
                |b| {
                    b.iter(|| {
                        ws.reset();
                        ctl.step_into(&mut ws, black_box(&q), 0.001, None, &mut out)
                            .unwrap();
                        black_box(&out);
                    })
                },
            );
        }
        let goal: Vec<f64> = q.iter().map(|x| x + 0.1).collect();
        let level = vec![
            Task::frame("tool", fk(&model, &goal).unwrap()),
            Task::Posture {
                target: q.to_vec(),
                gain: 1.0,
                weight: 0.01,
            },
        ];
        let limits = [Limit::position(), Limit::Velocity(vec![2.0; 7])];
        let ctl = Controller::new(&model, vec![level], &limits, Default::default()).unwrap();
        let mut ws = ctl.new_workspace();
        let mut out = vec![0.0; 7];
        c.bench_function(&format!("control_step/{}/stacked", model.name()), |b| {
            b.iter(|| {
                ws.reset();
                ctl.step_into(&mut ws, black_box(&q), 0.001, None, &mut out)
                    .unwrap();
                black_box(&out);
            })
        });
    }
}

fn bench_acceleration(c: &mut Criterion) {
    let model = robots::wam();
    let q = start(&model);
    let goal: Vec<f64> = q.iter().map(|x| x + 0.1).collect();
    let tasks = vec![
        vec![Task::frame("tool", fk(&model, &goal).unwrap())],
        vec![Task::posture(q.to_vec(), 1.0)],
    ];
    let limits = [
        Limit::position(),
        Limit::Velocity(vec![2.0; 7]),
        Limit::Acceleration(vec![5.0; 7]),
    ];
    let ctl = Controller::new(&model, tasks, &limits, Default::default()).unwrap();
    let mut ws = ctl.new_workspace();
    let moving = [0.3, -0.2, 0.1, 0.4, -0.3, 0.2, 0.1];
    let mut out = vec![0.0; 7];
    c.bench_function("control_step/wam/accel", |b| {
        b.iter(|| {
            ws.set_previous(&moving).unwrap();
            ctl.step_into(&mut ws, black_box(&q), 0.001, None, &mut out)
                .unwrap();
            black_box(&out);
        })
    });
}

fn bench_batch(c: &mut Criterion) {
    let model = robots::wam();
    let q0 = [0.2, 0.5, -0.3, 1.4, 0.1, 0.4, -0.2];
    let ctl = controller(&model, &q0, InverseOperator::default());
    let rows = 256;
    let qs: Vec<f64> = (0..rows * 7)
        .map(|i| q0[i % 7] + 0.001 * (i / 7) as f64)
        .collect();
    let mut out = vec![0.0; qs.len()];
    let mut group = c.benchmark_group("control_batch");
    group.throughput(Throughput::Elements(rows as u64));
    group.bench_function("wam/256", |b| {
        b.iter(|| {
            ctl.step_batch(black_box(&qs), 0.001, None, None, &mut out)
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench_step, bench_acceleration, bench_batch);
criterion_main!(benches);
