//! Wavefront OBJ: `v`, `vt`, `vn` per vertex and `f a/a/a b/b/b c/c/c` per triangle (1-based).

use std::fmt::Write;

use crate::mesh::Mesh;

/// The mesh as OBJ text (full f64 precision).
#[must_use]
pub fn to_obj(mesh: &Mesh) -> String {
    let mut out = String::with_capacity(64 + mesh.positions.len() * 160 + mesh.indices.len() * 12);
    out.push_str("# nurbs-patch mesh\n");
    for p in &mesh.positions {
        let _ = writeln!(out, "v {:?} {:?} {:?}", p[0], p[1], p[2]);
    }
    for t in &mesh.uvs {
        let _ = writeln!(out, "vt {:?} {:?}", t[0], t[1]);
    }
    for n in &mesh.normals {
        let _ = writeln!(out, "vn {:?} {:?} {:?}", n[0], n[1], n[2]);
    }
    for f in mesh.indices.chunks_exact(3) {
        let (a, b, c) = (f[0] + 1, f[1] + 1, f[2] + 1);
        let _ = writeln!(out, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}");
    }
    out
}
