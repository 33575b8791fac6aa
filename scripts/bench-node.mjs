// Node benchmark of the npm package (WASM): module init, evaluation on a 1000x1000 grid
// (8x8 bicubic, clamped non-uniform; positions, rational positions, positions + normals; into
// the same target arrays each call, and into fresh ones: the names ending in -fresh) and
// tessellation of W3. Prints one JSON line per figure. Usage: node scripts/bench-node.mjs <workdir>
// Environment: BENCH_SECONDS (timed seconds per workload, default 2), BENCH_INIT=0 skips init.
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { readFileSync } from 'node:fs';
import { bicubic8x8, w3, W3_EXAMPLE, w3Tolerance, writeWorkloads } from './bench-workloads.mjs';

const entry = new URL('../pkg/node.js', import.meta.url);
const dir = process.argv[2];
if (dir) writeWorkloads(dir);

const seconds = Number(process.env.BENCH_SECONDS || 2);

// Init: a fresh process per sample, timing the import (read + compile + instantiate).
if (process.env.BENCH_INIT !== '0') {
  const initMs = [];
  for (let k = 0; k < 7; k++) {
    const out = execFileSync(process.execPath, ['--input-type=module', '-e',
      `const t0 = performance.now(); await import(${JSON.stringify(entry.href)}); console.log(performance.now() - t0);`]);
    initMs.push(Number(out.toString().trim()));
  }
  initMs.sort((a, b) => a - b);
  console.log(JSON.stringify({ bench: 'init', median_ms: initMs[3], min_ms: initMs[0], max_ms: initMs[6] }));
}

const { NurbsPatch } = await import(entry.href);

/** Runs `fn` repeatedly for at least `seconds`, returning the best and median time per run.
 * Warm-up first: V8 runs a function's first calls in Liftoff (its baseline compiler; no on-stack
 * replacement for WebAssembly) while TurboFan compiles it in the background, which took the
 * first 3-5 calls of these workloads (~0.5 s on a loaded 2-core machine; Liftoff code was up to
 * 10x slower here). `first_ms` reports the very first call, as a user's first call gets it. */
function time(fn) {
  const t0 = performance.now();
  fn();
  const first = performance.now() - t0;
  for (let k = 0; performance.now() < t0 + 500 || k < 3; k++) fn();
  const runs = [];
  const end = performance.now() + 1000 * seconds;
  while (performance.now() < end || runs.length < 3) {
    const t0 = performance.now();
    fn();
    runs.push(performance.now() - t0);
  }
  runs.sort((a, b) => a - b);
  return { best_ms: runs[0], median_ms: runs[runs.length >> 1], runs: runs.length, first_ms: first };
}

const N = 1000;
const grid = Float64Array.from({ length: N }, (_, k) => k / (N - 1));
for (const [name, json, normals] of [
  ['eval-grid-positions', bicubic8x8(), false],
  ['eval-grid-rational-positions', bicubic8x8({ rational: true }), false],
  ['eval-grid-positions-normals', bicubic8x8(), true],
]) {
  const p = NurbsPatch.fromJSON(json);
  // Into the same arrays every call (`{target}`, as the native bench's reused buffers), then
  // into fresh arrays per call.
  const target = p.evaluateGrid(grid, grid, { normals });
  for (const [suffix, options] of [['', { normals, target }], ['-fresh', { normals }]]) {
    const t = time(() => p.evaluateGrid(grid, grid, options));
    console.log(JSON.stringify({ bench: name + suffix, points: N * N, ...t, mpoints_per_s: (N * N) / t.median_ms / 1e3 }));
  }
  p.free();
}

const p = NurbsPatch.fromJSON(w3());
const tolerance = w3Tolerance();
const mesh = p.tessellate({ tolerance });
const t = time(() => p.tessellate({ tolerance }));
console.log(JSON.stringify({ bench: 'tessellate-w3', tolerance, triangles: mesh.indices.length / 3, max_deviation: mesh.maxDeviation, ...t }));
p.free();

// The triangulation issue's W3 file at the default tolerance, as benches/tessellate.rs.
const q = NurbsPatch.fromJSON(readFileSync(W3_EXAMPLE, 'utf8'));
const qm = q.tessellate();
const tq = time(() => q.tessellate());
console.log(JSON.stringify({ bench: 'tessellate-w3-example', tolerance: qm.tolerance, triangles: qm.indices.length / 3, max_deviation: qm.maxDeviation, ...tq }));
