//! `nurbs-patch mesh FILE [--from FORMAT] [--patch NAME] [--split] [--tolerance T] [--max-edge L]
//! [--max-triangles N] [--min-angle DEG] [--format json|obj|glb|stl] [--no-weld] [--threads N]
//! [--merge-vertices] -o OUT`
//!
//! A scene is meshed into one merged mesh, welded along the model edges its stitching ids name
//! ([`nurbs_patch::weld`]), with each triangle's patch and the patches' names where the format
//! can hold them, or one file per patch with `--split`.

use std::process::ExitCode;
use std::time::Instant;

use nurbs_patch::export::Format;
use nurbs_patch::scene::Scene;
use nurbs_patch::weld::{scene_tolerance, tessellate_patches, SceneOptions, SceneTessellation};
use nurbs_patch::{tessellate, Mesh, Patch, TessellateOptions};

use super::common::{self, EXIT_INVALID, EXIT_USAGE};

/// Arguments of `mesh`.
#[derive(clap::Args)]
#[command(after_long_help = "\
Scenes: every valid patch is meshed with the same options (the default tolerance is 1e-3 of the
whole scene's control-point bounding-box diagonal) into one mesh: JSON adds \"triangle_patch\"
(each triangle's patch index) and \"patches\" (the names); OBJ groups each patch's faces under
`o NAME`; GLB lists the names and triangle ranges in the mesh's extras; STL holds the triangles
only. With --split, -o is a directory and each patch goes to DIR/NAME.FORMAT (--format, default
json). Invalid patches are reported and left out (exit 1).

Welding (docs/FORMAT.md \"Stitching\"): boundaries with the same edge id (trimcurves.edgeid,
stitch.edgeid) are sampled once, so every patch along a model edge gets bitwise the same vertex
positions there and the merged mesh has no crack (a closed solid has 0 open edges); faces whose
dS/du x dS/dv points into the model are flipped. Each patch keeps its own normals and uvs (a crease
has two). The summary gives the open edges of the mesh merged by position; uses of an edge that
disagree by more than the tolerance are warned about. --no-weld meshes each patch on its own.
--merge-vertices writes the vertices at one position as one (averaged normal, first uv): a welded
closed model is then one closed mesh by index (every edge in two triangles), as 3D printing and
booleans want it.")]
pub struct Args {
    /// The patch or scene file (`-` reads stdin).
    patch: String,
    /// The file's format: json, nsi, rib, obj or usda (default: from the extension, else json).
    #[arg(long, value_name = "FORMAT")]
    from: Option<String>,
    /// Mesh only the scene's patch with this name.
    #[arg(long = "patch", value_name = "NAME")]
    name: Option<String>,
    /// One mesh file per patch: -o names a directory.
    #[arg(long)]
    split: bool,
    /// Largest distance between mesh and surface, in model units (default: 1e-3 of the control
    /// points' bounding-box diagonal).
    #[arg(long, allow_negative_numbers = true)]
    tolerance: Option<f64>,
    /// Longest allowed triangle edge in 3D, in model units.
    #[arg(long = "max-edge", allow_negative_numbers = true)]
    max_edge: Option<f64>,
    /// Smallest 3D angle (degrees, 0..=30; others are refused) refinement aims for where the
    /// tolerance allows; 0 turns shape refinement off (fewest triangles).
    #[arg(long = "min-angle", allow_negative_numbers = true, default_value_t = TessellateOptions::DEFAULT_MIN_ANGLE)]
    min_angle: f64,
    /// Fail instead of making more triangles than this.
    #[arg(long = "max-triangles", default_value_t = TessellateOptions::DEFAULT_MAX_TRIANGLES)]
    max_triangles: usize,
    /// Output format: json, obj, glb or stl (default: from the output file's extension).
    #[arg(long)]
    format: Option<String>,
    /// Output file (`-` writes to stdout).
    #[arg(short = 'o', long = "output")]
    output: String,
    /// Scenes: mesh every patch on its own (no welding of boundaries with equal edge ids).
    #[arg(long = "no-weld")]
    no_weld: bool,
    /// Scenes: threads to mesh patches on (0: every core). The mesh is the same for any count.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Scenes: make the vertices at one position one vertex (a welded closed model is then one
    /// closed mesh by index; normals are averaged there, a seam keeps one uv).
    #[arg(long = "merge-vertices", conflicts_with = "split")]
    merge_vertices: bool,
}

pub fn run(args: Args) -> ExitCode {
    let format = match output_format(&args) {
        Ok(f) => f,
        Err(code) => return code,
    };
    // A bad option value is bad usage (exit 2), found before the patch is read.
    if let Err(e) = options(&args, None).check() {
        shout!("error: {}", common::tessellate_message(&e));
        return ExitCode::from(EXIT_USAGE);
    }
    let scene = match common::load_scene(&args.patch, args.from.as_deref()) {
        Ok(s) => s,
        Err(code) => return code,
    };
    if (common::is_lone_patch(&scene) || args.name.is_some()) && !args.split {
        let patch = match common::one_of(&scene, &args.patch, args.name.as_deref()) {
            Ok(p) => p,
            Err(code) => return code,
        };
        return mesh_one(&args, &patch, format);
    }
    let (valid, all_valid) = common::validate_scene(&scene);
    let code = if args.split {
        write_split(&args, &valid, format)
    } else {
        write_merged(&args, &scene, &valid, format)
    };
    match code {
        Ok(()) if all_valid => ExitCode::SUCCESS,
        Ok(()) => {
            let n = scene.patches.len() - valid.len();
            shout!(
                "note: {n} invalid patch{} left out (see the errors above)",
                if n == 1 { "" } else { "es" }
            );
            ExitCode::from(EXIT_INVALID)
        }
        Err(code) => code,
    }
}

/// The mesh format: --format, else the output's extension (json for stdout and --split).
fn output_format(args: &Args) -> Result<Format, ExitCode> {
    match &args.format {
        Some(f) => Format::from_name(f).ok_or_else(|| {
            shout!("error: --format: unknown format {f:?}; use json, obj, glb or stl");
            ExitCode::from(EXIT_USAGE)
        }),
        None if args.split || args.output == "-" => Ok(Format::Json),
        None => {
            let ext = std::path::Path::new(&args.output).extension().and_then(|e| e.to_str());
            ext.and_then(Format::from_name).ok_or_else(|| {
                shout!(
                    "error: --format: cannot tell the format from {:?}; give --format json|obj|glb|stl",
                    args.output
                );
                ExitCode::from(EXIT_USAGE)
            })
        }
    }
}

/// The tessellation options; `default_tolerance` when --tolerance is not given (`None`: each
/// patch's own default).
fn options(args: &Args, default_tolerance: Option<f64>) -> TessellateOptions {
    let mut opts = TessellateOptions::DEFAULT
        .with_max_triangles(args.max_triangles)
        .with_min_angle(args.min_angle);
    if let Some(t) = args.tolerance.or(default_tolerance) {
        opts = opts.with_tolerance(t);
    }
    if let Some(l) = args.max_edge {
        opts = opts.with_max_edge(l);
    }
    opts
}

fn write_output(path: &str, bytes: &[u8]) -> Result<(), ExitCode> {
    common::write_output(path, bytes).map_err(|e| {
        shout!("error: {e}");
        ExitCode::from(EXIT_INVALID)
    })
}

fn summary(mesh: &Mesh, elapsed: f64, what: &str) {
    shout!(
        "{} vertices, {} triangles, max deviation {:.3e} (tolerance {:.3e}), {:.2} ms{what}",
        mesh.vertex_count(),
        mesh.triangle_count(),
        mesh.max_deviation,
        mesh.tolerance,
        elapsed * 1e3
    );
}

/// One patch, as before scenes.
fn mesh_one(args: &Args, patch: &Patch, format: Format) -> ExitCode {
    let opts = options(args, None);
    let start = Instant::now();
    let mesh = match tessellate(patch, &opts) {
        Ok(m) => m,
        Err(e) => {
            shout!("error: {}", common::tessellate_message(&e));
            return ExitCode::from(EXIT_INVALID);
        }
    };
    let elapsed = start.elapsed().as_secs_f64();
    if let Err(code) = write_output(&args.output, &format.encode(&mesh)) {
        return code;
    }
    summary(&mesh, elapsed, "");
    ExitCode::SUCCESS
}

/// Every valid patch meshed with one tolerance (the scene's default when --tolerance is not
/// given), welded unless --no-weld; the warnings printed.
fn mesh_all(args: &Args, valid: &[(String, Patch)]) -> Result<(SceneTessellation, f64), ExitCode> {
    let patches: Vec<(&str, &Patch)> = valid.iter().map(|(n, p)| (n.as_str(), p)).collect();
    let all: Vec<&Patch> = valid.iter().map(|(_, p)| p).collect();
    let opts = SceneOptions::DEFAULT
        .with_tessellate(options(args, Some(scene_tolerance(&all))))
        .with_weld(!args.no_weld)
        .with_threads(args.threads);
    let start = Instant::now();
    let t = tessellate_patches(&patches, &opts).map_err(|e| {
        let at = e.patch.as_deref().map(|p| format!("{p}: ")).unwrap_or_default();
        shout!("error: {at}{}", common::tessellate_message(&e.error));
        ExitCode::from(EXIT_INVALID)
    })?;
    let elapsed = start.elapsed().as_secs_f64();
    for w in &t.warnings {
        shout!("warning: {w}");
    }
    Ok((t, elapsed))
}

/// The scene's summary line: the mesh, its open edges, the worst patch, the time.
fn scene_summary(t: &SceneTessellation, elapsed: f64, what: &str) {
    let m = &t.mesh.mesh;
    let worst = t.deviations.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1));
    let worst = worst.map_or(String::new(), |(k, d)| format!("{d:.3e} ({})", t.mesh.patches[k]));
    let topo = &t.topology;
    let mut edges = format!("{} open edges", topo.open_edges.len());
    if topo.non_manifold_edges + topo.misoriented_edges > 0 {
        edges += &format!(
            ", {} non-manifold, {} misoriented",
            topo.non_manifold_edges, topo.misoriented_edges
        );
    }
    let welded = if t.stats.edges > 0 {
        format!(
            ", {} of {} edges welded ({} rounds, {} patch meshings, {} of them resumed)",
            t.stats.welded_edges,
            t.stats.edges,
            t.stats.rounds,
            t.stats.tessellations,
            t.stats.resumed
        )
    } else {
        String::new()
    };
    shout!(
        "{} vertices ({} positions), {} triangles, {edges}{welded}, max deviation {worst} \
         (tolerance {:.3e}), {:.2} ms{what}",
        m.vertex_count(),
        topo.positions,
        m.triangle_count(),
        m.tolerance,
        elapsed * 1e3
    );
}

