//! Trim diagrams in parameter space, drawn with tiny-skia (filled by the diagram issue).

use std::fmt;

/// Why a diagram could not be drawn.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum DiagramError {
    /// Width or height is zero or above the limit.
    BadSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The largest allowed side.
        limit: u32,
    },
}

impl fmt::Display for DiagramError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DiagramError::BadSize { width, height, limit } => write!(
                f,
                "size: {width}x{height} is not allowed; width and height must each be 1..={limit}"
            ),
        }
    }
}

impl std::error::Error for DiagramError {}
