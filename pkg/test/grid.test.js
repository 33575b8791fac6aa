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

test('evaluateGrid fills a target: the same values as fresh arrays, into the caller\'s arrays', () => {
  const us = Float64Array.from({ length: 41 }, (_, i) => i / 40);
  const vs = Float64Array.from({ length: 29 }, (_, j) => (j / 28) ** 0.9);
  const n = us.length * vs.length;
  for (const rational of [false, true]) {
    const p = NurbsPatch.fromJSON(patch(4, rational));
    const fresh = p.evaluateGrid(us, vs);
    // Longer than needed, with a sentinel past the end that must survive.
    const target = { points: new Float64Array(3 * n + 2).fill(7), normals: new Float64Array(3 * n + 2).fill(7) };
    const g = p.evaluateGrid(us, vs, { target });
    assert.equal(g.points, target.points);
    assert.equal(g.normals, target.normals);
    assert.deepEqual(g.points.subarray(0, 3 * n), fresh.points);
    assert.deepEqual(g.normals.subarray(0, 3 * n), fresh.normals);
    assert.deepEqual([...g.points.subarray(3 * n)], [7, 7]);
    // The reuse pattern: the previous result as the next target, here for a different grid.
    const again = p.evaluateGrid(vs, us, { target: g });
    assert.equal(again.points, target.points);
    assert.deepEqual(again.points.subarray(0, 3 * n), p.evaluateGrid(vs, us).points);
    // Without normals, target.normals is neither needed nor touched.
    const before = Float64Array.from(target.normals);
    const bare = p.evaluateGrid(us, vs, { normals: false, target: { points: target.points } });
    assert.equal(bare.normals, undefined);
    assert.deepEqual(bare.points.subarray(0, 3 * n), fresh.points);
    p.evaluateGrid(us, vs, { normals: false, target });
    assert.deepEqual(target.normals, before);
    // Two halves of one buffer do not overlap.
    const buf = new ArrayBuffer(2 * 8 * 3 * n);
    const halves = { points: new Float64Array(buf, 0, 3 * n), normals: new Float64Array(buf, 8 * 3 * n, 3 * n) };
    p.evaluateGrid(us, vs, { target: halves });
    assert.deepEqual(halves.normals, fresh.normals);
    p.free();
  }
});

test('a bad target is an Error naming target.points or target.normals, and the module goes on', () => {
  const p = NurbsPatch.fromJSON(patch(3, false));
  const us = [0, 0.5, 1];
  const vs = [0, 1];
  const ok = () => new Float64Array(18);
  const cases = [
    [5, 'target'],
    [{}, 'target.points'],
    [{ points: new Float32Array(18), normals: ok() }, 'target.points'],
    [{ points: ok().subarray(1), normals: ok() }, 'target.points'],
    [{ points: ok() }, 'target.normals'],
    [{ points: ok(), normals: [0, 0, 0] }, 'target.normals'],
    // Not a typed array, whatever it says about itself.
    [{ points: { [Symbol.toStringTag]: 'Float64Array', length: 18 }, normals: ok() }, 'target.points'],
    [{ points: Object.create(Float64Array.prototype), normals: ok() }, 'target.points'],
    // A faked length does not hide a short array.
    [{ points: Object.defineProperty(new Float64Array(3), 'length', { value: 18 }), normals: ok() }, 'target.points'],
    [{ get points() { throw new Error('boom'); }, normals: ok() }, 'target.points'],
  ];
  const same = ok();
  cases.push([{ points: same, normals: same }, 'target.normals']);
  const shared = new Float64Array(30);
  cases.push([{ points: shared.subarray(0, 18), normals: shared.subarray(12, 30) }, 'target.normals']);
  for (const [target, attribute] of cases) {
    assert.throws(() => p.evaluateGrid(us, vs, { target }), (e) => {
      assert.ok(e instanceof Error && !(e instanceof WebAssembly.RuntimeError), String(e));
      assert.equal(e.errors[0].attribute, attribute, e.message);
      assert.match(e.message, new RegExp(attribute.replace('.', '\\.')));
      return true;
    }, attribute);
  }
  // Own properties of the arrays are not called: the module uses Float64Array.prototype.set.
  const sneaky = ok();
  sneaky.set = () => { throw new Error('own set called'); };
  sneaky.subarray = () => { throw new Error('own subarray called'); };
  const g = p.evaluateGrid(us, vs, { target: { points: sneaky, normals: ok() } });
  assert.deepEqual(Float64Array.from(g.points), p.evaluateGrid(us, vs).points);
  assert.equal(p.evaluateGrid(us, vs).points.length, 18);
  p.free();
});
