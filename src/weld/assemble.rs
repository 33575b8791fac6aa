//! The merged mesh: welded positions, flips, warnings, topology.

use glam::DVec2;

use super::orient::{self, Constraint};
use super::{
    position_index, position_topology, spread, Boundary, Mesh, Patch, SceneMesh, SceneTessellation,
    WeldWarning, Welds,
};

/// Finds a mesh vertex by its uv, within a small distance (the tessellator may have moved a
/// boundary point onto a range side or merged it with a point closer than its merge distance).
pub(super) struct UvLookup {
    /// Vertex indices sorted by u, and their uvs.
    order: Vec<(f64, f64, u32)>,
    eps: DVec2,
}

impl UvLookup {
    pub(super) fn new(mesh: &Mesh, patch: &Patch) -> Self {
        let mut order: Vec<(f64, f64, u32)> =
            mesh.uvs.iter().enumerate().map(|(i, uv)| (uv[0], uv[1], i as u32)).collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let s = patch.surface();
        let eps = |r: crate::Interval| {
            let m = r.min.abs().max(r.max.abs());
            1e-9 * r.length() + 64.0 * (f64::from_bits(m.to_bits() + 1) - m)
        };
        UvLookup { order, eps: DVec2::new(eps(s.u_range()), eps(s.v_range())) }
    }

    /// The vertex nearest `uv` within the distance in both directions.
    pub(super) fn find(&self, uv: DVec2) -> Option<u32> {
        let start = self.order.partition_point(|o| o.0 < uv.x - self.eps.x);
        let mut best: Option<(f64, u32)> = None;
        for &(u, v, i) in &self.order[start..] {
            if u > uv.x + self.eps.x {
                break;
            }
            if (v - uv.y).abs() <= self.eps.y {
                let d = DVec2::new(u, v).distance_squared(uv);
                if best.is_none_or(|b| d < b.0) {
                    best = Some((d, i));
                }
            }
        }
        best.map(|b| b.1)
    }
}

