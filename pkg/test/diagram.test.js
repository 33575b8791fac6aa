// trimDiagramPng(): real PNG bytes of the requested size; bad options are Errors naming them.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { NurbsPatch } from 'nurbs-patch';
import { planarWithSquareHole, bilinear } from './fixtures.js';

/** Width and height from a PNG's IHDR chunk (after the 8-byte signature). */
function pngSize(bytes) {
  assert.deepEqual([...bytes.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a], 'PNG signature');
  assert.equal(String.fromCharCode(...bytes.subarray(12, 16)), 'IHDR');
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  return [dv.getUint32(16), dv.getUint32(20)];
}

test('trimDiagramPng returns a PNG of the requested size', () => {
  const p = NurbsPatch.fromJSON(planarWithSquareHole());
  const png = p.trimDiagramPng({ width: 300, height: 200 });
  assert.ok(png instanceof Uint8Array);
  assert.deepEqual(pngSize(png), [300, 200]);
  assert.deepEqual(pngSize(p.trimDiagramPng()), [512, 512]);
  const withMesh = p.trimDiagramPng({ width: 256, height: 256, mesh: true, controlPoints: true, legend: false });
  assert.deepEqual(pngSize(withMesh), [256, 256]);
  assert.notDeepEqual(withMesh, p.trimDiagramPng({ width: 256, height: 256, legend: false }), 'the mesh layer changes the image');
});

test('bad diagram options are Errors naming the option', () => {
  const p = NurbsPatch.fromJSON(bilinear());
  const cases = [
    [{ width: 0 }, 'width'],
    [{ height: 1e9 }, 'height'],
    [{ width: 10.5 }, 'width'],
    [{ width: NaN }, 'width'],
    [{ width: '100' }, 'width'],
    [{ mesh: 'yes' }, 'mesh'],
    [{ tolerance: -1 }, 'tolerance'],
    [{ size: 100 }, 'size'],
    [7, 'options'],
  ];
  for (const [opts, name] of cases) {
    assert.throws(() => p.trimDiagramPng(opts), (e) => {
      assert.ok(e instanceof Error && !(e instanceof WebAssembly.RuntimeError), String(e));
      assert.ok(e.errors.some((x) => x.attribute === name), `${JSON.stringify(opts)} names ${name}: ${e.message}`);
      return true;
    });
  }
  assert.deepEqual(pngSize(p.trimDiagramPng({ width: 64, height: 64 })), [64, 64], 'still works');
});
