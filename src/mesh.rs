//! The triangle mesh produced by [`crate::tessellate()`], and its invariant checker.
//!
//! Conventions (docs/FORMAT.md D7): triangles wind counter-clockwise in (u, v); normals are the
//! exact unit surface normals `dS/du x dS/dv` at each vertex, so they agree with the triangles'
//! geometric normals; uvs are in the patch's own parameter units; indices are `u32`.

use std::collections::HashMap;

use glam::{DVec2, DVec3};

use crate::model::Interval;
use crate::trim::merge_epsilon;

mod topology;
pub use topology::{position_index, position_topology, Topology};

/// The relative area [`Mesh::check`] calls zero: `1e-14` of the active range's uv area, or of
/// `size^2` in 3D.
pub const ZERO_AREA: f64 = 1e-14;

/// An indexed triangle mesh with exact surface points, normals and uvs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions `S(u, v)` (model units).
    pub positions: Vec<[f64; 3]>,
    /// Unit surface normals at the vertices.
    pub normals: Vec<[f64; 3]>,
    /// Vertex parameters `(u, v)`, in the patch's parameter units.
    pub uvs: Vec<[f64; 2]>,
    /// Three vertex indices per triangle, counter-clockwise in (u, v).
    pub indices: Vec<u32>,
    /// The largest deviation between the mesh and the surface measured by the tessellator
    /// (model units; see [`crate::tessellate`'s tolerance section](mod@crate::tessellate)).
    pub max_deviation: f64,
    /// The tolerance the mesh was made for (model units).
    pub tolerance: f64,
    /// The patch's active range `[[umin, vmin], [umax, vmax]]` (all zero when unknown: then
    /// [`Mesh::check`] uses the uvs' bounding box).
    pub range: [[f64; 2]; 2],
    /// The diagonal of the surface's control-point box, the size `check` measures 3D areas
    /// against (0 when unknown: then the positions' bounding-box diagonal).
    pub size: f64,
    /// The tessellator's certified deviation of each triangle (model units, one per triangle in
    /// the order of `indices.chunks(3)`; `max_deviation` is their maximum): an upper bound of
    /// the distance between the triangle and the surface at the same (u, v), with the trim-edge
    /// error of its loop edges where refinement measured one. Empty when unknown (a mesh not
    /// made by [`crate::tessellate()`], or merged from several patches).
    pub deviations: Vec<f64>,
}

/// A broken mesh invariant, found by [`Mesh::check`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum MeshDefect {
    /// Array lengths disagree, or an index is out of range.
    Shape(String),
    /// A number is NaN or infinite.
    NotFinite,
    /// A triangle repeats a vertex or has zero or negative (clockwise) area in (u, v).
    Degenerate {
        /// Triangle index.
        triangle: usize,
    },
    /// A triangle with next to no area (see [`Mesh::check`]): in (u, v) at most
    /// [`ZERO_AREA`] of the active range's area, or in 3D at most `ZERO_AREA * size^2` without
    /// an edge on a collapsed edge of the surface (a pole or an apex, where a zero 3D length is
    /// real). Renderers get NaN or arbitrary face normals from such triangles.
    ZeroArea {
        /// Triangle index.
        triangle: usize,
        /// Whether the 3D area is the one that vanishes (the uv area is not).
        in_3d: bool,
    },
    /// Two vertices closer in (u, v) than the merge distance
    /// ([`crate::tessellate::merge_epsilon`] of each range direction): they should be one.
    CloseVertices {
        /// The smaller vertex index.
        a: u32,
        /// The larger vertex index.
        b: u32,
    },
    /// Two triangles have the same three vertices.
    Duplicate {
        /// Triangle index of the second one.
        triangle: usize,
    },
    /// An edge is used by more than two triangles, or twice in the same direction.
    NonManifold {
        /// The edge's vertex indices.
        edge: (u32, u32),
    },
    /// A normal is not of unit length.
    NormalNotUnit {
        /// Vertex index.
        vertex: usize,
    },
    /// A triangle's geometric normal points away from all three of its vertex normals.
    NormalDisagrees {
        /// Triangle index.
        triangle: usize,
    },
}

impl Mesh {
    /// The number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The number of vertices.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The triangle `k`'s vertex indices.
    #[must_use]
    pub fn triangle(&self, k: usize) -> [u32; 3] {
        [self.indices[3 * k], self.indices[3 * k + 1], self.indices[3 * k + 2]]
    }