impl Welds<'_> {
    /// Puts the shared positions into the patches' meshes; returns, per edge and use, the mesh
    /// vertex of each polyline vertex.
    fn place(
        &mut self,
        patches: &[(&str, &Patch)],
        meshes: &mut [Mesh],
    ) -> Vec<Vec<Vec<Option<u32>>>> {
        let mut found: Vec<Vec<Vec<Option<u32>>>> =
            self.edges.iter().map(|e| vec![Vec::new(); e.uses.len()]).collect();
        for (p, mesh) in meshes.iter_mut().enumerate() {
            let lookup = UvLookup::new(mesh, self.patches[p]);
            let uses: Vec<(usize, usize)> = self.uses_of(p).collect();
            for (e, j) in uses {
                let b = Boundary::new(self.patches[p], self.edges[e].uses[j].element);
                let idx: Vec<Option<u32>> =
                    self.lines[e].iter().map(|v| lookup.find(b.uv(v.t[j]))).collect();
                for (k, &i) in idx.iter().enumerate() {
                    if let Some(i) = i {
                        mesh.positions[i as usize] = self.shared(e, k).to_array();
                    }
                }
                let missing = idx.iter().filter(|i| i.is_none()).count();
                if missing > 0 {
                    let message = format!(
                        "{missing} of its {} points are not in the mesh of {} (trimmed away or \
                         outside the range there): open there",
                        idx.len(),
                        patches[p].0
                    );
                    let names = self.names(e, patches);
                    self.warnings.push(WeldWarning {
                        edge: Some(self.edges[e].id),
                        patches: names,
                        message,
                    });
                }
                found[e][j] = idx;
            }
            self.place_poles(p, mesh);
            mesh.max_deviation += self.offset(p);
            mesh.tolerance = self.tol;
        }
        found
    }

    /// Every vertex of patch `p`'s mesh at one of its welded poles (an edge collapsed to a
    /// point: refinement may put vertices on it that the polyline lacks) takes the pole's
    /// shared position.
    fn place_poles(&self, p: usize, mesh: &mut Mesh) {
        let eps = 1e-9 * self.patches[p].surface().model_size();
        let uses: Vec<(usize, usize)> =
            self.uses_of(p).filter(|&(e, _)| self.collapsed[e]).collect();
        for (e, j) in uses {
            let own = self.lines[e][0].p[j];
            let shared = self.shared(e, 0).to_array();
            for q in &mut mesh.positions {
                if glam::DVec3::from(*q).distance(own) <= eps {
                    *q = shared;
                }
            }
        }
    }

    /// The orientation constraints of the welded edges with two uses.
    fn constraints(
        &mut self,
        patches: &[(&str, &Patch)],
        meshes: &[Mesh],
        found: &[Vec<Vec<Option<u32>>>],
    ) -> Vec<Constraint> {
        let directed: Vec<_> = meshes.iter().map(orient::directed_edges).collect();
        let mut out = Vec::new();
        for (e, edge) in self.edges.iter().enumerate() {
            if !self.welded[e] || edge.uses.len() != 2 {
                continue;
            }
            let (a, b) = (edge.uses[0].patch, edge.uses[1].patch);
            let da = orient::runs_forward(&directed[a], &found[e][0]);
            let db = orient::runs_forward(&directed[b], &found[e][1]);
            let (Some(da), Some(db)) = (da, db) else { continue };
            if a != b {
                out.push(Constraint { a, b, differ: da == db, edge: edge.id });
            } else if da == db {
                let message = "both uses run through the patch the same way: it cannot be \
                               oriented consistently there"
                    .to_string();
                let names = self.names(e, patches);
                self.warnings.push(WeldWarning { edge: Some(edge.id), patches: names, message });
            }
        }
        out
    }

    /// Warnings for edges whose uses disagree by more than the tolerance.
    fn disagreements(&mut self, patches: &[(&str, &Patch)]) {
        for e in 0..self.edges.len() {
            let d = self.lines[e].iter().map(spread).fold(0.0, f64::max);
            if d <= self.tol {
                continue;
            }
            let message = if self.welded[e] {
                format!(
                    "its uses are up to {d:.3e} apart (tolerance {:.3e}): welded at their mean, \
                     up to {:.3e} off their surfaces",
                    self.tol,
                    0.5 * d
                )
            } else {
                format!(
                    "its uses are up to {d:.3e} apart (tolerance {:.3e}), too far to be one \
                     edge: not welded (open there, except where its ends are model vertices of \
                     welded edges)",
                    self.tol
                )
            };
            let names = self.names(e, patches);
            self.warnings.push(WeldWarning {
                edge: Some(self.edges[e].id),
                patches: names,
                message,
            });
        }
    }

    /// The merged, welded, oriented mesh and everything found on the way.
    pub(super) fn assemble(
        mut self,
        patches: &[(&str, &Patch)],
        mut meshes: Vec<Mesh>,
    ) -> SceneTessellation {
        self.disagreements(patches);
        let found = self.place(patches, &mut meshes);
        let constraints = self.constraints(patches, &meshes, &found);
        let parts: Vec<(&str, &Mesh)> = patches.iter().map(|p| p.0).zip(&meshes).collect();
        let mut mesh = SceneMesh::merge(&parts);
        let index = position_index(&mesh.mesh);
        let welded: Vec<bool> =
            (0..patches.len()).map(|p| self.uses_of(p).next().is_some()).collect();
        let (flipped, conflicts) =
            orient::flips(&welded, &mesh.mesh, &mesh.triangle_patch, &index, &constraints);
        for id in conflicts {
            let message = "its faces cannot all be oriented one way (a one-sided surface, or \
                           faces whose uses of this edge contradict the others)"
                .to_string();
            let e = self.edges.iter().position(|e| e.id == id).unwrap_or(0);
            let names = self.names(e, patches);
            self.warnings.push(WeldWarning { edge: Some(id), patches: names, message });
        }
        flip(&mut mesh, &meshes, &flipped);
        if let Some((ps, message)) = self.pending_unfinished.take() {
            let names = ps.iter().map(|&p| patches[p].0.to_string()).collect();
            self.warnings.push(WeldWarning { edge: None, patches: names, message });
        }
        let topology = position_topology(&mesh.mesh);
        let deviations = meshes.iter().map(|m| m.max_deviation).collect();
        SceneTessellation {
            mesh,
            topology,
            flipped,
            deviations,
            warnings: self.warnings,
            stats: self.stats,
        }
    }
}

/// Reverses the triangles and normals of the flipped patches.
fn flip(mesh: &mut SceneMesh, parts: &[Mesh], flipped: &[bool]) {
    let (mut v0, mut t0) = (0usize, 0usize);
    for (part, &f) in parts.iter().zip(flipped) {
        let (nv, nt) = (part.positions.len(), part.triangle_count());
        if f {
            for n in &mut mesh.mesh.normals[v0..v0 + nv] {
                *n = n.map(|x| -x);
            }
            for t in mesh.mesh.indices[3 * t0..3 * (t0 + nt)].chunks_exact_mut(3) {
                t.swap(1, 2);
            }
        }
        v0 += nv;
        t0 += nt;
    }
}
