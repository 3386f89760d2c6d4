//! Method parameters: what each method accepts ([`ParamSpec`]), the values
//! of one configuration ([`Params`]) and per-call overrides by name
//! ([`ParamValue`]).

use std::fmt;

use super::MethodInfo;
use crate::error::{compact, Error, Result};

/// The most parameters any method has.
pub const MAX_PARAMS: usize = 8;

/// One parameter of a method: name, documented default and valid range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// The name users type, e.g. `alpha`.
    pub name: &'static str,
    /// Default value (for a choice: the index into `choices`).
    pub default: f64,
    /// Lower bound of the valid range.
    pub min: f64,
    /// Whether `min` itself is excluded.
    pub min_exclusive: bool,
    /// Upper bound of the valid range (inclusive).
    pub max: f64,
    /// Non-empty for a choice parameter: the option names, set by name.
    pub choices: &'static [&'static str],
    /// Whether only whole numbers are valid (a count or a seed).
    pub integer: bool,
    /// One line: meaning, unit, where the default comes from.
    pub doc: &'static str,
}

impl ParamSpec {
    /// A real parameter valid in `(min, max]` (`min_exclusive`) or `[min, max]`.
    pub const fn real(
        name: &'static str,
        default: f64,
        min: f64,
        min_exclusive: bool,
        max: f64,
        doc: &'static str,
    ) -> ParamSpec {
        ParamSpec {
            name,
            default,
            min,
            min_exclusive,
            max,
            choices: &[],
            integer: false,
            doc,
        }
    }

    /// The same parameter, valid only for whole numbers (a count or a seed).
    pub const fn integer(self) -> ParamSpec {
        ParamSpec {
            integer: true,
            ..self
        }
    }

    /// A choice parameter among named options; `default` indexes `choices`.
    pub const fn choice(
        name: &'static str,
        default: usize,
        choices: &'static [&'static str],
        doc: &'static str,
    ) -> ParamSpec {
        ParamSpec {
            name,
            default: default as f64,
            min: 0.0,
            min_exclusive: false,
            max: (choices.len() - 1) as f64,
            choices,
            integer: true,
            doc,
        }
    }

    /// Whether this is a choice parameter.
    pub fn is_choice(&self) -> bool {
        !self.choices.is_empty()
    }

    /// The valid range in words, for error messages.
    pub fn range_text(&self) -> String {
        if self.is_choice() {
            let names: Vec<String> = self.choices.iter().map(|c| format!("{c:?}")).collect();
            return format!("must be one of {}", names.join(", "));
        }
        let open = if self.min_exclusive { "(" } else { "[" };
        let (min, max) = (compact(self.min), compact(self.max));
        let kind = if self.integer {
            "an integer"
        } else {
            "finite and"
        };
        format!("must be {kind} in {open}{min}, {max}]")
    }

    /// `value` if it lies in the valid range (and is whole for an integer or
    /// choice parameter), else [`Error::ParameterOutOfRange`] naming the parameter.
    pub fn check(&self, value: f64) -> Result<f64> {
        let above = if self.min_exclusive {
            value > self.min
        } else {
            value >= self.min
        };
        let integral = !self.integer || value.fract() == 0.0;
        if value.is_finite() && above && value <= self.max && integral {
            Ok(value)
        } else {
            Err(Error::ParameterOutOfRange {
                name: self.name.to_string(),
                value,
                reason: self.range_text(),
            })
        }
    }
}

/// A parameter value given by a caller: a number, or an option name for a
/// choice parameter (e.g. `secondary = "joint_centring"`).
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// A real value (or a choice's index).
    Number(f64),
    /// The name of one option of a choice parameter.
    Choice(String),
}

impl From<f64> for ParamValue {
    fn from(v: f64) -> Self {
        ParamValue::Number(v)
    }
}

impl From<&str> for ParamValue {
    fn from(v: &str) -> Self {
        ParamValue::Choice(v.to_string())
    }
}

