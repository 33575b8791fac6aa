//! Point-in-loop tests, loop nesting (depth) and the kept-region rule of docs/FORMAT.md D6.

use crate::fmath;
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
    side_of_segments(points, (0..n as u32).map(|i| i as usize), p)
}

/// [`side_of`] over a subset of the segments `points[i] -> points[i + 1]` (cyclically): the
/// result is right when the subset holds every segment whose closed y-range contains `p.y`.
fn side_of_segments(points: &[DVec2], segments: impl Iterator<Item = usize>, p: DVec2) -> Side {
    let n = points.len();
    let mut inside = false;
    for i in segments {
        let (a, b) = (points[i], points[if i + 1 == n { 0 } else { i + 1 }]);
        // On the segment?
        if p.x >= fmath::min(a.x, b.x)
            && p.x <= fmath::max(a.x, b.x)
            && p.y >= fmath::min(a.y, b.y)
            && p.y <= fmath::max(a.y, b.y)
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
    }
    if inside {
        Side::Inside
    } else {
        Side::Outside
    }
}

/// Horizontal bands over a loop's bounding box, each listing the segments whose y-range meets
/// it, so a point test looks at the few segments of its band instead of all of them.
///
/// Horizontal segments (`a.y == b.y`) never change the even-odd count, and many of them can share
/// one band (a side along a range edge or knot line flattened to 10^5 points: each test of a point
/// on it scanned them all, fuzz find diagram/timeout-cdc59af6). They are listed apart, in
/// `(y, smallest x)` order, only to find a point on one by binary search.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Bands {
    y0: f64,
    /// Bands per unit of y.
    scale: f64,
    /// `start[k]..start[k + 1]` indexes `segments` for band `k`.
    start: Vec<u32>,
    segments: Vec<u32>,
    /// The horizontal segments, in `(y, smallest x)` order.
    flat: Vec<u32>,
    /// For each entry of `flat`, the largest x of the entries up to it at the same y.
    reach: Vec<f64>,
}

/// The ends of segment `i` of a closed polyline.
fn ends(points: &[DVec2], i: usize) -> (DVec2, DVec2) {
    (points[i], points[if i + 1 == points.len() { 0 } else { i + 1 }])
}

/// Whether segment `i` of a closed polyline is horizontal.
fn is_flat(points: &[DVec2], i: usize) -> bool {
    let (a, b) = ends(points, i);
    a.y == b.y
}

impl Bands {
    /// Loops with fewer points are tested segment by segment.
    const MIN_POINTS: usize = 16;

    pub(crate) fn new(points: &[DVec2], min: DVec2, max: DVec2) -> Bands {
        let n = points.len();
        let h = max.y - min.y;
        if n < Self::MIN_POINTS || !(h > 0.0) || !h.is_finite() {
            return Bands::default();
        }
        let count = (n / 2).clamp(1, 4096);
        let scale = count as f64 / h;
        let band = |y: f64| (((y - min.y) * scale) as usize).min(count - 1);
        let span = |i: usize| {
            let (a, b) = ends(points, i);
            (band(a.y.min(b.y)), band(a.y.max(b.y)))
        };
        let sloped: Vec<usize> = (0..n).filter(|&i| !is_flat(points, i)).collect();
        let mut start = vec![0u32; count + 1];
        for &i in &sloped {
            let (lo, hi) = span(i);
            for k in lo..=hi {
                start[k + 1] += 1;
            }
        }
        for k in 0..count {
            start[k + 1] += start[k];
        }
        let mut fill = start.clone();
        let mut segments = vec![0u32; start[count] as usize];
        for &i in &sloped {
            let (lo, hi) = span(i);
            for k in lo..=hi {
                segments[fill[k] as usize] = i as u32;
                fill[k] += 1;
            }
        }
        let mut bands = Bands { y0: min.y, scale, start, segments, ..Bands::default() };
        bands.index_flat(points);
        bands
    }

    /// Lists the horizontal segments of `points` in `flat` and `reach`.
    fn index_flat(&mut self, points: &[DVec2]) {
        let mut flat: Vec<u32> =
            (0..points.len() as u32).filter(|&i| is_flat(points, i as usize)).collect();
        let key = |i: &u32| ends(points, *i as usize);
        // Stable sorts: by smallest x, then by y.
        crate::sort::indices_by(&mut flat, &|i| fmath::min(key(&i).0.x, key(&i).1.x));
        crate::sort::indices_by(&mut flat, &|i| key(&i).0.y);
        let mut reach: Vec<f64> = Vec::with_capacity(flat.len());
        for (j, i) in flat.iter().enumerate() {
            let (a, b) = key(i);
            let x = fmath::max(a.x, b.x);
            let same = j > 0 && key(&flat[j - 1]).0.y == a.y;
            reach.push(if same { fmath::max(reach[j - 1], x) } else { x });
        }
        (self.flat, self.reach) = (flat, reach);
    }

