// Hostile input from JavaScript: each case must throw an ordinary Error (never a
// WebAssembly.RuntimeError, i.e. a trap), fail fast without allocating what a count claims, and
// leave the module usable for the next call.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { NurbsPatch, validate } from 'nurbs-patch';
import { bilinear, planarBicubic } from './fixtures.js';

const good = NurbsPatch.fromJSON(bilinear());

function stillWorks() {
  const s = good.evaluate(0.5, 0.5);
  assert.deepEqual(s.point, [0.5, 0.5, 0.25]);
  assert.equal(NurbsPatch.fromJSON(planarBicubic()).evaluate(0, 0).point.length, 3);
}

function expectError(fn, attribute, what) {
  let err;
  try {
    fn();
  } catch (e) {
    err = e;
  }
  assert.ok(err !== undefined, `${what}: should throw`);
  assert.ok(err instanceof Error, `${what}: an Error, got ${err}`);
  assert.ok(!(err instanceof WebAssembly.RuntimeError), `${what}: a trap: ${err}`);
  assert.ok(Array.isArray(err.errors), `${what}: .errors`);
  if (attribute !== undefined) {
    assert.ok(err.errors.some((x) => x.attribute === attribute), `${what}: names ${attribute}: ${err.message}`);
  }
  stillWorks();
  return err;
}

function deepArray(depth) {
  let a = [1];
  for (let i = 0; i < depth; i++) a = [a];
  return a;
}

function deepJson(depth) {
  return '{"P":' + '['.repeat(depth) + ']'.repeat(depth) + '}';
}

const revoked = Proxy.revocable({}, {});
revoked.revoke();
const revokedArray = Proxy.revocable([], {});
revokedArray.revoke();

const adversarial = [
  ['NaN count', { ...bilinear(), nu: NaN }, 'nu'],
  ['Infinity order', { ...bilinear(), uorder: Infinity }, 'uorder'],
  ['huge count', { ...bilinear(), nu: 1e9 }, 'nu'],
  ['huge counts whose product overflows', { ...bilinear(), nu: 2 ** 20, nv: 2 ** 20 }, 'nu'],
  ['huge order', { ...bilinear(), vorder: 1e6 }, 'vorder'],
  ['negative count', { ...bilinear(), nv: -5 }, 'nv'],
  ['count as a string', { ...bilinear(), nu: '2' }, 'nu'],
  ['count as BigInt', { ...bilinear(), nu: 2n }, 'nu'],
  ['plain array of 1e9 (sparse)', { ...bilinear(), P: new Array(1e9) }, 'P'],
  ['array of 2^32-1', { ...bilinear(), uknot: new Array(2 ** 32 - 1) }, 'uknot'],
  ['typed array over the limit', { ...bilinear(), P: new Float64Array(5_000_000) }, 'P'],
  ['typed array view of a huge buffer', { ...bilinear(), vknot: new Uint8Array(new ArrayBuffer(64 << 20)) }, 'vknot'],
  ['array-like claiming 1e9', { ...bilinear(), P: { length: 1e9, 0: 1 } }, 'P'],
  ['1e9 claimed by trim counts', { ...bilinear(), 'trimcurves.nloops': 1e9, 'trimcurves.ncurves': [1e9], 'trimcurves.n': [1e9], 'trimcurves.order': [4], 'trimcurves.knot': [0], 'trimcurves.min': [0], 'trimcurves.max': [1], 'trimcurves.u': [0], 'trimcurves.v': [0], 'trimcurves.w': [1], 'trimcurves.sense': [0] }, 'trimcurves.nloops'],
  ['deeply nested arrays', { ...bilinear(), P: deepArray(100000) }, 'P'],
  ['nested objects', { ...bilinear(), uknot: { a: { b: { c: [1, 2, 3] } } } }, 'uknot'],
  ['deeply nested JSON text', deepJson(100000), undefined],
  ['BigInt64Array', { ...bilinear(), P: new BigInt64Array(12) }, 'P'],
  ['DataView', { ...bilinear(), P: new DataView(new ArrayBuffer(96)) }, 'P'],
  ['null attribute', { ...bilinear(), uknot: null }, 'uknot'],
  ['boolean array entries', { ...bilinear(), uknot: [false, false, true, true] }, 'uknot'],
  ['strings in an array', { ...bilinear(), P: Array(12).fill('1') }, 'P'],
  ['symbol value', { ...bilinear(), nu: Symbol('nu') }, 'nu'],
  ['function value', { ...bilinear(), vknot: () => [0, 0, 1, 1] }, 'vknot'],
  ['throwing getter', Object.defineProperty({ ...bilinear() }, 'P', { enumerable: true, get() { throw new Error('boom'); } }), 'P'],
  ['throwing array element getter', { ...bilinear(), P: Object.defineProperty(Array(12).fill(0), 3, { get() { throw new RangeError('no'); } }) }, 'P'],
  ['revoked proxy as the patch', revoked.proxy, null],
  ['revoked proxy as an attribute', { ...bilinear(), P: revokedArray.proxy }, 'P'],
  ['throwing proxy traps', new Proxy({}, { ownKeys() { throw new Error('keys'); } }), undefined],
  ['many unknown keys', Object.fromEntries(Array.from({ length: 100000 }, (_, i) => [`k${i}`, i])), 'k0'],
  ['null', null, null],
  ['undefined', undefined, null],
  ['a number', 7, null],
  ['NaN', NaN, null],
  ['a string that is not JSON', 'nurbs please', null],
  ['an empty string', '', null],
  ['JSON array text', '[1, 2, 3]', null],
  ['JSON with NaN text', '{"nu": NaN}', null],
  ['an array', [bilinear()], null],
  ['a Map', new Map([['nu', 2]]), 'nu'],
  ['a Date', new Date(0), 'nu'],
  ['empty object', {}, 'nu'],
];

for (const [name, input, attribute] of adversarial) {
  test(`fromJSON rejects ${name}`, () => {
    const t0 = performance.now();
    expectError(() => NurbsPatch.fromJSON(input), attribute === undefined ? undefined : attribute, name);
    const r = validate(input);
    assert.equal(r.valid, false, `${name}: validate`);
    assert.ok(r.errors.length >= 1);
    // Fail fast: nothing claimed by a count is allocated or walked.
    assert.ok(performance.now() - t0 < 5000, `${name}: took ${performance.now() - t0} ms`);
  });
}

test('a 64 MiB + 1 string is rejected before parsing', () => {
  const big = ' '.repeat(64 * 1024 * 1024 + 1);
  expectError(() => NurbsPatch.fromJSON(big), null, 'huge string');
});

test('bad evaluate arguments', () => {
  for (const args of [[], [0.5], [null, null], [1n, 0], [Symbol('u'), 0], [[0.5], 0.5], [-1e308, 0], [0, 1e308]]) {
    expectError(() => good.evaluate(...args), undefined, `evaluate(${String(args.map(String))})`);
  }
});
