//! Errors of swimmer definitions.

use thiserror::Error;

/// A rejected swimmer definition or a failure from the rigid engine while building it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SwimmerError {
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
    /// The rigid engine rejected a body, fixture or joint.
    #[error(transparent)]
    Rigid(#[from] shoal_rigid::RigidError),
}

/// Result alias for swimmer construction.
pub type SwimmerResult<T> = Result<T, SwimmerError>;

pub(crate) fn invalid(
    field: &'static str,
    value: impl std::fmt::Debug,
    reason: &'static str,
) -> SwimmerError {
    SwimmerError::InvalidParameter {
        field,
        value: format!("{value:?}"),
        reason,
    }
}
