//! The `nurbs-patch` command-line tool: a thin layer over the library.
//!
//! Exit codes: 0 success, 1 invalid patch or bad request (errors on stderr, each naming its
//! attribute), 2 unreadable input (not JSON, not an object, file cannot be read).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod common;
mod eval_cmd;
mod validate_cmd;

/// Validate, evaluate, mesh and draw trimmed NURBS patches in the `nurbs` node attribute form.
#[derive(Parser)]
#[command(name = "nurbs-patch", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check a patch against every rule; exit 0 valid, 1 invalid, 2 unreadable.
    Validate(validate_cmd::Args),
    /// Evaluate the surface at (u, v) pairs: prints {"points": [...], "normals": [...]} as JSON.
    Eval(eval_cmd::Args),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { ExitCode::from(2) } else { ExitCode::SUCCESS };
        }
    };
    match cli.command {
        Command::Validate(a) => validate_cmd::run(a),
        Command::Eval(a) => eval_cmd::run(a),
    }
}
