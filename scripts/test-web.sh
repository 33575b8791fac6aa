#!/usr/bin/env bash
# The editor's tests: native state/UI tests, then the wasm build and the end-to-end test in
# Debian's Chromium (playwright-core). Screenshots go to tests/artifacts/web/.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test -p nurbs-patch-editor
bash scripts/build-web.sh
(cd web/e2e && npm ci --no-audit --no-fund --silent)
node web/e2e/editor.test.mjs web/dist
