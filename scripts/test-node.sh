#!/usr/bin/env bash
# The npm package as a user gets it: `make pkg`, `npm pack`, install the tarball into a fresh
# temporary project, run pkg/test/*.test.js there with `node --test` (they import "nurbs-patch"
# by name in plain Node ESM); then the browser entry in headless Chromium (tests/pkg-browser).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

bash scripts/build-pkg.sh

WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
(cd pkg && npm pack --silent --pack-destination "$WORK" >/dev/null)
TARBALL=$(ls "$WORK"/nurbs-patch-*.tgz)
echo "packed $(basename "$TARBALL"): $(wc -c < "$TARBALL") bytes; contents:"
tar -tzf "$TARBALL" | sed 's/^/  /'

mkdir -p "$WORK/consumer"
cp -r pkg/test "$WORK/consumer/test"
cat > "$WORK/consumer/package.json" <<'JSON'
{ "name": "nurbs-patch-consumer", "private": true, "type": "module" }
JSON
(cd "$WORK/consumer" && npm install --no-audit --no-fund --loglevel=error "$TARBALL")
(cd "$WORK/consumer" && node --test test/*.test.js)

if [ -f tests/pkg-browser/run.mjs ]; then
  bash tests/pkg-browser/run.sh
fi
