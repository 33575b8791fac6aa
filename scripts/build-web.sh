#!/usr/bin/env bash
# Builds the editor into web/dist/ (index.html + pkg/): cargo (wasm32, profile web-release) and the
# pinned wasm-bindgen CLI, no trunk. wasm-opt (npm binaryen) runs when scripts/tools provides it
# and WASM_OPT != 0.
set -euo pipefail
cd "$(dirname "$0")/.."
PROFILE=web-release
cargo build -p nurbs-patch-editor --lib --profile "$PROFILE" --target wasm32-unknown-unknown
WASM=target/wasm32-unknown-unknown/$PROFILE/nurbs_patch_editor.wasm
rm -rf web/dist
mkdir -p web/dist/pkg
wasm-bindgen --target web --no-typescript --out-dir web/dist/pkg "$WASM"
OUT=web/dist/pkg/nurbs_patch_editor_bg.wasm
if [ "${WASM_OPT:-1}" != 0 ] && [ -x scripts/tools/node_modules/.bin/wasm-opt ]; then
  scripts/tools/node_modules/.bin/wasm-opt -O2 --enable-bulk-memory --enable-nontrapping-float-to-int "$OUT" -o "$OUT.opt" && mv "$OUT.opt" "$OUT"
fi
cp web/index.html web/dist/index.html
echo "web/dist: $(du -h "$OUT" | cut -f1) wasm ($(gzip -c "$OUT" | wc -c | awk '{printf "%.0f KB", $1/1024}') gzip)"