    /// The total area in (u, v).
    #[must_use]
    pub fn uv_area(&self) -> f64 {
        (0..self.triangle_count())
            .map(|k| {
                let [a, b, c] = self.triangle(k).map(|i| DVec2::from(self.uvs[i as usize]));
                0.5 * (b - a).perp_dot(c - a)
            })
            .sum()
    }

    /// The total 3D area.
    #[must_use]
    pub fn area(&self) -> f64 {
        (0..self.triangle_count())
            .map(|k| {
                let [a, b, c] = self.triangle(k).map(|i| DVec3::from(self.positions[i as usize]));
                0.5 * (b - a).cross(c - a).length()
            })
            .sum()
    }

    /// The active range `(u, v)` for the checks: [`Mesh::range`], or the uvs' bounding box
    /// when that is unknown (all zero).
    fn check_range(&self) -> (Interval, Interval) {
        let [lo, hi] = self.range;
        if lo[0] < hi[0] && lo[1] < hi[1] {
            return (Interval { min: lo[0], max: hi[0] }, Interval { min: lo[1], max: hi[1] });
        }
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for p in &self.uvs {
            lo = lo.min(DVec2::from(*p));
            hi = hi.max(DVec2::from(*p));
        }
        (Interval { min: lo.x, max: hi.x }, Interval { min: lo.y, max: hi.y })
    }

    /// The 3D size for the checks: [`Mesh::size`], or the positions' bounding-box diagonal.
    fn check_size(&self) -> f64 {
        if self.size > 0.0 {
            return self.size;
        }
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for p in &self.positions {
            lo = lo.min(DVec3::from(*p));
            hi = hi.max(DVec3::from(*p));
        }
        if lo.x <= hi.x {
            lo.distance(hi)
        } else {
            0.0
        }
    }

    /// Checks the mesh invariants: consistent array lengths, finite numbers, no degenerate,
    /// zero-area or duplicate triangles, counter-clockwise in (u, v), every edge in at most two
    /// triangles (in opposite directions), no two vertices closer than the merge distance in
    /// (u, v) (when [`Mesh::range`] is known: a mesh merged from several patches may repeat
    /// uvs), unit normals agreeing with the triangles' orientation (for triangles with a
    /// non-zero 3D area). Returns every defect found.
    ///
    /// Zero area ([`MeshDefect::ZeroArea`]): a uv area at most [`ZERO_AREA`] times the active
    /// range's area, or a 3D area at most `ZERO_AREA * size^2` unless one of the triangle's
    /// edges lies on a collapsed edge of the surface (both ends on the same side of the range,
    /// at the same 3D point up to `1e-12 * size`: a pole or an apex). [`Mesh::range`] and
    /// [`Mesh::size`] give the range and the size (the bounding boxes of the uvs and the
    /// positions when they are zero).
    #[must_use]
    pub fn check(&self) -> Vec<MeshDefect> {
        let mut out = Vec::new();
        let n = self.positions.len();
        if self.normals.len() != n || self.uvs.len() != n || self.indices.len() % 3 != 0 {
            out.push(MeshDefect::Shape(format!(
                "{} positions, {} normals, {} uvs, {} indices",
                n,
                self.normals.len(),
                self.uvs.len(),
                self.indices.len()
            )));
            return out;
        }
        if let Some(&i) = self.indices.iter().find(|&&i| i as usize >= n) {
            out.push(MeshDefect::Shape(format!("index {i} out of range (only {n} vertices)")));
            return out;
        }
        let finite =
            self.positions.iter().chain(&self.normals).all(|p| p.iter().all(|x| x.is_finite()))
                && self.uvs.iter().all(|p| p.iter().all(|x| x.is_finite()))
                && self.max_deviation.is_finite();
        if !finite {
            out.push(MeshDefect::NotFinite);
        }
        for (k, nm) in self.normals.iter().enumerate() {
            if (DVec3::from(*nm).length() - 1.0).abs() > 1e-9 {
                out.push(MeshDefect::NormalNotUnit { vertex: k });
            }
        }
        self.check_triangles(&mut out);
        // Only with a known range: a merged mesh of several patches may repeat uvs.
        if finite && self.range != [[0.0; 2]; 2] {
            self.check_close_vertices(&mut out);
        }
        out
    }

