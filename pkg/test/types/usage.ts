// The API used as a TypeScript user would, type-checked with `strict` against the package's
// index.d.ts (scripts/test-node.sh, tsconfig.json and tsconfig.bundler.json here), then run:
// each `check` compares a declared type with what the module really returns, and each
// `@ts-expect-error` line proves the declarations reject a misuse (tsc fails if it is accepted).
import { NurbsPatch, validate } from 'nurbs-patch';
import type {
  DiagramOptions,
  Grid,
  Mesh,
  NurbsPatchError,
  PatchAttributes,
  Problem,
  SurfacePoint,
  TessellateOptions,
  ValidationReport,
} from 'nurbs-patch';

function check(ok: boolean, what: string): void {
  if (!ok) throw new Error(`usage.ts: ${what}`);
}

/** The plane z = 0.5 u + 1 over [0, 1]², bilinear, with typed-array inputs. */
const plane: PatchAttributes = {
  nu: 2,
  nv: 2,
  uorder: 2,
  vorder: 2,
  uknot: new Float64Array([0, 0, 1, 1]),
  vknot: [0, 0, 1, 1],
  P: new Float32Array([0, 0, 1, 1, 0, 1.5, 0, 1, 1, 1, 1, 1.5]),
};

// validate: never throws, returns the full report.
const report: ValidationReport = validate(plane);
check(report.valid && report.errors.length === 0, 'a valid plane validates');
const bad: ValidationReport = validate({ ...plane, uknot: [0, 1] });
check(!bad.valid && bad.errors.some((e: Problem) => e.attribute === 'uknot'), 'a bad uknot is reported by name');
check(validate('not json').errors[0].attribute === null, 'unreadable text has attribute null');

// fromJSON: throws an Error with .errors naming the attribute.
try {
  NurbsPatch.fromJSON({ ...plane, nu: 3 });
  check(false, 'fromJSON must throw');
} catch (e) {
  check(e instanceof Error && e.name === 'Error', 'a real Error, not a RuntimeError');
  const err = e as NurbsPatchError;
  check(Array.isArray(err.errors) && err.errors.length > 0, '.errors is an array');
  const first: Problem = err.errors[0];
  check(typeof first.message === 'string' && typeof first.kind === 'string', 'problems have message and kind');
  check(first.index === null || typeof first.index === 'number', 'index is a number or null');
  check(Array.isArray(err.warnings), '.warnings is an array');
}

const patch: NurbsPatch = NurbsPatch.fromJSON(plane);
// (JSON text has plain arrays: JSON.stringify turns a typed array into an object.)
const planeText = '{"nu":2,"nv":2,"uorder":2,"vorder":2,"uknot":[0,0,1,1],"vknot":[0,0,1,1],"P":[0,0,1,1,0,1.5,0,1,1,1,1,1.5]}';
const fromText: NurbsPatch = NurbsPatch.fromJSON(planeText);
check(fromText.evaluate(1, 0).point[2] === 1.5, 'fromJSON of text');
const [u0, u1]: [number, number] = patch.uRange;
check(u0 === 0 && u1 === 1 && patch.vRange[1] === 1, 'ranges');
check(patch.isRational === false && patch.loopCount === 0, 'getters');
check(Array.isArray(patch.warnings), 'warnings getter');

// evaluate
const sp: SurfacePoint = patch.evaluate(0.5, 0.25);
check(sp.point.length === 3 && Math.abs(sp.point[2] - 1.25) < 1e-12, 'evaluate point z = 0.5 u + 1');
check(Math.abs(sp.du[2] - 0.5) < 1e-12 && sp.dv[2] === 0, 'evaluate derivatives');
check(Math.abs(Math.hypot(...sp.normal) - 1) < 1e-12, 'unit normal');
try {
  patch.evaluate(2, 0);
  check(false, 'evaluate outside the range must throw');
} catch (e) {
  check((e as NurbsPatchError).errors[0].attribute === 'u', 'out of range names u');
}

