//! The inverse operators a controller level may use (thesis section 5): the
//! thesis's smooth one by default, or any inverse operator of `linalg`.
//!
//! [`OPERATORS`] lists them by name with their parameters (defaults and
//! ranges as [`ParamSpec`]s), so that [`InverseOperator::named`] reads
//! `inverse="dls", params={"lambda": ...}` with the same checks and
//! messages as an IK method's parameters ([`Params::with_overrides`]).

use crate::error::{Error, Result};
use crate::methods::{MethodInfo, ParamSpec, ParamValue, Params};

/// The inverse operator `op` of each Cartesian level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InverseOperator {
    /// The thesis's proposal (default): the continuous inverse (eq. (31)) of
    /// the smoothly filtered Jacobian (`ν`, `σ0` of section 5.4.1), the error
    /// part selectively damped (section 5.4.2).
    Smooth {
        /// Filter shape factor `ν`.
        nu: f64,
        /// Filter floor `σ0` (smallest singular value kept).
        sigma0: f64,
    },
    /// The continuous inverse of the smoothly filtered Jacobian, no selective damping.
    SmoothFilter {
        /// Filter shape factor `ν`.
        nu: f64,
        /// Filter floor `σ0`.
        sigma0: f64,
    },
    /// The continuous inverse of eq. (31) on the unfiltered Jacobian.
    Continuous,
    /// Moore-Penrose pseudoinverse of `J P D` (columns weighted by `1 - h`), times `D`.
    Pinv,
    /// Damped least squares (section 5.3.3) of `J P D`, times `D`.
    Damped {
        /// Damping `λ` \[m\].
        lambda: f64,
    },
    /// Numerical filtering (eq. (18)) of `J P D`, times `D`.
    Filtered {
        /// Threshold `ε` on the smallest singular value.
        epsilon: f64,
        /// Largest damping `λ_max`.
        lambda_max: f64,
    },
}

impl Default for InverseOperator {
    fn default() -> Self {
        InverseOperator::Smooth {
            nu: 10.0,
            sigma0: 0.005,
        }
    }
}

impl InverseOperator {
    /// The operator's name: `smooth`, `smooth_filter`, `continuous`, `pinv`, `dls`, `filtered`.
    pub fn name(&self) -> &'static str {
        match self {
            InverseOperator::Smooth { .. } => "smooth",
            InverseOperator::SmoothFilter { .. } => "smooth_filter",
            InverseOperator::Continuous => "continuous",
            InverseOperator::Pinv => "pinv",
            InverseOperator::Damped { .. } => "dls",
            InverseOperator::Filtered { .. } => "filtered",
        }
    }

    /// Its real parameters with their names (for validation).
    pub fn parameters(&self) -> Vec<(&'static str, f64)> {
        match *self {
            InverseOperator::Smooth { nu, sigma0 }
            | InverseOperator::SmoothFilter { nu, sigma0 } => {
                vec![("nu", nu), ("sigma0", sigma0)]
            }
            InverseOperator::Damped { lambda } => vec![("lambda", lambda)],
            InverseOperator::Filtered {
                epsilon,
                lambda_max,
            } => vec![("epsilon", epsilon), ("lambda_max", lambda_max)],
            InverseOperator::Continuous | InverseOperator::Pinv => vec![],
        }
    }
}

/// Shape factor `ν` of the smooth filter (section 5.4.1).
const NU: ParamSpec = ParamSpec::real(
    "nu",
    10.0,
    0.0,
    true,
    f64::MAX,
    "shape factor ν of the smooth filter (thesis: 10)",
);
/// Floor `σ0` of the smooth filter (section 5.4.1).
const SIGMA0: ParamSpec = ParamSpec::real(
    "sigma0",
    0.005,
    0.0,
    true,
    f64::MAX,
    "smallest filtered singular value σ0 (thesis: 0.005)",
);

/// An operator's entry: its name, what it is and its parameters.
const fn operator(
    id: &'static str,
    description: &'static str,
    section: &'static str,
    params: &'static [ParamSpec],
) -> MethodInfo {
    MethodInfo {
        id,
        description,
        handles_limits: true,
        iterative: false,
        section,
        params,
    }
}

/// Every inverse operator by name, in the order of [`InverseOperator`]'s
/// variants, with its parameters and the controller's defaults.
pub static OPERATORS: [MethodInfo; 6] = [
    operator(
        "smooth",
        "continuous inverse of the smoothly filtered Jacobian, selectively damped",
        "5.4.1, 5.4.2, eqs. (31), (37)-(38)",
        &[NU, SIGMA0],
    ),
    operator(
        "smooth_filter",
        "continuous inverse of the smoothly filtered Jacobian",
        "5.4.1, eq. (31)",
        &[NU, SIGMA0],
    ),
    operator(
        "continuous",
        "continuous inverse of eq. (31)",
        "5.3.9, eq. (31)",
        &[],
    ),
    operator("pinv", "Moore-Penrose pseudoinverse", "5.3.1", &[]),
    operator(
        "dls",
        "damped least squares",
        "5.3.3",
        &[ParamSpec::real(
            "lambda",
            0.01,
            0.0,
            true,
            f64::MAX,
            "damping λ [m]",
        )],
    ),
    operator(
        "filtered",
        "numerical filtering, eq. (18)",
        "5.3.3, eq. (18)",
        &[
            ParamSpec::real("epsilon", 0.01, 0.0, true, f64::MAX, "threshold ε on σ_min"),
            ParamSpec::real(
                "lambda_max",
                0.05,
                0.0,
                true,
                f64::MAX,
                "largest damping λ_max",
            ),
        ],
    ),
];

