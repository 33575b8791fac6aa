// evaluateGrid against evaluate (the per-point evaluator, a separate implementation) for every
// order the grid's kernels distinguish: 2..=4 have unrolled simd128 kernels in the module, 5..=8
// a runtime-order one and 9+ the portable loop; polynomial and rational, points and normals.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { NurbsPatch } from 'nurbs-patch';

/** Clamped knots for `n` control points of order `k` with uneven interior spacing. */
function knots(n, k) {
  const inner = n - k;
  const ks = [];
  for (let i = 0; i < k; i++) ks.push(0);
  for (let i = 1; i <= inner; i++) ks.push((i / (inner + 1)) ** 1.3);
  for (let i = 0; i < k; i++) ks.push(1);
  return ks;
}

/** A wavy patch of order `k` both ways with `k + 3` control points per direction. */
function patch(k, rational) {
  const n = k + 3;
  const P = [];
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const [x, y, z] = [i + 0.3 * Math.sin(j), j + 0.2 * Math.cos(i), Math.sin(1.7 * i) * Math.cos(0.9 * j)];
      const w = rational ? 0.6 + 0.5 * ((i * 7 + j * 3) % 4) / 3 : 1;
      P.push(...(rational ? [x * w, y * w, z * w, w] : [x, y, z]));
    }
  }
  return { nu: n, nv: n, uorder: k, vorder: k, uknot: knots(n, k), vknot: knots(n, k), [rational ? 'Pw' : 'P']: P };
}

test('evaluateGrid equals evaluate at every point, orders 2 to 10, polynomial and rational', () => {
  const us = Float64Array.from({ length: 37 }, (_, i) => (i / 36) ** 1.1);
  const vs = Float64Array.from({ length: 23 }, (_, j) => j / 22);
  for (let k = 2; k <= 10; k++) {
    for (const rational of [false, true]) {
      const p = NurbsPatch.fromJSON(patch(k, rational));
      const g = p.evaluateGrid(us, vs);
      const bare = p.evaluateGrid(us, vs, { normals: false });
      let worst = 0;
      let worstN = 0;
      for (let j = 0; j < vs.length; j++) {
        for (let i = 0; i < us.length; i++) {
          const e = p.evaluate(us[i], vs[j]);
          const at = 3 * (j * us.length + i);
          for (let c = 0; c < 3; c++) {
            const scale = Math.max(1, Math.abs(e.point[c]));
            worst = Math.max(worst, Math.abs(g.points[at + c] - e.point[c]) / scale,
              Math.abs(bare.points[at + c] - e.point[c]) / scale);
            worstN = Math.max(worstN, Math.abs(g.normals[at + c] - e.normal[c]));
          }
        }
      }
      assert.ok(worst < 1e-12, `order ${k} rational ${rational}: point error ${worst}`);
      assert.ok(worstN < 1e-9, `order ${k} rational ${rational}: normal error ${worstN}`);
      p.free();
    }
  }
});
