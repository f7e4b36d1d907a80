//! Errors of encodings, evaluation specs and evolution runs.

use thiserror::Error;

/// A rejected genome, encoding or run, or a failure writing a run's files.
#[derive(Debug, Error)]
pub enum EvolveError {
    /// A field had a value outside its valid range.
    #[error("invalid {field} = {value}: {reason}")]
    Invalid {
        /// Dotted name of the field.
        field: String,
        /// The value as given.
        value: String,
        /// What the value must satisfy.
        reason: String,
    },
    /// Building or running a swimmer failed.
    #[error(transparent)]
    Env(#[from] shoal_env::EnvError),
    /// A swimmer definition was refused.
    #[error(transparent)]
    Swimmer(#[from] shoal_swimmers::SwimmerError),
    /// A scenario could not be made or read.
    #[error(transparent)]
    Scenario(#[from] shoal_env::ScenarioError),
    /// The swimmer touched a wall under [`Walls::Fail`](crate::Walls::Fail).
    #[error("the swimmer touched a wall at t = {time} s (walls: Fail)")]
    WallContact {
        /// Simulated time of the contact, s.
        time: f64,
    },
    /// A file could not be parsed.
    #[error("cannot parse {path}: {message}")]
    Parse {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("I/O error on {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
}

/// Result alias of this crate.
pub type EvolveResult<T> = Result<T, EvolveError>;

pub(crate) fn invalid(
    field: impl Into<String>,
    value: impl std::fmt::Debug,
    reason: impl Into<String>,
) -> EvolveError {
    EvolveError::Invalid {
        field: field.into(),
        value: format!("{value:?}"),
        reason: reason.into(),
    }
}

pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> EvolveError {
    EvolveError::Io {
        path: path.display().to_string(),
        source,
    }
}
