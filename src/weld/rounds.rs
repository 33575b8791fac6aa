//! Model vertices, each patch's prescribed boundaries, and the rounds of meshing.

use std::collections::BTreeSet;
use std::sync::Mutex;

use glam::DVec3;

use super::{
    parallel, polyline, BoundarySplit, Element, Mesh, PatchUses, Prescribed, TessellateError,
    Welds, MAX_ROUNDS,
};
use crate::model::Patch;
use crate::tessellate::{mesh_resumable, Resumable, TessellateOptions};

/// Rounds in which refinement may split welded boundaries; later rounds lock them (interior
/// points only), so the rounds end.
const FREE_ROUNDS: usize = 2;

/// A union-find over edge ends (`2 * edge + end`).
struct UnionFind(Vec<usize>);

impl UnionFind {
    fn find(&mut self, mut x: usize) -> usize {
        while self.0[x] != x {
            self.0[x] = self.0[self.0[x]];
            x = self.0[x];
        }
        x
    }
    fn union(&mut self, a: usize, b: usize) {
        let (a, b) = (self.find(a), self.find(b));
        // The smaller root wins, so the classes do not depend on the order of the unions.
        if a != b {
            self.0[a.max(b)] = a.min(b);
        }
    }
}

impl<'a> Welds<'a> {
    /// Which welded edge and use each curve and side of each patch is.
    pub(super) fn index_uses(&mut self) {
        self.at = self
            .patches
            .iter()
            .map(|p| PatchUses {
                curves: vec![None; p.loops().iter().map(|l| l.curves().len()).sum()],
                sides: [None; 4],
            })
            .collect();
        for (e, edge) in self.edges.iter().enumerate() {
            if !self.welded[e] {
                continue;
            }
            for (j, u) in edge.uses.iter().enumerate() {
                let at = &mut self.at[u.patch];
                match u.element {
                    Element::Curve { flat, .. } => at.curves[flat] = Some((e, j)),
                    Element::Side(s) => at.sides[s] = Some((e, j)),
                }
            }
        }
    }

    /// The edge end (0 start, 1 end) where use `(e, j)` has its parameter's `hi` end (`hi`) or
    /// its `lo` end.
    fn end_at(&self, (e, j): (usize, usize), hi: bool) -> usize {
        2 * e + usize::from(hi != self.edges[e].uses[j].reversed)
    }

    /// Joins the welded edges' ends into model vertices where consecutive welded curves of a
    /// loop meet or two welded sides meet at a corner; each model vertex's position is the mean
    /// of all its uses' points.
    pub(super) fn join_vertices(&mut self) {
        self.index_uses();
        let mut uf = UnionFind((0..2 * self.edges.len()).collect());
        for (p, patch) in self.patches.iter().enumerate() {
            let at = &self.at[p];
            let mut first = 0;
            for l in patch.loops() {
                let n = l.curves().len();
                for c in 0..n {
                    let next = first + (c + 1) % n;
                    if let (Some(a), Some(b)) = (at.curves[first + c], at.curves[next]) {
                        uf.union(self.end_at(a, true), self.end_at(b, false));
                    }
                }
                first += n;
            }
            // Corners: (umin, vmin), (umax, vmin), (umin, vmax), (umax, vmax).
            for (s, hs, t, ht) in
                [(0, false, 2, false), (1, false, 2, true), (0, true, 3, false), (1, true, 3, true)]
            {
                if let (Some(a), Some(b)) = (at.sides[s], at.sides[t]) {
                    uf.union(self.end_at(a, hs), self.end_at(b, ht));
                }
            }
        }
        // A pole's edge starts and ends at its one point.
        for e in (0..self.edges.len()).filter(|&e| self.collapsed[e]) {
            uf.union(2 * e, 2 * e + 1);
        }
        let mut class_of_root = vec![usize::MAX; 2 * self.edges.len()];
        let mut members: Vec<Vec<usize>> = Vec::new();
        for x in 0..2 * self.edges.len() {
            let r = uf.find(x);
            if class_of_root[r] == usize::MAX {
                class_of_root[r] = members.len();
                members.push(Vec::new());
            }
            members[class_of_root[r]].push(x);
        }
        self.class_of = (0..self.edges.len())
            .map(|e| [0, 1].map(|k| class_of_root[uf.find(2 * e + k)]))
            .collect();
        self.class_pos = members
            .iter()
            .map(|m| {
                polyline::mean(m.iter().flat_map(|&x| {
                    let line = &self.lines[x / 2];
                    let v = if x % 2 == 0 { &line[0] } else { &line[line.len() - 1] };
                    v.p.iter().copied()
                }))
            })
            .collect();
    }