    /// The per-triangle checks of [`Mesh::check`].
    fn check_triangles(&self, out: &mut Vec<MeshDefect>) {
        let (ur, vr) = self.check_range();
        let min_uv_area = ZERO_AREA * ur.length() * vr.length();
        let flat = ZeroArea3d::new(ur, vr, self.check_size());
        let mut seen: HashMap<[u32; 3], usize> = HashMap::new();
        let mut edges: HashMap<(u32, u32), u32> = HashMap::new();
        for k in 0..self.triangle_count() {
            let t = self.triangle(k);
            let [a, b, c] = t.map(|i| DVec2::from(self.uvs[i as usize]));
            let uv2 = (b - a).perp_dot(c - a);
            if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] || !(uv2 > 0.0) {
                out.push(MeshDefect::Degenerate { triangle: k });
            } else if 0.5 * uv2 <= min_uv_area {
                out.push(MeshDefect::ZeroArea { triangle: k, in_3d: false });
            }
            let mut key = t;
            key.sort_unstable();
            if seen.insert(key, k).is_some() {
                out.push(MeshDefect::Duplicate { triangle: k });
            }
            for j in 0..3 {
                let (x, y) = (t[j], t[(j + 1) % 3]);
                let c = edges.entry((x, y)).or_insert(0);
                *c += 1;
                if *c > 1 || edges.get(&(y, x)).is_some_and(|&m| m > 1) {
                    out.push(MeshDefect::NonManifold { edge: (x, y) });
                }
            }
            let pts = t.map(|i| DVec3::from(self.positions[i as usize]));
            let [p, q, r] = pts;
            let g = (q - p).cross(r - p);
            if uv2 > 0.0 && 0.5 * uv2 > min_uv_area && flat.is_zero([a, b, c], pts) {
                out.push(MeshDefect::ZeroArea { triangle: k, in_3d: true });
            }
            if g.length() > 1e-12 * (q - p).length().max((r - p).length()).powi(2) {
                // At a crease the vertex normal is the span above's (D8), so only require that
                // the triangle agrees with one of its vertex normals.
                if t.iter().all(|&i| g.dot(DVec3::from(self.normals[i as usize])) <= 0.0) {
                    out.push(MeshDefect::NormalDisagrees { triangle: k });
                }
            }
        }
    }

    /// Vertex pairs of [`Mesh::check`] closer in (u, v) than the merge distance of both
    /// directions.
    fn check_close_vertices(&self, out: &mut Vec<MeshDefect>) {
        let pairs = self.close_vertex_pairs();
        out.extend(pairs.into_iter().map(|(a, b)| MeshDefect::CloseVertices { a, b }));
    }

    /// The vertex pairs `(a, b)`, `a < b`, closer in (u, v) than the merge distance of both
    /// directions (a sweep over the vertices sorted by u).
    pub(crate) fn close_vertex_pairs(&self) -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        let (ur, vr) = self.check_range();
        let (eu, ev) = (merge_epsilon(ur), merge_epsilon(vr));
        let mut order: Vec<u32> = (0..self.uvs.len() as u32).collect();
        // The crate's shared sort: the tessellator runs this check too (the .wasm budget).
        crate::sort::indices_by(&mut order, &|i| self.uvs[i as usize][0]);
        for (k, &i) in order.iter().enumerate() {
            let a = self.uvs[i as usize];
            for &j in &order[k + 1..] {
                let b = self.uvs[j as usize];
                if b[0] - a[0] > eu {
                    break;
                }
                if (b[1] - a[1]).abs() <= ev {
                    out.push((i.min(j), i.max(j)));
                }
            }
        }
        out
    }
}

/// The rule of [`MeshDefect::ZeroArea`] in 3D, shared by [`Mesh::check`] and the tessellator
/// (which leaves such triangles out, docs/FORMAT.md "Tessellation"): a 3D area at most
/// `ZERO_AREA * size^2`, unless an edge of the triangle lies on a collapsed edge of the surface
/// (both ends on the same side of the range at the same 3D point up to `1e-12 * size`).
pub(crate) struct ZeroArea3d {
    ur: Interval,
    vr: Interval,
    size: f64,
}

impl ZeroArea3d {
    pub(crate) fn new(ur: Interval, vr: Interval, size: f64) -> Self {
        ZeroArea3d { ur, vr, size }
    }

    /// Whether the triangle with parameter corners `uv` and 3D corners `p` has zero 3D area.
    pub(crate) fn is_zero(&self, uv: [DVec2; 3], p: [DVec3; 3]) -> bool {
        let (ur, vr) = (self.ur, self.vr);
        let on_one_side = |a: DVec2, b: DVec2| {
            (a.x == b.x && (a.x == ur.min || a.x == ur.max))
                || (a.y == b.y && (a.y == vr.min || a.y == vr.max))
        };
        let collapsed = (0..3).any(|j| {
            let i = (j + 1) % 3;
            on_one_side(uv[j], uv[i]) && p[j].distance(p[i]) <= 1e-12 * self.size
        });
        0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length() <= ZERO_AREA * self.size * self.size
            && !collapsed
    }
}
