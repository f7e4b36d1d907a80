//! Errors of scenario files: where in which file, and which field.

use thiserror::Error;

/// A scenario that cannot be read, is malformed, or describes an impossible run.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// The text is not a valid scenario (syntax, unknown or missing field, wrong type, or a
    /// value outside its range).
    #[error("{path}:{line}:{column}: {}{message}", field_prefix(.field))]
    Malformed {
        /// The file (or `<string>`).
        path: String,
        /// Line, 1-based.
        line: usize,
        /// Column, 1-based.
        column: usize,
        /// Dotted path of the field at fault, when known.
        field: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// A value outside its range in a scenario built in code (no text to point into).
    #[error("invalid {field} = {value}: {reason}")]
    Invalid {
        /// Dotted path of the field.
        field: String,
        /// The value as given.
        value: String,
        /// What the value must satisfy.
        reason: String,
    },
    /// The scenario is valid but asks for something that cannot be done (a run index past the
    /// end, more runs than listed starts).
    #[error("{0}")]
    Request(String),
    /// Building the simulation failed.
    #[error(transparent)]
    Env(#[from] crate::error::EnvError),
}

fn field_prefix(field: &Option<String>) -> String {
    field
        .as_ref()
        .map_or(String::new(), |f| format!("field `{f}`: "))
}

impl ScenarioError {
    /// The field at fault, if known.
    pub fn field(&self) -> Option<&str> {
        match self {
            ScenarioError::Malformed { field, .. } => field.as_deref(),
            ScenarioError::Invalid { field, .. } => Some(field),
            _ => None,
        }
    }

    /// Line and column, if the error points into a file.
    pub fn position(&self) -> Option<(usize, usize)> {
        match self {
            ScenarioError::Malformed { line, column, .. } => Some((*line, *column)),
            _ => None,
        }
    }
}

/// Result alias for scenarios.
pub type ScenarioResult<T> = Result<T, ScenarioError>;
