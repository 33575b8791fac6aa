//! Pairs of flattened loops that meet (touch or cross), which then do not contain one another
//! (see [`super::region`]). A loop crossing itself is a validation error (D6), tested on the exact
//! curves by [`crate::validate`], not here.
//!
//! A bounding-box tree over the segments (median splits on the wider side, leaves of
//! [`LEAF`] segments; a node whose segments are all of one loop records it), queried with each
//! segment's box for segments of other loops, with an exact-orientation-sign segment test on the
//! candidates. Subtrees of the segment's own loop, or of a loop already known to meet it, are
//! skipped, so one loop's own segments and coincident loops cost no tests. `O(n log² n)` to build
//! and `O((n + k) log n)` to query for `n` segments and `k` candidate pairs of different loops
//! whose boxes overlap (a sweep over u with an active list was `O(n²)` when many segments share a
//! u, as on the sides of a rectangle: fuzz find diagram/timeout-cdc59af6).

use glam::DVec2;

use crate::geom::segments_meet;

/// Segments per leaf of the tree.
const LEAF: usize = 8;

/// No single loop: a node's `lp` when its segments belong to several.
const MIXED: usize = usize::MAX;

/// One segment of a loop, with its box.
struct Seg {
    lp: usize,
    a: DVec2,
    b: DVec2,
    lo: DVec2,
    hi: DVec2,
}

/// A node of the tree: `order[start..end]` are its segments, in its box; `kids` are its
/// children's indices (`0` for a leaf: the root is no one's child).
struct Node {
    lo: DVec2,
    hi: DVec2,
    start: usize,
    end: usize,
    lp: usize,
    kids: [usize; 2],
}

/// The segments of the loops (each closed: the segment from the last point to the first is
/// implied; a loop of two points is one segment).
fn segments(loops: &[&[DVec2]]) -> Vec<Seg> {
    let mut segs = Vec::new();
    for (lp, pts) in loops.iter().enumerate() {
        let n = pts.len();
        let count = match n {
            0 | 1 => 0,
            2 => 1,
            _ => n,
        };
        for i in 0..count {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            segs.push(Seg { lp, a, b, lo: a.min(b), hi: a.max(b) });
        }
    }
    segs
}

fn overlap(lo: DVec2, hi: DVec2, s: &Seg) -> bool {
    lo.x <= s.hi.x && hi.x >= s.lo.x && lo.y <= s.hi.y && hi.y >= s.lo.y
}

struct Tree<'a> {
    segs: &'a [Seg],
    order: Vec<u32>,
    nodes: Vec<Node>,
}

impl Tree<'_> {
    fn new(segs: &[Seg]) -> Tree<'_> {
        let mut t = Tree { segs, order: (0..segs.len() as u32).collect(), nodes: Vec::new() };
        if !segs.is_empty() {
            t.build(0, segs.len());
        }
        t
    }

    /// Adds the node of `order[start..end]` and its subtree; returns its index.
    fn build(&mut self, start: usize, end: usize) -> usize {
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        let first = self.segs[self.order[start] as usize].lp;
        let mut lp = first;
        for &i in &self.order[start..end] {
            let s = &self.segs[i as usize];
            (lo, hi) = (lo.min(s.lo), hi.max(s.hi));
            if s.lp != first {
                lp = MIXED;
            }
        }
        let id = self.nodes.len();
        self.nodes.push(Node { lo, hi, start, end, lp, kids: [0, 0] });
        if end - start > LEAF {
            let axis = usize::from(hi.y - lo.y > hi.x - lo.x);
            let segs = self.segs;
            let mut part = self.order[start..end].to_vec();
            crate::sort::indices_by(&mut part, &|i| {
                let s = &segs[i as usize];
                (s.lo + s.hi)[axis]
            });
            self.order[start..end].copy_from_slice(&part);
            let mid = start + (end - start) / 2;
            self.nodes[id].kids = [self.build(start, mid), self.build(mid, end)];
        }
        id
    }
}

/// The pairs `(i, j)`, `i < j`, in order, of closed polylines (each given by its points; the
/// closing segment from the last point to the first is implied) that meet.
pub(crate) fn meeting_pairs(loops: &[&[DVec2]]) -> Vec<(usize, usize)> {
    let segs = segments(loops);
    let tree = Tree::new(&segs);
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    let mut stack = Vec::new();
    for s in &segs {
        stack.push(0);
        while let Some(id) = stack.pop() {
            let Some(node) = tree.nodes.get(id) else { continue };
            let key = |lp: usize| (s.lp.min(lp), s.lp.max(lp));
            if node.lp == s.lp || seen.contains(&key(node.lp)) || !overlap(node.lo, node.hi, s) {
                continue;
            }
            if node.kids[0] != 0 {
                stack.extend(node.kids);
                continue;
            }
            for &i in &tree.order[node.start..node.end] {
                let t = &segs[i as usize];
                if t.lp != s.lp
                    && !seen.contains(&key(t.lp))
                    && overlap(t.lo, t.hi, s)
                    && segments_meet(s.a, s.b, t.a, t.b).is_some()
                {
                    seen.insert(key(t.lp));
                    out.push(key(t.lp));
                }
            }
        }
    }
    // Lexicographic order (exact keys: loop counts are far below 2^21), through the crate's one
    // shared sort rather than another 8 KB copy of core's in the WebAssembly module.
    crate::sort::by_key(&mut out, crate::sort::Dir::Ascending, |&(a, b)| {
        a as f64 * 4_294_967_296.0 + b as f64
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn crossing_loops_meet_nested_and_disjoint_do_not() {
        let square = [v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)];
        let bowtie = [v(0.0, 0.0), v(1.0, 1.0), v(1.0, 0.0), v(0.0, 1.0)];
        assert_eq!(meeting_pairs(&[&square, &bowtie]), vec![(0, 1)]);
        let a = [v(0.0, 0.0), v(4.0, 0.0), v(4.0, 4.0), v(0.0, 4.0)];
        let b = [v(1.0, 1.0), v(2.0, 1.0), v(2.0, 2.0)];
        let c = [v(5.0, 5.0), v(6.0, 5.0), v(6.0, 6.0)];
        assert!(meeting_pairs(&[&a, &b, &c]).is_empty());
    }

    /// Many loops of many segments (a row of combs, each crossing its right neighbour, their
    /// teeth sharing u values): the pairs are those of the plain all-pairs test.
    #[test]
    fn tree_query_matches_all_pairs() {
        let comb = |x0: f64| -> Vec<DVec2> {
            let mut p: Vec<DVec2> = (0..40)
                .flat_map(|k| {
                    let x = x0 + k as f64 * 0.05;
                    [v(x, 0.0), v(x, 1.0), v(x + 0.025, 1.0), v(x + 0.025, 0.0)]
                })
                .collect();
            p.push(v(x0 + 2.0, -0.5));
            p.push(v(x0, -0.5));
            p
        };
        let combs: Vec<Vec<DVec2>> = (0..12).map(|k| comb(k as f64 * 1.7)).collect();
        let loops: Vec<&[DVec2]> = combs.iter().map(Vec::as_slice).collect();
        let segs = segments(&loops);
        let mut want = Vec::new();
        for s in &segs {
            for t in &segs {
                let key = (s.lp, t.lp);
                if s.lp < t.lp
                    && !want.contains(&key)
                    && segments_meet(s.a, s.b, t.a, t.b).is_some()
                {
                    want.push(key);
                }
            }
        }
        want.sort_unstable();
        assert_eq!(want.len(), 11);
        assert_eq!(meeting_pairs(&loops), want);
    }
}
