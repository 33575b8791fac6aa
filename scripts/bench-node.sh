#!/usr/bin/env bash
# Node benchmark of the npm package next to the same workloads natively (benches/pkg_native.rs):
# init time, 1000x1000 grid evaluation of an 8x8 bicubic (positions, rational, + normals), W3
# tessellation. Prints both sets of figures and the WASM / native ratios of the medians and of the
# best runs (on a loaded machine the best runs are the steadier comparison).
set -euo pipefail
cd "$(dirname "$0")/.."
[ -f pkg/dist/nurbs_patch_bg.wasm ] || bash scripts/build-pkg.sh
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
echo "load: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
node scripts/bench-node.mjs "$WORK" | tee "$WORK/wasm.jsonl"
cargo bench --quiet --bench pkg_native -- "$WORK" | tee "$WORK/native.jsonl"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
node --input-type=module -e '
import { readFileSync } from "node:fs";
const rows = (f) => Object.fromEntries(readFileSync(f, "utf8").trim().split("\n").map((l) => JSON.parse(l)).map((r) => [r.bench, r]));
const [w, n] = [rows(process.argv[1]), rows(process.argv[2])];
for (const k of Object.keys(n)) {
  if (w[k]) console.log(`${k}: median wasm ${w[k].median_ms.toFixed(2)} ms, native ${n[k].median_ms.toFixed(2)} ms, ratio ${(w[k].median_ms / n[k].median_ms).toFixed(2)}; best wasm ${w[k].best_ms.toFixed(2)} ms, native ${n[k].best_ms.toFixed(2)} ms, ratio ${(w[k].best_ms / n[k].best_ms).toFixed(2)}`);
}
' "$WORK/wasm.jsonl" "$WORK/native.jsonl"