/// The parameter values of one method configuration (defaults unless set).
#[derive(Clone, Copy, PartialEq)]
pub struct Params {
    info: &'static MethodInfo,
    values: [f64; MAX_PARAMS],
}

impl fmt::Debug for Params {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut map = f.debug_map();
        for spec in self.info.params {
            map.entry(&spec.name, &self.display(spec.name));
        }
        map.finish()
    }
}

impl Params {
    /// The defaults of `info`'s parameters.
    pub fn defaults(info: &'static MethodInfo) -> Params {
        let mut values = [0.0; MAX_PARAMS];
        for (v, spec) in values.iter_mut().zip(info.params) {
            *v = spec.default;
        }
        Params { info, values }
    }

    /// The defaults with `overrides` applied in order.
    pub fn with_overrides(
        info: &'static MethodInfo,
        overrides: &[(String, ParamValue)],
    ) -> Result<Params> {
        let mut p = Params::defaults(info);
        for (name, value) in overrides {
            p.set_value(name, value)?;
        }
        Ok(p)
    }

    /// The method these parameters belong to.
    pub fn method(&self) -> &'static MethodInfo {
        self.info
    }

    /// The index of parameter `name`, or `None` (without building an error).
    fn position(&self, name: &str) -> Option<usize> {
        self.info.params.iter().position(|s| s.name == name)
    }

    fn index(&self, name: &str) -> Result<usize> {
        self.position(name).ok_or_else(|| Error::UnknownParameter {
            method: self.info.id.to_string(),
            name: name.to_string(),
            valid: self
                .info
                .params
                .iter()
                .map(|s| s.name.to_string())
                .collect(),
        })
    }

    /// Sets one parameter. Errors: [`Error::UnknownParameter`] (lists the
    /// method's parameters), [`Error::ParameterOutOfRange`] (a value outside
    /// the range, NaN, or an unknown option name, reported with value NaN).
    pub fn set(&mut self, name: &str, value: impl Into<ParamValue>) -> Result<()> {
        self.set_value(name, &value.into())
    }

    /// [`Params::set`] from a borrowed value.
    fn set_value(&mut self, name: &str, value: &ParamValue) -> Result<()> {
        let i = self.index(name)?;
        let spec = &self.info.params[i];
        let number = match value {
            ParamValue::Number(v) => *v,
            ParamValue::Choice(option) => match spec.choices.iter().position(|c| *c == option) {
                Some(k) => k as f64,
                None => {
                    return Err(Error::ParameterOutOfRange {
                        name: spec.name.to_string(),
                        value: f64::NAN,
                        reason: format!("{}, got {option:?}", spec.range_text()),
                    })
                }
            },
        };
        self.values[i] = spec.check(number)?;
        Ok(())
    }

    /// The value of a parameter (a choice's index as a number), or `None`.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.position(name).map(|i| self.values[i])
    }

    /// The option name of a choice parameter, or `None`.
    pub fn choice(&self, name: &str) -> Option<&'static str> {
        let i = self.position(name)?;
        let spec = &self.info.params[i];
        spec.choices.get(self.values[i] as usize).copied()
    }

    /// A parameter as text: the number, or the option name of a choice.
    pub fn display(&self, name: &str) -> String {
        match (self.choice(name), self.get(name)) {
            (Some(c), _) => c.to_string(),
            (None, Some(v)) => v.to_string(),
            (None, None) => String::new(),
        }
    }

    /// Every `(name, value)` pair, in the method's order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        self.info
            .params
            .iter()
            .zip(self.values)
            .map(|(s, v)| (s.name, v))
    }

    /// The value of a parameter the method is known to have (internal use by
    /// the method constructors; a missing name is a bug in the registry).
    pub(crate) fn value(&self, name: &str) -> f64 {
        self.get(name)
            .unwrap_or_else(|| panic!("method {} has no parameter {name}", self.info.id))
    }
}
