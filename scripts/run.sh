#!/usr/bin/env bash
# `make run`: installs what is missing (wasm32 target, wasm-bindgen CLI), builds the editor and
# serves it on 127.0.0.1:${PORT:-8080} in the foreground (Ctrl-C stops it).
set -euo pipefail
cd "$(dirname "$0")/.."
SKIP_CHROMIUM=1 bash scripts/setup.sh
bash scripts/build-web.sh
exec python3 scripts/serve.py web/dist "${PORT:-8080}"
