// The package as a user gets it (`import ... from "nurbs-patch"`): validation, evaluation,
// typed-array inputs, errors naming attributes.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { NurbsPatch, validate } from 'nurbs-patch';
import { A, B, C, planarBicubic, quarterCylinder, bilinear, close } from './fixtures.js';

function assertVec(actual, expected, eps, what) {
  assert.equal(actual.length, 3, what);
  for (let k = 0; k < 3; k++) {
    assert.ok(close(actual[k], expected[k], eps), `${what}[${k}]: ${actual[k]} != ${expected[k]}`);
  }
}

test('bilinear patch evaluates to (u, v, uv) with exact derivatives and normal', () => {
  const p = NurbsPatch.fromJSON(bilinear());
  for (const [u, v] of [[0, 0], [0.25, 0.5], [1, 1], [0.9, 0.1]]) {
    const s = p.evaluate(u, v);
    assertVec(s.point, [u, v, u * v], 1e-14, 'point');
    assertVec(s.du, [1, 0, v], 1e-14, 'du');
    assertVec(s.dv, [0, 1, u], 1e-14, 'dv');
    const n = Math.hypot(v, u, 1);
    assertVec(s.normal, [-v / n, -u / n, 1 / n], 1e-14, 'normal');
  }
  p.free();
});

test('non-uniform bicubic reproduces a plane (linear precision), from JSON text too', () => {
  for (const p of [NurbsPatch.fromJSON(planarBicubic()), NurbsPatch.fromJSON(JSON.stringify(planarBicubic()))]) {
    assert.deepEqual(p.uRange, [0, 1]);
    assert.deepEqual(p.vRange, [0, 1]);
    assert.equal(p.isRational, false);
    assert.equal(p.loopCount, 0);
    for (const [u, v] of [[0.1, 0.7], [0.2, 0.3], [0.55, 0.4], [0.999, 0.001]]) {
      const s = p.evaluate(u, v);
      assertVec(s.point, [u, v, A * u + B * v + C], 1e-12, 'point');
      assertVec(s.du, [1, 0, A], 1e-12, 'du');
      assertVec(s.dv, [0, 1, B], 1e-12, 'dv');
    }
  }
});

test('quarter cylinder (Pw, homogeneous) stays on the unit circle', () => {
  const p = NurbsPatch.fromJSON(quarterCylinder());
  assert.equal(p.isRational, true);
  for (let k = 0; k <= 10; k++) {
    const s = p.evaluate(k / 10, k / 20);
    assert.ok(close(Math.hypot(s.point[0], s.point[1]), 1, 1e-14), `radius at ${k}`);
    assert.ok(close(s.point[2], 2 * (k / 20), 1e-14), `height at ${k}`);
    assert.ok(s.point[0] >= -1e-15 && s.point[1] >= -1e-15, 'first quadrant');
  }
});

test('evaluateGrid: typed arrays of consistent size, u fastest, equal to evaluate', () => {
  const p = NurbsPatch.fromJSON(planarBicubic());
  const us = [0, 0.1, 0.5, 0.77, 1];
  const vs = new Float32Array([0, 0.25, 1]);
  const g = p.evaluateGrid(us, vs);
  assert.ok(g.points instanceof Float64Array);
  assert.ok(g.normals instanceof Float64Array);
  assert.equal(g.points.length, 3 * us.length * vs.length);
  assert.equal(g.normals.length, 3 * us.length * vs.length);
  const nlen = Math.hypot(A, B, 1);
  for (let j = 0; j < vs.length; j++) {
    for (let i = 0; i < us.length; i++) {
      const k = 3 * (j * us.length + i);
      const [u, v] = [us[i], vs[j]];
      assertVec([...g.points.subarray(k, k + 3)], [u, v, A * u + B * v + C], 1e-12, `grid point ${i},${j}`);
      assertVec([...g.normals.subarray(k, k + 3)], [-A / nlen, -B / nlen, 1 / nlen], 1e-12, `grid normal ${i},${j}`);
    }
  }
  assert.throws(() => p.evaluateGrid([0, 2], [0]), (e) => e.errors[0].attribute === 'us' && e.errors[0].index === 1);
  assert.throws(() => p.evaluateGrid([0], [NaN]), (e) => e.errors[0].attribute === 'vs' && e.errors[0].index === 0);
  assert.throws(() => p.evaluateGrid('0,1', [0]), (e) => e.errors[0].attribute === 'us');
  assert.throws(() => p.evaluateGrid(new Float64Array(4096), new Float64Array(4096)), (e) => /grid/.test(e.message));
  const bare = p.evaluateGrid(us, vs, { normals: false });
  assert.deepEqual(bare.points, g.points);
  assert.equal(bare.normals, undefined);
  assert.throws(() => p.evaluateGrid(us, vs, { normals: 'no' }), (e) => e.errors[0].attribute === 'normals');
  assert.throws(() => p.evaluateGrid(us, vs, { normal: false }), (e) => e.errors[0].attribute === 'normal');
  const empty = p.evaluateGrid([], [0.5]);
  assert.equal(empty.points.length, 0);
});

