#!/usr/bin/env bash
# Builds the editor into web/dist/ (index.html + pkg/): cargo (wasm32, profile web-release) and the
# pinned wasm-bindgen CLI, no trunk. WASM_OPT=1 adds wasm-opt -O1 (npm binaryen from scripts/tools;
# off by default: binaryen.js took 5.7 min for this module on the loaded 2-core machine and saved
# only 7% beyond dropping the name section, which wasm-bindgen does here for free).
set -euo pipefail
cd "$(dirname "$0")/.."
PROFILE=web-release
cargo build -p nurbs-patch-editor --lib --profile "$PROFILE" --target wasm32-unknown-unknown
WASM=${CARGO_TARGET_DIR:-target}/wasm32-unknown-unknown/$PROFILE/nurbs_patch_editor.wasm
rm -rf web/dist
mkdir -p web/dist/pkg
# The name section (function names, ~650 KB) only serves profilers: dropped.
wasm-bindgen --target web --no-typescript --remove-name-section --remove-producers-section --out-dir web/dist/pkg "$WASM"
OUT=web/dist/pkg/nurbs_patch_editor_bg.wasm
if [ "${WASM_OPT:-0}" = 1 ]; then
  # npm binaryen (scripts/tools, shared with build-pkg.sh); Debian's binaryen breaks the output.
  TOOLS=scripts/tools
  if ! [ -x "$TOOLS/node_modules/.bin/wasm-opt" ] || ! cmp -s "$TOOLS/package-lock.json" "$TOOLS/node_modules/.ci-stamp"; then
    (cd "$TOOLS" && npm ci --no-audit --no-fund --loglevel=error && cp package-lock.json node_modules/.ci-stamp)
  fi
  "$TOOLS/node_modules/.bin/wasm-opt" -O1 --enable-bulk-memory --enable-sign-ext \
    --enable-mutable-globals --enable-nontrapping-float-to-int --enable-multivalue \
    --enable-reference-types "$OUT" -o "$OUT.opt"
  mv "$OUT.opt" "$OUT"
fi
cp web/index.html web/dist/index.html
echo "web/dist: $(du -h "$OUT" | cut -f1) wasm ($(gzip -c "$OUT" | wc -c | awk '{printf "%.0f KB", $1/1024}') gzip)"