    /// The shared position of vertex `k` of edge `e`.
    pub(super) fn shared(&self, e: usize, k: usize) -> DVec3 {
        let line = &self.lines[e];
        if k == 0 || self.collapsed[e] {
            self.class_pos[self.class_of[e][0]]
        } else if k + 1 == line.len() {
            self.class_pos[self.class_of[e][1]]
        } else {
            polyline::mean(line[k].p.iter().copied())
        }
    }

    /// Every welded use of patch `p`: (edge, use).
    pub(super) fn uses_of(&self, p: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        let at = &self.at[p];
        at.curves.iter().chain(at.sides.iter()).filter_map(|x| *x)
    }

    /// How far patch `p`'s welded vertices move: the largest distance of a shared position from
    /// the patch's own point.
    pub(super) fn offset(&self, p: usize) -> f64 {
        let mut d = 0.0f64;
        for (e, j) in self.uses_of(p) {
            for k in 0..self.lines[e].len() {
                d = d.max(self.lines[e][k].p[j].distance(self.shared(e, k)));
            }
        }
        d
    }

    /// The tolerance patch `p` is meshed to: `T` less twice its offset, at least `T / 2`.
    fn patch_tolerance(&self, p: usize) -> f64 {
        (self.tol - 2.0 * self.offset(p)).max(0.5 * self.tol)
    }

    /// The boundaries patch `p` is meshed with.
    fn prescription(&self, p: usize, locked: bool) -> Prescribed {
        let params = |(e, j): (usize, usize)| {
            let mut ts: Vec<f64> = self.lines[e].iter().map(|v| v.t[j]).collect();
            if self.edges[e].uses[j].reversed {
                ts.reverse();
            }
            ts
        };
        let at = &self.at[p];
        Prescribed {
            curves: at.curves.iter().map(|u| u.map(params)).collect(),
            sides: at.sides.map(|u| u.map(params)),
            locked,
        }
    }

    /// Which edge, use and parameter a split of patch `p` is on, if on a welded one.
    fn split_use(&self, p: usize, s: BoundarySplit) -> Option<(usize, usize, f64)> {
        let at = &self.at[p];
        match s {
            BoundarySplit::Curve { curve, t } => {
                at.curves.get(curve).copied().flatten().map(|(e, j)| (e, j, t))
            }
            BoundarySplit::Side { side, s } => at.sides[side].map(|(e, j)| (e, j, s)),
        }
    }

    /// Adds the split to the edge's polyline; the patches of the edge's other uses need meshing
    /// again (added to `dirty`).
    fn add_split(&mut self, (e, j, t): (usize, usize, f64), dirty: &mut BTreeSet<usize>) -> bool {
        let mut line = std::mem::take(&mut self.lines[e]);
        let added = polyline::insert_at(&self.ctx(e), &mut line, j, t).is_some();
        self.lines[e] = line;
        if added {
            for (i, u) in self.edges[e].uses.iter().enumerate() {
                if i != j {
                    dirty.insert(u.patch);
                }
            }
        }
        added
    }

