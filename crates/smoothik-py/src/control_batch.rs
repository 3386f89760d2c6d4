//! `Controller.step_batch`'s per-row targets, read from arrays.

use pyo3::prelude::*;
use smoothik::control::{Controller, Target, Task};
use smoothik::Error;

use crate::control::position_length;
use crate::convert::ArrayLike;
use crate::errors::IntoPyResult;

/// The own target of a targeted task (for a `None` in `targets`).
fn own_target(task: &Task, what: &str) -> PyResult<Target> {
    Ok(match task {
        Task::Frame(f) => Target::Pose(f.target),
        Task::Position(p) => Target::Position(p.target),
        Task::Posture { target, .. } => Target::Configuration(target.clone()),
        other => {
            let reason = format!("{what}: a {} task has no target", other.name());
            return Err(Error::TaskMismatch { reason }).py();
        }
    })
}

/// One row's target for `task` from the numbers `vals` of row `r` of
/// `targets[k]` (named `what`, of shape `shape`).
fn row_target(
    task: &Task,
    vals: Vec<f64>,
    (what, r, rows, shape): (&str, usize, usize, &[usize]),
    dof: usize,
) -> PyResult<Target> {
    let wrong = |expected: String| {
        Err(Error::WrongShape {
            what: what.to_string(),
            expected,
            got: format!("{shape:?}"),
        })
        .py()
    };
    match task {
        Task::Frame(_) => {
            if shape.len() != 3 || shape[1..] != [4, 4] {
                return wrong(format!("({rows}, 4, 4)"));
            }
            let m = nalgebra::Matrix4::from_row_slice(&vals);
            let pose = smoothik::model::transform_from_matrix(&format!("{what}[{r}]"), &m).py()?;
            Ok(Target::Pose(pose))
        }
        Task::Position(p) => {
            if shape.len() != 2 {
                return wrong(format!("({rows}, {})", p.space.dim()));
            }
            position_length(p.space, vals.len(), what)?;
            smoothik::error::check_finite(&format!("{what}[{r}]"), &vals).py()?;
            let z = vals.get(2).copied().unwrap_or(0.0);
            Ok(Target::Position(nalgebra::Vector3::new(
                vals[0], vals[1], z,
            )))
        }
        Task::Posture { .. } if shape.len() == 2 && vals.len() == dof => {
            Ok(Target::Configuration(vals))
        }
        _ => wrong(format!("({rows}, {dof})")),
    }
}

/// Per-row targets of `ctl` from `arrays` (one per targeted task, in level
/// order; `None` keeps the task's own target), each with `rows` rows.
pub fn targets(
    ctl: &Controller,
    arrays: &[Option<ArrayLike<'_>>],
    rows: usize,
) -> PyResult<Vec<Vec<Target>>> {
    let tasks: Vec<&Task> = ctl
        .tasks()
        .flat_map(|l| l.iter())
        .filter(|t| t.has_target())
        .collect();
    if arrays.len() != tasks.len() {
        return Err(Error::WrongLength {
            what: "targets".into(),
            expected: tasks.len(),
            got: arrays.len(),
        })
        .py();
    }
    let n = ctl.model().dof();
    let mut out: Vec<Vec<Target>> = (0..rows)
        .map(|_| Vec::with_capacity(arrays.len()))
        .collect();
    for (k, (a, task)) in arrays.iter().zip(tasks).enumerate() {
        let what = format!("targets[{k}]");
        let Some(a) = a else {
            let own = own_target(task, &what)?;
            out.iter_mut().for_each(|row| row.push(own.clone()));
            continue;
        };
        let shape = a.shape().to_vec();
        if shape.first() != Some(&rows) {
            return Err(Error::WrongShape {
                what,
                expected: format!("({rows}, ...)"),
                got: format!("{shape:?}"),
            })
            .py();
        }
        let view = a.as_array();
        for (r, row) in view.outer_iter().enumerate() {
            let vals: Vec<f64> = row.iter().copied().collect();
            out[r].push(row_target(task, vals, (&what, r, rows, &shape), n)?);
        }
    }
    Ok(out)
}
