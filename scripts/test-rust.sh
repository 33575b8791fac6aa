#!/usr/bin/env bash
# Native Rust tests of the core crate (unit, integration, doc tests), after rustfmt and clippy
# (every crate of the workspace, the editor's too, all targets, warnings are errors; the editor's
# wasm32-only code is built by test-web.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all --check
cargo clippy --workspace --all-targets -- -D warnings
cargo test --workspace --exclude nurbs-patch-editor
# Replays of fuzz finds that take minutes unoptimised (ignored in debug builds there, see
# tests/regressions_fuzz.rs): the same file again, optimised, so plain `make test` runs them.
cargo test --release -p nurbs-patch --test regressions_fuzz
