//! Shared by the tessellation examples (`tess_loop`, `tess_angles`).

/// Smallest 3D angle (degrees) and the share of triangles with an angle below 20 degrees.
pub fn angles(mesh: &nurbs_patch::Mesh) -> (f64, f64) {
    let mut min = 180.0f64;
    let mut below = 0usize;
    for t in mesh.indices.chunks_exact(3) {
        let p = [t[0], t[1], t[2]].map(|i| glam::DVec3::from(mesh.positions[i as usize]));
        let mut m = 180.0f64;
        for k in 0..3 {
            let (a, b) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
            m = m.min(a.angle_between(b).to_degrees());
        }
        min = min.min(m);
        below += usize::from(m < 20.0);
    }
    (min, below as f64 / (mesh.indices.len() / 3).max(1) as f64)
}
