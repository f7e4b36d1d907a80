//! Errors for invalid definitions, raised when a body, shape or joint is created.

use thiserror::Error;

/// A rejected definition. The message names the field and the offending value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RigidError {
    /// A field had a value outside its valid range.
    #[error("invalid {field} = {value}: {reason}")]
    InvalidParameter {
        /// Dotted name of the field, e.g. `CircleShape.radius`.
        field: &'static str,
        /// The value as given.
        value: String,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// A handle that does not name a live body, fixture or joint.
    #[error("{what} handle {index} does not exist")]
    InvalidHandle {
        /// Kind of handle.
        what: &'static str,
        /// The index given.
        index: usize,
    },
}

/// Result alias for fallible rigid-body operations.
pub type RigidResult<T> = Result<T, RigidError>;

pub(crate) fn invalid(
    field: &'static str,
    value: impl std::fmt::Debug,
    reason: &'static str,
) -> RigidError {
    RigidError::InvalidParameter {
        field,
        value: format!("{value:?}"),
        reason,
    }
}

/// Checks that a scalar is finite.
pub(crate) fn check_finite(field: &'static str, v: f32) -> RigidResult<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(field, v, "must be finite"))
    }
}

/// Checks that a vector is finite.
pub(crate) fn check_finite_vec(field: &'static str, v: glam::Vec2) -> RigidResult<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(field, v, "must be finite"))
    }
}

/// Checks that a scalar is finite and >= 0.
#[allow(dead_code)]
pub(crate) fn check_non_negative(field: &'static str, v: f32) -> RigidResult<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "must be finite and >= 0"))
    }
}

/// Checks a force limit: > 0, infinity allowed (no limit), NaN refused.
pub(crate) fn check_max_force(field: &'static str, v: f32) -> RigidResult<()> {
    if v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "must be > 0 (infinite for no limit)"))
    }
}

/// Checks that a scalar is finite and > 0.
pub(crate) fn check_positive(field: &'static str, v: f32) -> RigidResult<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "must be finite and > 0"))
    }
}