fn write_merged(
    args: &Args,
    scene: &Scene,
    valid: &[(String, Patch)],
    format: Format,
) -> Result<(), ExitCode> {
    let (t, elapsed) = mesh_all(args, valid)?;
    let bytes = if args.merge_vertices {
        t.mesh.merge_positions().encode(format)
    } else {
        t.mesh.encode(format)
    };
    write_output(&args.output, &bytes)?;
    scene_summary(&t, elapsed, &format!(" ({} of {} patches)", valid.len(), scene.patches.len()));
    Ok(())
}

fn write_split(args: &Args, valid: &[(String, Patch)], format: Format) -> Result<(), ExitCode> {
    let (t, elapsed) = mesh_all(args, valid)?;
    let dir = std::path::Path::new(&args.output);
    if let Err(e) = std::fs::create_dir_all(dir) {
        shout!("error: cannot create the directory {}: {e}", args.output);
        return Err(ExitCode::from(EXIT_INVALID));
    }
    let ext = match format {
        Format::Obj => "obj",
        Format::Glb => "glb",
        Format::Stl => "stl",
        _ => "json",
    };
    let mut used = std::collections::HashSet::new();
    for (k, (name, _)) in valid.iter().enumerate() {
        let mesh = t.patch_mesh(k);
        let stem = file_stem(name, &mut used);
        let path = dir.join(format!("{stem}.{ext}"));
        write_output(&path.to_string_lossy(), &format.encode(&mesh))?;
        shout!("{}: {} triangles -> {}", name, mesh.triangle_count(), path.display());
    }
    scene_summary(&t, elapsed, &format!(" in {} files", valid.len()));
    Ok(())
}

/// A file name for a patch: its name with every character outside `[A-Za-z0-9._-]` replaced by
/// `_` (a USD prim path's `/` too), unique among the files written.
fn file_stem(name: &str, used: &mut std::collections::HashSet<String>) -> String {
    let clean: String = name
        .trim_start_matches('/')
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') { c } else { '_' })
        .collect();
    let base =
        if clean.is_empty() || clean.starts_with('.') { format!("patch{clean}") } else { clean };
    let mut stem = base.clone();
    let mut k = 1;
    while !used.insert(stem.clone()) {
        stem = format!("{base}-{k}");
        k += 1;
    }
    stem
}