    /// Whether `p` lies on a horizontal segment of `points` (exactly).
    fn on_flat(&self, points: &[DVec2], p: DVec2) -> bool {
        let key = |j: usize| {
            let (a, b) = ends(points, self.flat[j] as usize);
            (a.y, fmath::min(a.x, b.x), fmath::max(a.x, b.x))
        };
        let mut j = self.flat.partition_point(|&i| {
            let (a, b) = ends(points, i as usize);
            a.y < p.y || (a.y == p.y && fmath::min(a.x, b.x) <= p.x)
        });
        while j > 0 && key(j - 1).0 == p.y && self.reach[j - 1] >= p.x {
            j -= 1;
            if key(j).2 >= p.x {
                return true;
            }
        }
        false
    }

    /// Updates the bands after point `k + 1` of `points` was inserted (segment `k` split in two),
    /// as [`TrimRegion::insert_loop_point`] does; `min`, `max` are the loop's new bounding box.
    /// Segments after `k` move up by one; the two halves are listed in every band they meet (the
    /// first half may stay listed where the old segment was: a test of a segment that does not
    /// reach a point's height never changes the result). A point beyond the old y-range changes
    /// the band map: then the bands are rebuilt.
    fn insert_point(&mut self, points: &[DVec2], k: usize, min: DVec2, max: DVec2) {
        let n = points.len();
        let count = self.start.len().saturating_sub(1);
        if count == 0 || n < 3 || k + 1 >= n {
            *self = Bands::new(points, min, max);
            return;
        }
        let band = |y: f64| (((y - self.y0) * self.scale) as usize).min(count - 1);
        let (a, m, b) = (points[k], points[k + 1], points[(k + 2) % n]);
        let top = self.y0 + count as f64 / self.scale;
        if !(m.y >= self.y0 && m.y <= top) {
            *self = Bands::new(points, min, max);
            return;
        }
        if a.y == b.y || m.y == a.y || m.y == b.y {
            // A horizontal segment before or after: its list is rebuilt (in order).
            *self = Bands::new(points, min, max);
            return;
        }
        for e in &mut self.flat {
            *e += u32::from(*e > k as u32);
        }
        let span = |p: DVec2, q: DVec2| (band(fmath::min(p.y, q.y)), band(fmath::max(p.y, q.y)));
        let (old, first, second) = (span(a, b), span(a, m), span(m, b));
        let within = |s: (usize, usize), j: usize| s.0 <= j && j <= s.1;
        let (k32, k1) = (k as u32, k as u32 + 1);
        let mut start = Vec::with_capacity(count + 1);
        let mut segments = Vec::with_capacity(
            self.segments.len() + (second.1 - second.0 + 1) + (first.1 - first.0 + 1),
        );
        start.push(0u32);
        for j in 0..count {
            let listed = &self.segments[self.start[j] as usize..self.start[j + 1] as usize];
            segments.extend(listed.iter().map(|&e| if e > k32 { e + 1 } else { e }));
            if within(first, j) && !within(old, j) {
                segments.push(k32);
            }
            if within(second, j) {
                segments.push(k1);
            }
            start.push(segments.len() as u32);
        }
        self.start = start;
        self.segments = segments;
    }

    /// Checks the index against `points` (tests): every band lists, once each, every segment
    /// whose y-range meets it, and only segments of the polyline.
    #[cfg(test)]
    pub(crate) fn check(&self, points: &[DVec2]) -> Result<(), String> {
        let n = points.len();
        let count = self.start.len() - 1;
        let band = |y: f64| (((y - self.y0) * self.scale) as usize).min(count - 1);
        for j in 0..count {
            let listed = &self.segments[self.start[j] as usize..self.start[j + 1] as usize];
            let mut seen = std::collections::HashSet::new();
            for &e in listed {
                if e as usize >= n || !seen.insert(e) {
                    return Err(format!("band {j}: segment {e} out of range or listed twice"));
                }
            }
            for i in 0..n {
                let (a, b) = (points[i], points[(i + 1) % n]);
                let (lo, hi) = (band(a.y.min(b.y)), band(a.y.max(b.y)));
                if lo <= j && j <= hi && !is_flat(points, i) && !seen.contains(&(i as u32)) {
                    return Err(format!("band {j} misses segment {i}"));
                }
            }
        }
        let mut want = self.clone();
        want.index_flat(points);
        if (&want.flat, &want.reach) != (&self.flat, &self.reach) {
            return Err("the horizontal segments' list is not that of the points".into());
        }
        Ok(())
    }