impl InverseOperator {
    /// The operator called `name` (one of [`OPERATORS`]) with its defaults
    /// and `overrides` by parameter name. Errors: [`Error::UnknownMethod`]
    /// (listing the operators), [`Error::UnknownParameter`] (listing the
    /// operator's parameters), [`Error::ParameterOutOfRange`] (a value that is
    /// not finite and `> 0`).
    pub fn named(name: &str, overrides: &[(String, ParamValue)]) -> Result<InverseOperator> {
        let info = operator_info(name)?;
        let p = Params::with_overrides(info, overrides)?;
        let get = |key: &str| p.get(key).expect("the operator's own parameter");
        Ok(match name {
            "smooth" => InverseOperator::Smooth {
                nu: get("nu"),
                sigma0: get("sigma0"),
            },
            "smooth_filter" => InverseOperator::SmoothFilter {
                nu: get("nu"),
                sigma0: get("sigma0"),
            },
            "continuous" => InverseOperator::Continuous,
            "pinv" => InverseOperator::Pinv,
            "dls" => InverseOperator::Damped {
                lambda: get("lambda"),
            },
            _ => InverseOperator::Filtered {
                epsilon: get("epsilon"),
                lambda_max: get("lambda_max"),
            },
        })
    }

    /// Every operator with its default parameters, in [`OPERATORS`]' order.
    pub fn every() -> impl Iterator<Item = InverseOperator> {
        OPERATORS
            .iter()
            .map(|o| InverseOperator::named(o.id, &[]).expect("a listed operator"))
    }
}

/// The entry of operator `name`, or [`Error::UnknownMethod`] listing them.
pub fn operator_info(name: &str) -> Result<&'static MethodInfo> {
    OPERATORS
        .iter()
        .find(|o| o.id == name)
        .ok_or_else(|| Error::UnknownMethod {
            name: name.to_string(),
            valid: OPERATORS.iter().map(|o| o.id.to_string()).collect(),
        })
}

/// Singular values of a projected level matrix `J P` below this are
/// rounding noise (`J P` of a rank-deficient product keeps entries of size
/// `eps |J|`, whatever its own largest singular value): `10³ eps |J|_F (m + n)`.
pub(super) fn noise_floor(frobenius: f64, m: usize, n: usize) -> f64 {
    1e3 * f64::EPSILON * frobenius * (m + n) as f64
}

/// The damped least-squares gain `σ / (σ² + λ²)` (0 for the zero operator).
pub(super) fn damped_gain(x: f64, lambda: f64) -> f64 {
    let d = x * x + lambda * lambda;
    if d > 0.0 {
        x / d
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_operator_is_named_by_its_own_name_with_the_defaults() {
        let all: Vec<InverseOperator> = InverseOperator::every().collect();
        assert_eq!(all.len(), OPERATORS.len());
        assert_eq!(all[0], InverseOperator::default());
        for (op, info) in all.iter().zip(&OPERATORS) {
            assert_eq!(op.name(), info.id);
            let names: Vec<&str> = op.parameters().iter().map(|(n, _)| *n).collect();
            let listed: Vec<&str> = info.params.iter().map(|p| p.name).collect();
            assert_eq!(names, listed, "{}", info.id);
        }
        let dls = InverseOperator::named("dls", &[("lambda".into(), 0.5.into())]).unwrap();
        assert_eq!(dls, InverseOperator::Damped { lambda: 0.5 });
    }

    #[test]
    fn unknown_names_and_parameters_list_the_valid_ones() {
        let e = InverseOperator::named("bogus", &[]).unwrap_err();
        assert!(matches!(e, Error::UnknownMethod { .. }), "{e}");
        assert!(e.to_string().contains("smooth_filter"), "{e}");
        let e = InverseOperator::named("smooth", &[("bogus".into(), 1.0.into())]).unwrap_err();
        assert!(matches!(e, Error::UnknownParameter { .. }), "{e}");
        assert!(e.to_string().contains("nu, sigma0"), "{e}");
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = InverseOperator::named("dls", &[("lambda".into(), bad.into())]).unwrap_err();
            assert!(matches!(e, Error::ParameterOutOfRange { .. }), "{bad}: {e}");
        }
    }
}
