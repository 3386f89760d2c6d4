//! Bindings of the scalar pieces of the inverse operators and the activation
//! function (thesis sections 5.3.3, 5.3.9 and 5.4.1), for the benchmark's
//! figures (Figures 30 and 34-36): the same definitions the solvers use.

use numpy::{PyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use smoothik::linalg::{self, Gains, Svd, TaskMatrix, MAX_DOF, MAX_TASK};
use smoothik::methods::{base, dls, filtered};
use smoothik::Error;

use crate::convert::{self, ArrayLike};
use crate::errors::IntoPyResult;

/// The smooth eigenvalue filter `h_{ν,σ0}(σ)` of section 5.4.1 (Figure 34).
#[pyfunction]
#[pyo3(signature = (sigma, nu = base::NU.default, sigma0 = base::SIGMA0.default))]
fn smooth_filter(sigma: f64, nu: f64, sigma0: f64) -> f64 {
    linalg::smooth_filter(sigma, nu, sigma0)
}

/// The activation `h` of the joint-limit task at `q` in `[lower, upper]`,
/// eq. (28) (Figure 30): 0 mid-range, 1 on and beyond the limits.
#[pyfunction]
#[pyo3(signature = (q, lower, upper, beta = base::BETA.default))]
fn activation(q: f64, lower: f64, upper: f64, beta: f64) -> f64 {
    base::activation(q, lower, upper, beta)
}

/// The `m x n` task Jacobian (`m <= 6`, `n <= 16`) as a core matrix.
fn task_matrix(jacobian: &ArrayLike<'_>) -> PyResult<TaskMatrix> {
    let shape = jacobian.shape().to_vec();
    if shape.len() != 2 || shape[0] == 0 || shape[0] > MAX_TASK || shape[1] > MAX_DOF {
        return Err(Error::WrongShape {
            what: "jacobian".into(),
            expected: format!("(m, n) with 1 <= m <= {MAX_TASK}, n <= {MAX_DOF}"),
            got: format!("{shape:?}"),
        })
        .py();
    }
    let rows = convert::table("jacobian", jacobian, shape[1])?;
    for row in &rows {
        smoothik::error::check_finite("jacobian", row).py()?;
    }
    let refs: Vec<&[f64]> = rows.iter().map(Vec::as_slice).collect();
    Ok(TaskMatrix::from_rows(&refs))
}

/// Singular values, gains (both `(m,)`) and the condition number.
type OperatorSpectrum<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, f64);

/// Singular values `σ_i` of `jacobian` (descending), the gains `g_i` of the
/// chosen inverse operator `K = Σ g_i v_i u_i^T` and its condition number:
/// `pinv` (1/σ), `dls` (σ/(σ² + λ²)), `filtered` (eq. (18) on the smallest,
/// with `epsilon`, `lambda_max`) or `smooth_filter` (1/h(σ), with `nu`, `sigma0`).
#[pyfunction]
#[pyo3(signature = (
    jacobian,
    operator,
    lam = dls::LAMBDA.default,
    epsilon = filtered::EPSILON.default,
    lambda_max = filtered::LAMBDA_MAX.default,
    nu = base::NU.default,
    sigma0 = base::SIGMA0.default,
))]
#[allow(clippy::too_many_arguments)]
fn operator_gains<'py>(
    py: Python<'py>,
    jacobian: ArrayLike<'py>,
    operator: &str,
    lam: f64,
    epsilon: f64,
    lambda_max: f64,
    nu: f64,
    sigma0: f64,
) -> PyResult<OperatorSpectrum<'py>> {
    let a = task_matrix(&jacobian)?;
    let mut svd = Svd::new();
    svd.compute(&a);
    let gains: Gains = match operator {
        "pinv" => linalg::pseudoinverse_gains(&svd),
        "dls" => linalg::damped_gains(&svd, lam),
        "filtered" => linalg::filtered_gains(&svd, epsilon, lambda_max),
        "smooth_filter" => linalg::smooth_filter_gains(&svd, nu, sigma0),
        other => {
            return Err(Error::UnknownMethod {
                name: other.into(),
                valid: ["pinv", "dls", "filtered", "smooth_filter"]
                    .map(String::from)
                    .to_vec(),
            })
            .py()
        }
    };
    let condition = gains.condition(&svd);
    Ok((
        convert::array1(py, svd.singular_values()),
        convert::array1(py, gains.as_slice()),
        condition,
    ))
}

/// Registers the functions of this file in the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(smooth_filter, m)?)?;
    m.add_function(wrap_pyfunction!(activation, m)?)?;
    m.add_function(wrap_pyfunction!(operator_gains, m)?)?;
    Ok(())
}
