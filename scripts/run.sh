#!/usr/bin/env bash
# `make run`: until the editor lands, validates the bundled example with the CLI.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --quiet --bin nurbs-patch -- validate examples/patches/trimmed-bicubic.json && echo "examples/patches/trimmed-bicubic.json is valid"
