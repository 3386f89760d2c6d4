//! Bindings of the scalar pieces of the inverse operators and the activation
//! function (thesis sections 5.3.3, 5.3.9 and 5.4.1), for the benchmark's
//! figures (Figures 30 and 34-36): the same definitions the solvers use.

use numpy::PyArray1;
use pyo3::prelude::*;
use smoothik::linalg::{self, Gains, Svd, TaskMatrix, MAX_DOF, MAX_TASK};
use smoothik::methods::{base, dls, filtered};
use smoothik::Error;

use crate::convert::{self, ArrayLike};
use crate::errors::IntoPyResult;

/// The smooth eigenvalue filter `h_{ν,σ0}(σ)` of section 5.4.1 (Figure 34).
/// `nu` and `sigma0` are checked as the solvers check them; `sigma` must be
/// finite and `>= 0`.
#[pyfunction]
#[pyo3(signature = (sigma, nu = base::NU.default, sigma0 = base::SIGMA0.default))]
fn smooth_filter(sigma: f64, nu: f64, sigma0: f64) -> PyResult<f64> {
    if !(sigma.is_finite() && sigma >= 0.0) {
        return Err(Error::ParameterOutOfRange {
            name: "sigma".into(),
            value: sigma,
            reason: "a singular value is finite and >= 0".into(),
        })
        .py();
    }
    base::NU.check(nu).py()?;
    base::SIGMA0.check(sigma0).py()?;
    Ok(linalg::smooth_filter(sigma, nu, sigma0))
}

/// The activation `h` of the joint-limit task at `q` in `[lower, upper]`,
/// eq. (28) (Figure 30): 0 mid-range, 1 on and beyond the limits.
/// `beta` is checked as the solvers check it; `q`, `lower` and `upper` must
/// be finite with `lower < upper`.
#[pyfunction]
#[pyo3(signature = (q, lower, upper, beta = base::BETA.default))]
fn activation(q: f64, lower: f64, upper: f64, beta: f64) -> PyResult<f64> {
    smoothik::error::check_finite("(q, lower, upper)", &[q, lower, upper]).py()?;
    if lower >= upper {
        return Err(Error::JointLimitsInverted {
            joint: "activation".into(),
            lower,
            upper,
        })
        .py();
    }
    base::BETA.check(beta).py()?;
    Ok(base::activation(q, lower, upper, beta))
}

/// The largest magnitude of a Jacobian entry accepted by `operator_gains`:
/// beyond it a squared singular value would overflow (and read as 0).
pub const MAX_JACOBIAN_ENTRY: f64 = 1e150;

/// The `m x n` task Jacobian (`m <= 6`, `n <= 16`) as a core matrix.
fn task_matrix(jacobian: &ArrayLike<'_>) -> PyResult<TaskMatrix> {
    let shape = jacobian.shape().to_vec();
    if shape.len() != 2
        || shape[0] == 0
        || shape[0] > MAX_TASK
        || shape[1] == 0
        || shape[1] > MAX_DOF
    {
        return Err(Error::WrongShape {
            what: "jacobian".into(),
            expected: format!("(m, n) with 1 <= m <= {MAX_TASK}, 1 <= n <= {MAX_DOF}"),
            got: format!("{shape:?}"),
        })
        .py();
    }
    let rows = convert::table("jacobian", jacobian, shape[1])?;
    for (r, row) in rows.iter().enumerate() {
        smoothik::error::check_finite(&format!("jacobian[{r}]"), row).py()?;
        if let Some(v) = row.iter().find(|v| v.abs() > MAX_JACOBIAN_ENTRY) {
            return Err(Error::ParameterOutOfRange {
                name: "jacobian".into(),
                value: *v,
                reason: format!(
                    "entries must be at most {} in magnitude (squared singular values overflow)",
                    smoothik::error::compact(MAX_JACOBIAN_ENTRY)
                ),
            })
            .py();
        }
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
/// The operator's parameters are checked as the solvers check them
/// (`ParameterOutOfRangeError`); entries above [`MAX_JACOBIAN_ENTRY`] are
/// rejected rather than overflowing.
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
    match operator {
        "dls" => {
            dls::LAMBDA.check(lam).py()?;
        }
        "filtered" => {
            filtered::EPSILON.check(epsilon).py()?;
            filtered::LAMBDA_MAX.check(lambda_max).py()?;
        }
        "smooth_filter" => {
            base::NU.check(nu).py()?;
            base::SIGMA0.check(sigma0).py()?;
        }
        _ => {}
    }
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
