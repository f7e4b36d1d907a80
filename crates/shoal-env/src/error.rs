//! Errors of environments, runs and scenarios.

use thiserror::Error;

/// Anything that stops a run: a bad definition, an engine error, or I/O.
#[derive(Debug, Error)]
pub enum EnvError {
    /// A field had a value outside its valid range.
    #[error("invalid {field} = {value}: {reason}")]
    InvalidParameter {
        /// Dotted name of the field.
        field: &'static str,
        /// The value as given.
        value: String,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// The rigid engine refused something.
    #[error(transparent)]
    Rigid(#[from] shoal_rigid::RigidError),
    /// The particle fluid refused something.
    #[error(transparent)]
    Particles(#[from] shoal_particles::ParticleError),
    /// Building or driving the swimmer failed.
    #[error(transparent)]
    Swimmer(#[from] shoal_swimmers::SwimmerError),
    /// The simulation produced a non-finite state.
    #[error("simulation became unstable at t = {time} s: {what}")]
    Unstable {
        /// Simulated time, s.
        time: f64,
        /// What was found non-finite.
        what: String,
    },
    /// Writing results failed.
    #[error("I/O error on {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
}

/// Result alias for environments and runs.
pub type EnvResult<T> = Result<T, EnvError>;

pub(crate) fn invalid(
    field: &'static str,
    value: impl std::fmt::Debug,
    reason: &'static str,
) -> EnvError {
    EnvError::InvalidParameter {
        field,
        value: format!("{value:?}"),
        reason,
    }
}

/// `field` must be finite and > 0.
pub(crate) fn positive(field: &'static str, v: f32) -> EnvResult<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "must be finite and > 0"))
    }
}

/// `field` must be finite and >= 0.
pub(crate) fn non_negative(field: &'static str, v: f32) -> EnvResult<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "must be finite and >= 0"))
    }
}