test('evaluateGrid of a grid larger than one block of rows: every row in place', () => {
  // The binding fills the result a block of rows at a time (2^18 values): 700 x 400 points are
  // three blocks with a partial last one. Every point must be the plane's closed form.
  const p = NurbsPatch.fromJSON(planarBicubic());
  const us = Float64Array.from({ length: 700 }, (_, i) => i / 699);
  const vs = Float64Array.from({ length: 400 }, (_, j) => (j / 399) ** 2);
  for (const normals of [true, false]) {
    const g = p.evaluateGrid(us, vs, { normals });
    assert.equal(g.points.length, 3 * 700 * 400);
    let worst = 0;
    for (let j = 0; j < vs.length; j++) {
      for (let i = 0; i < us.length; i++) {
        const k = 3 * (j * us.length + i);
        const [u, v] = [us[i], vs[j]];
        worst = Math.max(worst, Math.abs(g.points[k] - u), Math.abs(g.points[k + 1] - v),
          Math.abs(g.points[k + 2] - (A * u + B * v + C)));
      }
    }
    assert.ok(worst < 1e-12, `largest error ${worst}`);
    if (normals) {
      const nlen = Math.hypot(A, B, 1);
      const last = g.normals.length - 3;
      assertVec([...g.normals.subarray(last)], [-A / nlen, -B / nlen, 1 / nlen], 1e-12, 'last normal');
    }
  }
});

test('typed-array inputs give the same patch as plain arrays', () => {
  const plain = planarBicubic();
  const typed = {
    ...plain,
    uknot: new Float64Array(plain.uknot),
    vknot: new Float32Array(plain.vknot.map(Math.fround)),
    P: new Float64Array(plain.P),
  };
  const a = NurbsPatch.fromJSON(plain);
  const b = NurbsPatch.fromJSON(typed);
  for (const [u, v] of [[0.3, 0.9], [0.5, 0.5]]) {
    assert.deepEqual(a.evaluate(u, v).point.map((x) => Math.round(x * 1e5)), b.evaluate(u, v).point.map((x) => Math.round(x * 1e5)));
  }
  // Integer typed arrays for control points and trim counts.
  const ints = { ...bilinear(), P: new Int32Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 1]), uknot: new Uint8Array([0, 0, 1, 1]) };
  assertVec(NurbsPatch.fromJSON(ints).evaluate(0.5, 0.5).point, [0.5, 0.5, 0.25], 1e-15, 'int arrays');
});

test('toJSON round-trips through JSON.stringify', () => {
  const p = NurbsPatch.fromJSON({ ...planarBicubic(), P: new Float64Array(planarBicubic().P) });
  const obj = p.toJSON();
  assert.ok(Array.isArray(obj.P));
  assert.deepEqual(obj.P, planarBicubic().P);
  const q = NurbsPatch.fromJSON(JSON.stringify(p));
  assert.deepEqual(q.evaluate(0.3, 0.6), p.evaluate(0.3, 0.6));
});