// evaluateGrid (the batch form)
const us = new Float64Array([0, 0.5, 1]);
const grid: Grid = patch.evaluateGrid(us, [0, 1]);
check(grid.points instanceof Float64Array && grid.points.length === 3 * 3 * 2, 'grid points');
check(grid.normals instanceof Float64Array && grid.normals.length === grid.points.length, 'grid normals');
const noNormals: Grid = patch.evaluateGrid([0.25], [0.75], { normals: false });
check(noNormals.normals === undefined && noNormals.points.length === 3, 'grid without normals');
const again: Grid = patch.evaluateGrid(us, [0, 1], { target: grid });
check(again.points === grid.points && again.normals === grid.normals, 'grid into a target');

// tessellate with options
const options: TessellateOptions = { tolerance: 1e-3, maxEdge: 0.5, maxTriangles: 10000 };
const mesh: Mesh = patch.tessellate(options);
check(mesh.positions instanceof Float32Array && mesh.positions.length % 3 === 0, 'positions');
check(mesh.positions64 instanceof Float64Array && mesh.positions64.length === mesh.positions.length, 'positions64');
check(mesh.normals instanceof Float32Array && mesh.normals.length === mesh.positions.length, 'normals');
check(mesh.uvs instanceof Float32Array && mesh.uvs.length * 3 === mesh.positions.length * 2, 'uvs');
check(mesh.indices instanceof Uint32Array && mesh.indices.length % 3 === 0 && mesh.indices.length > 0, 'indices');
check(mesh.maxDeviation <= mesh.tolerance && mesh.tolerance === 1e-3, 'deviation within tolerance');
check(patch.tessellate().indices.length > 0, 'tessellate without options');
try {
  patch.tessellate({ tolerance: 0 });
  check(false, 'tolerance 0 must throw');
} catch (e) {
  check((e as NurbsPatchError).errors[0].attribute === 'tolerance', 'bad tolerance is named');
}

// trimDiagramPng
const diagram: DiagramOptions = { width: 64, height: 48, mesh: true, controlPoints: true, labels: false, legend: false };
const png: Uint8Array = patch.trimDiagramPng(diagram);
check(png instanceof Uint8Array && png[1] === 0x50 && png[2] === 0x4e && png[3] === 0x47, 'PNG signature');

// toJSON
const back: PatchAttributes = patch.toJSON();
check(back.nu === 2 && Array.isArray(back.uknot) && JSON.parse(JSON.stringify(patch)).nu === 2, 'toJSON');
check(NurbsPatch.fromJSON(back).evaluate(1, 1).point[2] === 1.5, 'toJSON round-trips');

// free / Symbol.dispose
fromText.free();
try {
  fromText.evaluate(0, 0);
  check(false, 'a freed patch must throw');
} catch (e) {
  check(e instanceof Error && e.name === 'Error', 'using a freed patch is an Error, not a RuntimeError');
}
try {
  fromText.free();
  check(false, 'a second free() must throw');
} catch (e) {
  check(e instanceof Error && e.name === 'Error', 'a second free() is an Error');
}
const disposable = NurbsPatch.fromJSON(plane);
disposable[Symbol.dispose]();
patch.free();

// Misuses the declarations must reject.
function rejected(p: NurbsPatch): void {
  // @ts-expect-error: the constructor is private (patches come from fromJSON).
  new NurbsPatch();
  // @ts-expect-error: evaluate takes numbers.
  p.evaluate('0.5', 0);
  // @ts-expect-error: a misspelt tessellate option.
  p.tessellate({ tolerence: 0.1 });
  // @ts-expect-error: diagram flags are booleans.
  p.trimDiagramPng({ mesh: 1 });
  // @ts-expect-error: the grid result has no `normal` (it is `normals`).
  p.evaluateGrid([0], [0]).normal;
  // @ts-expect-error: a target holds Float64Arrays.
  p.evaluateGrid([0], [0], { target: { points: new Float32Array(3) } });
  // @ts-expect-error: counts are numbers, not strings.
  const q: PatchAttributes = { ...plane, nu: '2' };
  // @ts-expect-error: the getters are read-only.
  p.loopCount = 3;
  void q;
}
void rejected;
