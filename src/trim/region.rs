//! Point-in-loop tests, loop nesting (depth) and the kept-region rule of DECISIONS D6.

use glam::DVec2;

use super::{FlatLoop, TrimRegion};
use crate::model::Sense;

/// Where a point lies relative to a closed polyline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Side {
    Inside,
    Outside,
    On,
}

/// Even-odd point-in-polygon test (independent of the loop's direction), with points on the
/// polyline reported as [`Side::On`] (exactly, by orientation sign and box).
pub(crate) fn side_of(points: &[DVec2], p: DVec2) -> Side {
    let n = points.len();
    if n < 2 {
        return if n == 1 && points[0] == p { Side::On } else { Side::Outside };
    }
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (points[j], points[i]);
        // On the segment?
        if p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
            && (b - a).perp_dot(p - a) == 0.0
        {
            return Side::On;
        }
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    if inside {
        Side::Inside
    } else {
        Side::Outside
    }
}

impl FlatLoop {
    /// Whether `p` lies inside this loop (even-odd rule, so the direction of the loop does not
    /// matter; a point exactly on the polyline counts as inside).
    #[must_use]
    pub fn contains(&self, p: DVec2) -> bool {
        if p.x < self.min.x || p.x > self.max.x || p.y < self.min.y || p.y > self.max.y {
            return false;
        }
        side_of(&self.points, p) != Side::Outside
    }

    /// Whether this loop contains `other` in the sense of D6's depth: no point of `other` lies
    /// strictly outside `self` and, where the two polylines meet, no segment of `other` leaves
    /// `self` (touching is containment, crossing is not). `meet` says whether the two polylines share a point (from the crossing sweep).
    pub(crate) fn contains_loop(&self, other: &FlatLoop, meet: bool) -> bool {
        if other.points.is_empty()
            || other.min.x < self.min.x
            || other.min.y < self.min.y
            || other.max.x > self.max.x
            || other.max.y > self.max.y
        {
            return false;
        }
        let mut any_inside = false;
        let mut any_on = false;
        for &p in &other.points {
            match side_of(&self.points, p) {
                Side::Outside => return false,
                Side::Inside => any_inside = true,
                Side::On => any_on = true,
            }
        }
        if meet {
            // The polylines meet: containment only if every segment of `other` stays inside
            // (touching is allowed, crossing is not).
            let n = other.points.len();
            for i in 0..n {
                let m = 0.5 * (other.points[i] + other.points[(i + 1) % n]);
                if side_of(&self.points, m) == Side::Outside {
                    return false;
                }
            }
        }
        any_inside || any_on
    }
}

/// Computes each loop's depth: the number of other loops that contain it (D6). `meets` lists the
/// pairs of loops whose polylines share a point.
pub(crate) fn compute_depths(loops: &mut [FlatLoop], meets: &[(usize, usize)]) {
    let n = loops.len();
    let meet = |i: usize, j: usize| meets.binary_search(&(i.min(j), i.max(j))).is_ok();
    let mut depth = vec![0usize; n];
    for i in 0..n {
        for j in 0..n {
            if i != j && loops[j].contains_loop(&loops[i], meet(i, j)) {
                depth[i] += 1;
            }
        }
    }
    for (l, d) in loops.iter_mut().zip(depth) {
        l.depth = d;
    }
}

impl TrimRegion {
    /// The D6 rule alone (over the whole uv plane, ignoring the active range).
    pub(crate) fn rule(&self, p: DVec2) -> bool {
        let mut deepest: Option<usize> = None;
        let mut removed = false;
        for l in &self.loops {
            if !l.contains(p) {
                continue;
            }
            match deepest {
                Some(d) if l.depth < d => {}
                Some(d) if l.depth == d => removed |= l.sense == Sense::KeepOutside,
                _ => {
                    deepest = Some(l.depth);
                    removed = l.sense == Sense::KeepOutside;
                }
            }
        }
        match deepest {
            Some(_) => !removed,
            None => !self.outer_keep_inside,
        }
    }
}