test('invalid patches throw an Error whose .errors name the attribute and index', () => {
  const cases = [
    [{ ...bilinear(), uknot: [0, 0, 1] }, 'uknot', null, /expected 4 values/],
    [{ ...bilinear(), P: [0, 0, 0] }, 'P', null, /12/],
    [{ ...bilinear(), vknot: [0, 0.5, 0.2, 1] }, 'vknot', 2, /non-decreasing/],
    [{ ...bilinear(), nu: 2.5 }, 'nu', null, /integer/],
    [{ ...bilinear(), uknots: [0, 0, 1, 1] }, 'uknots', null, /uknot/],
    [{ ...bilinear(), P: [0, 0, 0, 1, 'x', 0, 0, 1, 0, 1, 1, 1] }, 'P', 4, /number/],
    [{ ...bilinear(), P: [0, 0, 0, 1, NaN, 0, 0, 1, 0, 1, 1, 1] }, 'P', 4, /finite/],
    [{ ...bilinear(), uknot: new Float64Array([0, 0, 1, Infinity]) }, 'uknot', 3, /finite/],
    [{ ...bilinear(), umin: -Infinity }, 'umin', null, /finite/],
  ];
  for (const [input, attribute, index, pattern] of cases) {
    assert.throws(() => NurbsPatch.fromJSON(input), (e) => {
      assert.ok(e instanceof Error, 'an Error');
      assert.ok(!(e instanceof WebAssembly.RuntimeError), 'not a RuntimeError');
      assert.ok(Array.isArray(e.errors) && Array.isArray(e.warnings));
      const hit = e.errors.find((x) => x.attribute === attribute);
      assert.ok(hit, `${attribute} named in ${JSON.stringify(e.errors)}`);
      assert.equal(hit.index, index, `${attribute} index`);
      assert.match(hit.message, pattern);
      assert.ok(e.message.includes(attribute), 'message names the attribute');
      return true;
    });
    const report = validate(input);
    assert.equal(report.valid, false);
    assert.ok(report.errors.some((x) => x.attribute === attribute));
  }
});

test('every problem is reported at once', () => {
  const bad = { ...bilinear(), uknot: [0, 0, 1], vknot: [1, 0, 0, 0], nv: -3 };
  assert.throws(() => NurbsPatch.fromJSON(bad), (e) => {
    const attrs = new Set(e.errors.map((x) => x.attribute));
    assert.ok(attrs.has('uknot') && attrs.has('nv'), JSON.stringify(e.errors));
    for (const x of e.errors) assert.ok(e.message.includes(x.message), 'message lists every problem');
    return true;
  });
});

test('validate returns the report without throwing', () => {
  const ok = validate(planarBicubic());
  assert.deepEqual(ok, { valid: true, errors: [], warnings: [] });
  // Fewer control points than the order: valid with a warning naming the attribute (D5).
  const reduced = { ...bilinear(), uorder: 3, uknot: [0, 0, 0, 1, 1] };
  const r = validate(reduced);
  assert.equal(r.valid, true, JSON.stringify(r));
  assert.ok(r.warnings.some((w) => w.attribute === 'nu'), JSON.stringify(r.warnings));
  assert.ok(NurbsPatch.fromJSON(reduced).warnings.some((w) => w.attribute === 'nu'));
  for (const junk of [null, undefined, 42, 'not json', '[1,2]', [], true, Symbol('x'), () => 1]) {
    const rep = validate(junk);
    assert.equal(rep.valid, false);
    assert.equal(rep.errors.length, 1);
    assert.equal(rep.errors[0].attribute, null);
  }
});

test('evaluate outside the active range or with a non-number names u or v', () => {
  const p = NurbsPatch.fromJSON(bilinear());
  const cases = [[1.5, 0.5, 'u'], [0.5, -0.1, 'v'], [NaN, 0.5, 'u'], [0.5, Infinity, 'v'], ['0.5', 0.5, 'u'], [0.5, undefined, 'v'], [{}, 0, 'u']];
  for (const [u, v, name] of cases) {
    assert.throws(() => p.evaluate(u, v), (e) => e instanceof Error && e.errors[0].attribute === name && e.message.includes(name));
  }
  assertVec(p.evaluate(0.5, 0.5).point, [0.5, 0.5, 0.25], 1e-15, 'still works');
});

test('free() and Symbol.dispose release the patch; later calls throw an Error', () => {
  const p = NurbsPatch.fromJSON(bilinear());
  p.free();
  assert.throws(() => p.evaluate(0.5, 0.5), (e) => e instanceof Error && !(e instanceof WebAssembly.RuntimeError));
  if (Symbol.dispose) {
    const q = NurbsPatch.fromJSON(bilinear());
    assert.equal(typeof q[Symbol.dispose], 'function');
    q[Symbol.dispose]();
    assert.throws(() => q.evaluate(0.5, 0.5), Error);
  }
});
