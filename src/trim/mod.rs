//! Trim loops: flattening to polylines, containment and nesting, the kept-region rule of
//! DECISIONS D6, and crossing detection. (Filled by the triangulation issue.)

use crate::error::{ValidationError, Warning};
use crate::model::Patch;

/// Loop-level checks that need flattened curves: a loop crossing itself (error), a loop entirely
/// outside the active range and an empty kept region (warnings). Called by validation.
pub(crate) fn check_loops(_patch: &Patch) -> (Vec<ValidationError>, Vec<Warning>) {
    (Vec::new(), Vec::new())
}
