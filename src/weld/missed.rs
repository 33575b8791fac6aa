//! Boundary vertices a patch's mesh has on a welded edge that the edge's shared polyline lacks
//! (refinement split the boundary, a point landed on it, a crease line met it): found in the
//! mesh itself, so whatever put them there, every other use gets them too.

use std::collections::HashMap;

use glam::DVec3;

use super::assemble::UvLookup;
use super::uses::Boundary;
use super::{Mesh, Welds};

/// Longest run of boundary edges walked between two consecutive polyline vertices.
const MAX_WALK: usize = 4096;

/// The boundary of a mesh: each vertex's neighbours along edges that one triangle uses.
fn boundary_neighbours(mesh: &Mesh) -> HashMap<u32, Vec<u32>> {
    let mut count: HashMap<(u32, u32), u32> = HashMap::new();
    for t in mesh.indices.chunks_exact(3) {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let mut out: HashMap<u32, Vec<u32>> = HashMap::new();
    for (&(a, b), &c) in &count {
        if c == 1 {
            out.entry(a).or_default().push(b);
            out.entry(b).or_default().push(a);
        }
    }
    for v in out.values_mut() {
        v.sort_unstable();
    }
    out
}

/// The runs of vertices strictly between `a` and `b` along the boundary, one per direction a
/// walk from `a` reaches `b` in without passing a vertex of `stop` (the polyline's other
/// vertices). Both directions can: where the polyline is just `a b`, the walk the wrong way
/// round reaches `b` through the rest of the patch's boundary.
fn walks(nb: &HashMap<u32, Vec<u32>>, a: u32, b: u32, stop: &[u32]) -> Vec<Vec<u32>> {
    let Some(first) = nb.get(&a) else { return Vec::new() };
    if first.contains(&b) {
        return vec![Vec::new()];
    }
    let mut out = Vec::new();
    for &start in first {
        let (mut prev, mut cur) = (a, start);
        let mut path = Vec::new();
        for _ in 0..MAX_WALK {
            if cur == b {
                out.push(path);
                break;
            }
            if stop.contains(&cur) {
                break;
            }
            path.push(cur);
            let next = nb.get(&cur).and_then(|n| n.iter().copied().find(|&x| x != prev));
            let Some(next) = next else { break };
            (prev, cur) = (cur, next);
        }
    }
    out
}

impl Welds<'_> {
    /// The splits (edge, use, parameter) patch `p`'s mesh has on its welded edges beyond the
    /// shared polylines.
    pub(super) fn missed_splits(&self, p: usize, mesh: &Mesh) -> Vec<(usize, usize, f64)> {
        let lookup = UvLookup::new(mesh, self.patches[p]);
        let nb = boundary_neighbours(mesh);
        let mut out = Vec::new();
        // A pole's vertices all take its one position (`place_poles`), wherever they are.
        for (e, j) in self.uses_of(p).filter(|&(e, _)| !self.collapsed[e]) {
            let b = Boundary::new(self.patches[p], self.edges[e].uses[j].element);
            let line = &self.lines[e];
            let idx: Vec<Option<u32>> = line.iter().map(|v| lookup.find(b.uv(v.t[j]))).collect();
            let stop: Vec<u32> = idx.iter().flatten().copied().collect();
            for k in 0..line.len().saturating_sub(1) {
                let (Some(ia), Some(ib)) = (idx[k], idx[k + 1]) else { continue };
                if ia == ib {
                    continue;
                }
                let (ta, tb) = (line[k].t[j], line[k + 1].t[j]);
                // The run along this boundary: every vertex of it on `S(C(t))` (the run the
                // wrong way round passes the patch's other corners).
                for path in walks(&nb, ia, ib, &stop) {
                    if let Some(ts) = along(mesh, &b, (ia, ta), &path, (ib, tb)) {
                        out.extend(ts.into_iter().map(|t| (e, j, t)));
                        break;
                    }
                }
            }
        }
        out
    }
}

/// The parameters on boundary `b` of the vertices of `path` (from vertex `a` at `ta` to `b` at
/// `tb`), when each is within the tolerance of its point `S(C(t))` (its mesh tolerance:
/// boundary vertices lie on it).
fn along(
    mesh: &Mesh,
    b: &Boundary<'_>,
    (ia, ta): (u32, f64),
    path: &[u32],
    (ib, tb): (u32, f64),
) -> Option<Vec<f64>> {
    let total = path_length(mesh, ia, path, ib);
    let mut along = 0.0;
    let mut last = DVec3::from(mesh.positions[ia as usize]);
    let mut out = Vec::with_capacity(path.len());
    for &v in path {
        let x = DVec3::from(mesh.positions[v as usize]);
        along += last.distance(x);
        last = x;
        let guess = ta + (tb - ta) * (along / total).clamp(0.01, 0.99);
        let Some(t) = b.project(x, ta, tb, guess, false) else { continue };
        if !(b.point(t).distance(x) <= mesh.tolerance) {
            return None;
        }
        out.push(t);
    }
    Some(out)
}

/// The length of the path `a, path.., b` through the mesh's positions.
fn path_length(mesh: &Mesh, a: u32, path: &[u32], b: u32) -> f64 {
    let pts: Vec<DVec3> = std::iter::once(a)
        .chain(path.iter().copied())
        .chain(std::iter::once(b))
        .map(|i| DVec3::from(mesh.positions[i as usize]))
        .collect();
    pts.windows(2).map(|w| w[0].distance(w[1])).sum::<f64>().max(f64::MIN_POSITIVE)
}
