//! Per-variable speed limits of a [`Model`] (URDF `<limit velocity>`, or a
//! built-in robot's published values): data, not used by FK or IK; the
//! controller reads them for [`crate::control::Limit::ModelVelocity`].

use super::Model;
use crate::error::{Error, Result};

impl Model {
    /// The largest speed of every variable \[rad/s or m/s\], `dof` entries
    /// with `inf` where a variable has none; `None` when no variable has one.
    pub fn velocity_limits(&self) -> Option<Vec<f64>> {
        self.variables
            .iter()
            .any(|v| v.velocity.is_some())
            .then(|| {
                self.variables
                    .iter()
                    .map(|v| v.velocity.unwrap_or(f64::INFINITY))
                    .collect()
            })
    }

    /// A copy of the model whose variables have the speed limits `limits`
    /// (`dof` entries, \[rad/s or m/s\], `None` for none). Errors:
    /// [`Error::WrongLength`], and [`Error::InvalidLimit`] naming
    /// `velocity_limits[i]` for a value that is not finite and `> 0`.
    pub fn with_velocity_limits(&self, limits: &[Option<f64>]) -> Result<Model> {
        if limits.len() != self.dof() {
            return Err(Error::WrongLength {
                what: "velocity_limits".into(),
                expected: self.dof(),
                got: limits.len(),
            });
        }
        for (i, v) in limits.iter().enumerate() {
            if let Some(v) = *v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(Error::InvalidLimit {
                        field: format!("velocity_limits[{i}]"),
                        value: v,
                        reason: "must be finite and > 0 [rad/s or m/s] (None for none)".into(),
                    });
                }
            }
        }
        let mut model = self.clone();
        for (var, &v) in model.variables.iter_mut().zip(limits) {
            var.velocity = v;
        }
        Ok(model.renewed())
    }
}
