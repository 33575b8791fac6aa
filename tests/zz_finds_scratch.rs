//! Scratch (not committed): times a diagram fixture's phases. FIX=path.
#![allow(missing_docs)]
mod fuzz_support;
use nurbs_patch::diagram::{self, Aspect, DiagramOptions, Layers};
use serde_json::Value;
use std::time::Instant;

fn num(o: &Value, k: &str) -> Option<f64> {
    o.get(k).and_then(Value::as_f64)
}
fn flag(o: &Value, k: &str) -> bool {
    o.get(k).and_then(Value::as_bool).unwrap_or(false)
}

#[test]
fn time_fixture() {
    if let Ok(rib) = std::env::var("RIB") {
        let text = std::fs::read_to_string(&rib).unwrap();
        let t = Instant::now();
        let scene = nurbs_patch::formats::read_scene(&text, nurbs_patch::formats::Format::Rib);
        eprintln!("read {:?} ok={}", t.elapsed(), scene.is_ok());
        if let Ok(s) = scene {
            for p in &s.patches {
                let t = Instant::now();
                let v = p.validate();
                eprintln!("validate {:?}: {:?}", t.elapsed(), v.err().map(|r| r.to_string()));
            }
        }
        return;
    }
    if let Ok(fix) = std::env::var("REGION") {
        let f: Value = serde_json::from_str(&std::fs::read_to_string(&fix).unwrap()).unwrap();
        let p = nurbs_patch::Patch::from_json(&f["patch"].to_string()).unwrap();
        let tol = f["options"]["tolerance"].as_f64().unwrap();
        let t = Instant::now();
        let r = nurbs_patch::trim::TrimRegion::new(&p, tol);
        eprintln!(
            "region {:?}: {} points",
            t.elapsed(),
            r.loops().iter().map(|l| l.points.len()).sum::<usize>()
        );
        return;
    }
    let path = std::env::var("FIX").unwrap();
    let f: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let json = serde_json::to_string(&f["patch"]).unwrap();
    let o = &f["options"];
    let layers = Layers::DEFAULT
        .with_mesh(flag(o, "mesh"))
        .with_control(flag(o, "control_points"))
        .with_knots(flag(o, "knots"))
        .with_text(flag(o, "text"));
    let d = DiagramOptions::DEFAULT
        .with_size(
            num(o, "width").unwrap_or(800.0) as u32,
            num(o, "height").unwrap_or(800.0) as u32,
        )
        .with_margin(num(o, "margin").unwrap_or(12.0) as u32)
        .with_font_size(num(o, "font_size").unwrap_or(14.0) as f32)
        .with_aspect(if flag(o, "stretch") { Aspect::Stretch } else { Aspect::Preserve })
        .with_tolerance(num(o, "tolerance"))
        .with_layers(layers);
    let t = Instant::now();
    let v = nurbs_patch::Patch::from_json(&json);
    eprintln!(
        "validate {:?}: {:?}",
        t.elapsed(),
        v.as_ref()
            .map(|_| "ok")
            .map_err(|e| format!("{e:?}").chars().take(300).collect::<String>())
    );
    let t = Instant::now();
    let scene = match v {
        Ok(p) => diagram::build_scene(&p, &d),
        Err(_) => {
            let (raw, _) = nurbs_patch::json::raw_from_json_str(&json).unwrap();
            diagram::build_raw_scene(&raw, &d)
        }
    };
    eprintln!("scene {:?} ok={}", t.elapsed(), scene.is_ok());
    if let Ok(s) = &scene {
        eprintln!("notes {:?} fill_tol {:?} items {}", s.notes, s.fill_tolerance, s.items.len());
        let t = Instant::now();
        let png = diagram::render_scene(s).and_then(|p| diagram::encode(&p));
        eprintln!("render {:?} {}", t.elapsed(), png.is_ok());
    }
}
