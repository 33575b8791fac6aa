//! Trimmed tessellation to a guaranteed 3D tolerance (filled by the triangulation issue).

use std::fmt;

/// Why tessellation failed.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum TessellateError {
    /// The tolerance is NaN, infinite, zero or negative.
    BadTolerance {
        /// The value given.
        value: f64,
    },
    /// A bug: please file an issue.
    Internal {
        /// What went wrong.
        detail: String,
    },
}

impl fmt::Display for TessellateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TessellateError::BadTolerance { value } => {
                write!(f, "tolerance: must be a finite number > 0, got {value}")
            }
            TessellateError::Internal { detail } => {
                write!(f, "internal error (please file an issue): {detail}")
            }
        }
    }
}

impl std::error::Error for TessellateError {}