    /// Meshes every patch, then again the patches whose welded edges another use split, until
    /// none is split (at most [`MAX_ROUNDS`]): a patch's refinement is resumed with the new
    /// points where it can be, else meshed again. The meshes in patch order, or the first patch
    /// that failed.
    pub(super) fn mesh_rounds(
        &mut self,
        threads: usize,
    ) -> Result<Vec<Mesh>, (usize, TessellateError)> {
        let n = self.patches.len();
        let mut meshes: Vec<Option<Mesh>> = vec![None; n];
        let mut used = vec![0.0; n];
        let mut dirty: Vec<usize> = (0..n).collect();
        let mut states: Vec<Option<Resumable<'a>>> = (0..n).map(|_| None).collect();
        for round in 1..=MAX_ROUNDS {
            self.stats.rounds = round;
            for &p in &dirty {
                self.tol_p[p] = self.patch_tolerance(p);
            }
            let jobs: Vec<Job<'a>> = dirty
                .iter()
                .map(|&p| {
                    let state = states[p].take();
                    let pr = self.prescription(p, round > FREE_ROUNDS);
                    Job { p, pr, tol: self.tol_p[p], state: Mutex::new(state) }
                })
                .collect();
            let results =
                parallel::map(&jobs, threads, |job| job.run(self.patches[job.p], &self.opts));
            self.stats.tessellations += jobs.len();
            let mut next = BTreeSet::new();
            for (job, (r, state, resumed)) in jobs.iter().zip(results) {
                let p = &job.p;
                let (mesh, splits) = r.map_err(|e| (*p, e))?;
                states[*p] = state;
                self.stats.resumed += usize::from(resumed);
                let missed = self.missed_splits(*p, &mesh);
                meshes[*p] = Some(mesh);
                used[*p] = self.tol_p[*p];
                for s in splits {
                    if let Some(at) = self.split_use(*p, s) {
                        self.add_split(at, &mut next);
                    }
                }
                // Whatever else put a vertex on a welded edge: the patch itself is meshed
                // again too, so its vertex there is the shared one.
                for at in missed {
                    if self.add_split(at, &mut next) {
                        next.insert(*p);
                    }
                }
            }
            // A patch whose welded vertices now move further than its mesh allows.
            for p in 0..n {
                let need = self.patch_tolerance(p);
                if used[p] + self.offset(p) > self.tol && need < used[p] {
                    next.insert(p);
                }
            }
            if next.is_empty() {
                break;
            }
            if round == MAX_ROUNDS {
                self.unfinished(&next);
            }
            dirty = next.into_iter().collect();
        }
        Ok(meshes.into_iter().map(Option::unwrap_or_default).collect())
    }

    fn unfinished(&mut self, patches: &BTreeSet<usize>) {
        let message = format!(
            "welded edges were still being split after {MAX_ROUNDS} rounds of meshing: where a \
             patch's last split is missing in another, the mesh stays open"
        );
        self.pending_unfinished = Some((patches.iter().copied().collect(), message));
    }
}

/// One patch to mesh in a round: its prescription and tolerance, and its refinement so far.
struct Job<'a> {
    p: usize,
    pr: Prescribed,
    tol: f64,
    state: Mutex<Option<Resumable<'a>>>,
}

/// What a job gives: the mesh and its boundary splits, the refinement to resume next, and
/// whether this one was resumed.
type JobResult<'a> =
    (Result<(Mesh, Vec<BoundarySplit>), TessellateError>, Option<Resumable<'a>>, bool);

impl<'a> Job<'a> {
    /// Resumes the patch's refinement with the prescription, or (when there is none or it
    /// cannot be resumed) meshes the patch afresh.
    fn run(&self, patch: &'a Patch, opts: &TessellateOptions) -> JobResult<'a> {
        let state = self.state.lock().ok().and_then(|mut s| s.take());
        if let Some(mut st) = state {
            let r = st.resume(&self.pr, self.tol);
            if let Some(Ok(meshed)) = r {
                return (Ok(meshed), Some(st), true);
            }
        }
        match mesh_resumable(patch, self.tol, opts, &self.pr) {
            Ok((meshed, st)) => (Ok(meshed), Some(st), false),
            Err(e) => (Err(e), None, false),
        }
    }
}