    /// The segments to test for a point at height `y` (inside the loop's y-range), or `None`
    /// when the loop has no bands.
    fn at(&self, y: f64) -> Option<&[u32]> {
        if self.start.is_empty() {
            return None;
        }
        let count = self.start.len() - 1;
        // The band map is monotone in y (a subtraction and a positive scaling, rounded), so a
        // segment with `ya <= y <= yb` is listed in the band of `y`: exact, even on borders.
        let k = (((y - self.y0) * self.scale) as usize).min(count - 1);
        Some(&self.segments[self.start[k] as usize..self.start[k + 1] as usize])
    }
}

impl FlatLoop {
    /// Whether `p` lies inside this loop (even-odd rule, so the direction of the loop does not
    /// matter; a point exactly on the polyline counts as inside).
    #[must_use]
    pub fn contains(&self, p: DVec2) -> bool {
        self.side(p) != Side::Outside
    }

    /// [`side_of`] this loop's polyline, through its bands.
    pub(crate) fn side(&self, p: DVec2) -> Side {
        if p.x < self.min.x || p.x > self.max.x || p.y < self.min.y || p.y > self.max.y {
            return Side::Outside;
        }
        match self.bands.at(p.y) {
            Some(_) if self.bands.on_flat(&self.points, p) => Side::On,
            Some(segs) => side_of_segments(&self.points, segs.iter().map(|&i| i as usize), p),
            None => side_of(&self.points, p),
        }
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
            match self.side(p) {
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
                if self.side(m) == Side::Outside {
                    return false;
                }
            }
        }
        any_inside || any_on
    }
}

/// Computes each loop's depth: the number of other loops that contain it (D6). `meets` lists the
/// pairs of loops whose polylines meet; `index` finds the loops whose box can hold a point.
pub(crate) fn compute_depths(
    loops: &mut [FlatLoop],
    meets: &[(usize, usize)],
    index: &super::index::LoopIndex,
) {
    let n = loops.len();
    let meet = |i: usize, j: usize| meets.binary_search(&(i.min(j), i.max(j))).is_ok();
    let mut depth = vec![0usize; n];
    let mut seen = vec![usize::MAX; n];
    for i in 0..n {
        // A loop containing loop i holds its first point in its box.
        let Some(&first) = loops[i].points.first() else { continue };
        for j in index.candidates(first) {
            if i != j && seen[j] != i && loops[j].contains_loop(&loops[i], meet(i, j)) {
                depth[i] += 1;
            }
            seen[j] = i;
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
        // A loop seen twice (see `LoopIndex::candidates`) changes nothing.
        for l in self.index.candidates(p).map(|i| &self.loops[i]) {
            // A thin loop keeps its depth but contains no point (see `FlatLoop::thin`).
            if l.thin || !l.contains(p) {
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

impl TrimRegion {
    /// Inserts the point `uv` (on curve `param`, surface point `p3`) into loop `lp`'s polyline
    /// between its consecutive points `a` and `b` (in the loop's direction), as refinement does
    /// when it splits a boundary edge on its trim curve, so the region keeps matching the mesh
    /// boundary. Returns `false` (and changes nothing) when `a b` is not a segment of that loop.
    ///
    /// The caller guarantees that the new segments `a uv`, `uv b` cross no other loop, so depths
    /// and meeting pairs stay right. The loop's band index is updated in place.
    pub(crate) fn insert_loop_point(
        &mut self,
        lp: usize,
        a: DVec2,
        b: DVec2,
        uv: DVec2,
        param: super::CurveParam,
        p3: glam::DVec3,
    ) -> bool {
        let Some(l) = self.loops.get_mut(lp) else { return false };
        let n = l.points.len();
        let Some(k) = (0..n).find(|&k| l.points[k] == a && l.points[(k + 1) % n] == b) else {
            return false;
        };
        l.points.insert(k + 1, uv);
        l.params.insert(k + 1, param);
        l.positions.insert(k + 1, p3);
        if !(uv.cmpge(l.min).all() && uv.cmple(l.max).all()) {
            self.index.grown(lp);
        }
        l.min = l.min.min(uv);
        l.max = l.max.max(uv);
        if l.bands != Bands::default() {
            l.bands.insert_point(&l.points, k, l.min, l.max);
        }
        true
    }
}
