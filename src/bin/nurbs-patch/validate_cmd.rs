//! `nurbs-patch validate PATCH.json [--json]`

use std::process::ExitCode;

use super::common::{self, EXIT_INVALID, EXIT_UNREADABLE};

/// Arguments of `validate`.
#[derive(clap::Args)]
pub struct Args {
    /// The patch JSON file (`-` reads stdin).
    patch: String,
    /// Print the report as JSON on stdout.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> ExitCode {
    let text = match common::read_input(&args.patch) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let report = match nurbs_patch::validate_json(&text) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {}: {e}", args.patch);
            return ExitCode::from(EXIT_UNREADABLE);
        }
    };
    if args.json {
        let item = |a: &str, i: Option<usize>, m: String| serde_json::json!({"attribute": a, "index": i, "message": m});
        let out = serde_json::json!({
            "valid": report.is_valid(),
            "errors": report.errors.iter().map(|e| item(&e.attribute, e.index, e.message())).collect::<Vec<_>>(),
            "warnings": report.warnings.iter().map(|w| item(&w.attribute, w.index, w.message())).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&out).unwrap_or_default());
    }
    for e in &report.errors {
        eprintln!("error: {e}");
    }
    common::print_warnings(&report);
    if report.is_valid() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(EXIT_INVALID)
    }
}
