//! Helpers shared by the integration tests.
#![allow(dead_code)]

use nalgebra::DMatrix;
use proptest::prelude::*;
use smoothik::linalg::{InverseMatrix, TaskMatrix};
use smoothik::Model;

/// A strategy for configurations within the limits of `model` (unbounded
/// variables are drawn from `[-pi, pi]`).
pub fn config_within_limits(model: &Model) -> impl Strategy<Value = Vec<f64>> {
    let ranges: Vec<_> = model
        .variables()
        .iter()
        .map(|v| {
            if v.is_bounded() {
                v.lower..v.upper
            } else {
                -std::f64::consts::PI..std::f64::consts::PI
            }
        })
        .collect();
    ranges
}

/// A configuration from `u` (entries in [-1, 1]): `reach` times half of
/// each range from its middle (outside the range where `|reach u| > 1`);
/// an unbounded variable gets `3 u` \[rad or m\].
pub fn place(model: &Model, u: &[f64], reach: f64) -> Vec<f64> {
    model
        .variables()
        .iter()
        .zip(u)
        .map(|(v, &x)| {
            if v.is_bounded() {
                v.middle() + 0.5 * reach * x * (v.upper - v.lower)
            } else {
                3.0 * x
            }
        })
        .collect()
}

/// A strategy for a built-in robot together with a configuration within its limits.
pub fn robot_and_config() -> impl Strategy<Value = (Model, Vec<f64>)> {
    let robots = smoothik::model::robots::all();
    (0..robots.len()).prop_flat_map(move |i| {
        let model = robots[i].clone();
        let m2 = model.clone();
        config_within_limits(&model).prop_map(move |q| (m2.clone(), q))
    })
}

/// An `m x n` task matrix from `values` in row-major order.
pub fn task_matrix(m: usize, n: usize, values: &[f64]) -> TaskMatrix {
    let mut a = TaskMatrix::zeros(m, n);
    for i in 0..m {
        for j in 0..n {
            a[(i, j)] = values[i * n + j];
        }
    }
    a
}

/// A task matrix as a nalgebra matrix.
pub fn dense_task(a: &TaskMatrix) -> DMatrix<f64> {
    DMatrix::from_fn(a.rows(), a.cols(), |i, j| a[(i, j)])
}

/// An inverse matrix as a nalgebra matrix.
pub fn dense_inv(a: &InverseMatrix) -> DMatrix<f64> {
    DMatrix::from_fn(a.rows(), a.cols(), |i, j| a[(i, j)])
}
