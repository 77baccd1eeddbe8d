//! Errors of model construction and validation.

use std::fmt;

/// A model value that cannot describe a physical manipulator.
///
/// `path` names the offending value with the keys of the model-file format
/// (`link[2].section.h`, `link[3].motion.t1`, `cycle.steps`); links are numbered
/// from 1, as in the DH table. Front ends map the path back to a place in the
/// file; a Rust caller can match on it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{path}: {reason}")]
pub struct ModelError {
    /// Key path of the offending value, e.g. `link[2].section.h`.
    pub path: String,
    /// Why the value is rejected, in words a designer understands.
    pub reason: String,
}

impl ModelError {
    /// An error at `path` with the given reason.
    pub fn new(path: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            reason: reason.into(),
        }
    }

    /// Prefixes the path with the key of the enclosing table, so that a
    /// component's relative error (`h`) becomes a full one (`link[2].section.h`).
    #[must_use]
    pub fn within(mut self, prefix: &str) -> Self {
        if self.path.is_empty() {
            self.path = prefix.to_owned();
        } else if self.path.starts_with('[') {
            self.path = format!("{prefix}{}", self.path);
        } else {
            self.path = format!("{prefix}.{}", self.path);
        }
        self
    }
}

/// Checks that `value` is finite, naming `key` and the unit if not.
pub(crate) fn finite(key: &str, value: f64, unit: &str) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::new(
            key,
            format!("must be a finite number{}, got {value}", unit_suffix(unit)),
        ))
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(key: &str, value: f64, unit: &str) -> Result<f64, ModelError> {
    finite(key, value, unit)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::new(
            key,
            format!(
                "must be positive{}, got {}",
                unit_suffix(unit),
                Quantity(value, unit)
            ),
        ))
    }
}

/// Checks that every component of a vector is finite.
pub(crate) fn finite_vector(key: &str, v: &crate::Vec3, unit: &str) -> Result<(), ModelError> {
    for (k, c) in v.iter().enumerate() {
        if !c.is_finite() {
            return Err(ModelError::new(
                format!("{key}[{}]", k + 1),
                format!("must be a finite number{}, got {c}", unit_suffix(unit)),
            ));
        }
    }
    Ok(())
}

fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" (in {unit})")
    }
}

/// A value with its unit, for messages.
pub(crate) struct Quantity<'a>(pub f64, pub &'a str);

impl fmt::Display for Quantity<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.1.is_empty() {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{} {}", self.0, self.1)
        }
    }
}
