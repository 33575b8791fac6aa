#!/usr/bin/env bash
# The package's browser entry in headless Chromium (needs pkg/dist: run after scripts/build-pkg.sh).
# Installs playwright-core and three from their lock files (npm ci, skipped when up to date).
set -euo pipefail
cd "$(dirname "$0")/../.."
for dir in tests/pkg-browser examples/three; do
  if ! cmp -s "$dir/package-lock.json" "$dir/node_modules/.ci-stamp"; then
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error && cp package-lock.json node_modules/.ci-stamp)
  fi
done
node tests/pkg-browser/run.mjs
