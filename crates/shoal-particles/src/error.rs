//! Errors for invalid particle-system definitions, raised at creation (never mid-step).

use thiserror::Error;

/// A rejected definition or request. The message names the field and the offending value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParticleError {
    /// A field had a value outside its valid range.
    #[error("invalid {field} = {value}: {reason}")]
    InvalidParameter {
        /// Dotted name of the field, e.g. `ParticleSystemDef.radius`.
        field: &'static str,
        /// The value as given.
        value: String,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// The system already holds `max_count` particles.
    #[error("particle system is full: max_count = {max_count}")]
    Full {
        /// The configured limit.
        max_count: usize,
    },
    /// A handle that does not name a live particle.
    #[error("particle handle {index} (generation {generation}) is not alive")]
    StaleHandle {
        /// Slot in the handle table.
        index: u32,
        /// Generation the handle carries.
        generation: u32,
    },
}

/// Result alias for fallible particle operations.
pub type ParticleResult<T> = Result<T, ParticleError>;

pub(crate) fn invalid(
    field: &'static str,
    value: impl std::fmt::Debug,
    reason: &'static str,
) -> ParticleError {
    ParticleError::InvalidParameter {
        field,
        value: format!("{value:?}"),
        reason,
    }
}

pub(crate) fn check_finite(field: &'static str, v: f32) -> ParticleResult<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(field, v, "must be finite"))
    }
}

pub(crate) fn check_finite_vec(field: &'static str, v: glam::Vec2) -> ParticleResult<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(field, v, "must be finite"))
    }
}

pub(crate) fn check_positive(field: &'static str, v: f32) -> ParticleResult<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "must be finite and > 0"))
    }
}

pub(crate) fn check_non_negative(field: &'static str, v: f32) -> ParticleResult<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "must be finite and >= 0"))
    }
}
