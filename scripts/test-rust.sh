#!/usr/bin/env bash
# Native Rust tests of the core crate (unit, integration, doc tests).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --workspace --exclude nurbs-patch-editor
