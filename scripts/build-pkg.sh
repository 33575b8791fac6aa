#!/usr/bin/env bash
# `make pkg`: builds the npm package `nurbs-patch` into pkg/dist/ (gitignored):
#   cargo (wasm32, feature `wasm`, profile wasm-release) -> wasm-bindgen --target web -> wasm-opt -O2.
# Installs what it needs, idempotently: the wasm32 target and the pinned wasm-bindgen CLI
# (scripts/setup.sh), and npm `binaryen` for wasm-opt (scripts/tools, from its lock file;
# Debian's binaryen 108 produces broken output for wasm-bindgen modules).
# Environment: NURBS_SIMD=0 builds without the simd128 target feature.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

SKIP_CHROMIUM=1 bash scripts/setup.sh

TOOLS=scripts/tools
if ! [ -x "$TOOLS/node_modules/.bin/wasm-opt" ] || ! cmp -s "$TOOLS/package-lock.json" "$TOOLS/node_modules/.ci-stamp"; then
  (cd "$TOOLS" && npm ci --no-audit --no-fund --loglevel=error && cp package-lock.json node_modules/.ci-stamp)
fi

RUSTFLAGS_EXTRA=""
OPT_FEATURES=""
if [ "${NURBS_SIMD:-1}" = 1 ]; then
  # simd128 is supported by every current browser and by Node >= 16.4.
  RUSTFLAGS_EXTRA="-C target-feature=+simd128"
  OPT_FEATURES="--enable-simd"
fi
# No default features: the RIB, OBJ and USD scene formats stay out of the .wasm (its 300 KB gzip
# budget); parseScene and the writers have JSON and nsi (docs/FORMAT.md "Scene files"). The web
# editor's module (scripts/build-web.sh, 1.5 MB budget) has all five.
# A separate target dir keeps these RUSTFLAGS from invalidating the native build's cache.
RUSTFLAGS="${RUSTFLAGS:-} $RUSTFLAGS_EXTRA" CARGO_TARGET_DIR="$ROOT/target/pkg" \
  cargo build --quiet -p nurbs-patch --lib --target wasm32-unknown-unknown --no-default-features --features wasm \
  --profile wasm-release

WASM="$ROOT/target/pkg/wasm32-unknown-unknown/wasm-release/nurbs_patch.wasm"
OUT=pkg/dist
rm -rf "$OUT"
mkdir -p "$OUT"
wasm-bindgen --target web --no-typescript --out-dir "$OUT" --out-name nurbs_patch "$WASM"
# wasm-bindgen 0.2.130 emits bulk-memory, sign-ext, mutable-globals, nontrapping-fptoint,
# multivalue and reference-types as rustc's wasm32 target does by default.
# -O2 rather than -Oz: the same size here (within 0.1%), and faster code.
"$TOOLS/node_modules/.bin/wasm-opt" -O2 --enable-bulk-memory --enable-sign-ext \
  --enable-mutable-globals --enable-nontrapping-float-to-int --enable-multivalue \
  --enable-reference-types $OPT_FEATURES \
  "$OUT/nurbs_patch_bg.wasm" -o "$OUT/nurbs_patch_bg.opt.wasm"
mv "$OUT/nurbs_patch_bg.opt.wasm" "$OUT/nurbs_patch_bg.wasm"
# The diagram labels' font (DejaVu Sans, embedded in the .wasm) ships with its license; the
# package's own licenses (the repository's, MIT OR Apache-2.0) go to its root (gitignored there).
cp assets/fonts/LICENSE-DejaVu.txt "$OUT/"
cp LICENSE-MIT LICENSE-APACHE pkg/

RAW=$(wc -c < "$OUT/nurbs_patch_bg.wasm")
GZ=$(gzip -9 -c "$OUT/nurbs_patch_bg.wasm" | wc -c)
echo "pkg/dist/nurbs_patch_bg.wasm: $RAW bytes raw, $GZ bytes gzip -9"
