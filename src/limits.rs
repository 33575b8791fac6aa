//! Input-size limits, checked before anything large is allocated (DECISIONS D9).
//!
//! They keep a web page (or a CLI call on hostile input) from exhausting memory. Each limit is
//! generous for real patches: the largest CAD patches seen in practice have a few thousand control
//! points and orders below 12.

/// Largest accepted input text, in bytes (64 MiB).
pub const MAX_INPUT_BYTES: usize = 64 * 1024 * 1024;
/// Largest accepted array length of any one attribute.
pub const MAX_ARRAY_LEN: usize = 4 * 1024 * 1024;
/// Largest accepted order (surface and trim curves). Degree 31 is far beyond any real use.
pub const MAX_ORDER: usize = 32;
/// Largest accepted `nu` or `nv`.
pub const MAX_COUNT: usize = 1 << 20;
/// Largest accepted `nu * nv` (control points of the surface).
pub const MAX_CONTROL_POINTS: usize = 1 << 20;
/// Largest accepted `trimcurves.nloops`.
pub const MAX_TRIM_LOOPS: usize = 10_000;
/// Largest accepted number of trim curves, summed over all loops.
pub const MAX_TRIM_CURVES: usize = 100_000;
/// Largest accepted number of trim control points, summed over all curves.
pub const MAX_TRIM_CONTROL_POINTS: usize = 1 << 20;
/// Largest accepted nesting depth of JSON arrays/objects in the input (deeper input is rejected
/// by the parser before it recurses).
pub const MAX_JSON_DEPTH: usize = 64;
