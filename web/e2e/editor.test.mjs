// End-to-end test of the editor in a real browser: Debian's Chromium (headless, WebGL2 on
// SwiftShader) driven by playwright-core. Serves web/dist itself on 127.0.0.1 (random port),
// waits for the app to report ready through window.__nurbsEditor (written every frame), checks
// the 3D view shows a shaded patch (pixels), then performs real mouse interactions (toggle a
// loop's sense, drag a control point, move the tolerance slider, undo, reload) and checks each
// effect through the app's state AND a changed screenshot. Screenshots: tests/artifacts/web/.
//
// Usage: node editor.test.mjs [DIST_DIR]   (build first: scripts/build-web.sh)
import http from 'node:http';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '..', '..');
const dist = path.resolve(process.argv[2] ?? path.join(repo, 'web', 'dist'));
const artifacts = path.join(repo, 'tests', 'artifacts', 'web');
fs.mkdirSync(artifacts, { recursive: true });

let failures = 0;
function check(cond, what) {
  console.log(`${cond ? 'ok  ' : 'FAIL'} ${what}`);
  if (!cond) failures++;
}

// ---- a static server for web/dist ----
const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.json': 'application/json' };
const server = http.createServer((req, res) => {
  const url = new URL(req.url, 'http://x');
  const file = path.join(dist, decodeURIComponent(url.pathname === '/' ? '/index.html' : url.pathname));
  if (!file.startsWith(dist) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) {
    res.writeHead(404); res.end(); return;
  }
  res.writeHead(200, { 'Content-Type': types[path.extname(file)] ?? 'application/octet-stream', 'Cache-Control': 'no-store' });
  fs.createReadStream(file).pipe(res);
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const base = `http://127.0.0.1:${server.address().port}/`;

const userDir = fs.mkdtempSync(path.join(os.tmpdir(), 'nurbs-editor-chromium-'));
const context = await chromium.launchPersistentContext(userDir, {
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  headless: true,
  viewport: { width: 1400, height: 900 },
  args: ['--headless=new', '--no-sandbox', '--disable-background-networking', '--disable-component-update',
    '--disable-sync', '--no-first-run', '--disable-quic', '--disable-default-apps', '--disable-extensions',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
});
const page = context.pages()[0] ?? await context.newPage();
const consoleErrors = [];
page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
page.on('pageerror', (e) => consoleErrors.push(String(e)));

const state = () => page.evaluate(() => window.__nurbsEditor);
async function waitFor(pred, what, timeout = 20000) {
  try {
    await page.waitForFunction(pred, null, { timeout, polling: 100 });
    return true;
  } catch {
    check(false, `timed out waiting for ${what}`);
    return false;
  }
}
async function settle() {
  // Let a few frames pass (the app repaints on input; nudge it with a harmless move).
  const f = (await state()).frame;
  await page.mouse.move(2, 890);
  await page.waitForFunction((f0) => window.__nurbsEditor.frame >= f0 + 2, f, { timeout: 10000 }).catch(() => {});
  await page.waitForTimeout(150);
}
async function shot(name) {
  const buf = await page.screenshot({ path: path.join(artifacts, name) });
  return PNG.sync.read(buf);
}
const center = (r) => [r[0] + r[2] / 2, r[1] + r[3] / 2];

// Region statistics: share of pixels unlike the background, number of distinct shades.
function regionStats(png, rect, bg) {
  const [x0, y0, w, h] = rect.map(Math.round);
  let diff = 0, total = 0;
  const shades = new Set();
  for (let y = y0 + 2; y < y0 + h - 2; y += 2) {
    for (let x = x0 + 2; x < x0 + w - 2; x += 2) {
      const i = (y * png.width + x) * 4;
      const [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
      total++;
      if (Math.abs(r - bg[0]) + Math.abs(g - bg[1]) + Math.abs(b - bg[2]) > 40) {
        diff++;
        shades.add(`${r >> 2},${g >> 2},${b >> 2}`);
      }
    }
  }
  return { share: diff / total, shades: shades.size };
}
function changedShare(a, b, rect) {
  const [x0, y0, w, h] = rect.map(Math.round);
  let changed = 0, total = 0;
  for (let y = y0; y < y0 + h; y += 2) {
    for (let x = x0; x < x0 + w; x += 2) {
      const i = (y * a.width + x) * 4;
      total++;
      if (Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]) > 30) changed++;
    }
  }
  return changed / total;
}

try {
  const t0 = Date.now();
  await page.goto(base);
  await waitFor(() => window.__nurbsEditor && window.__nurbsEditor.ready && window.__nurbsEditor.triangles > 0, 'the app to report ready', 60000);
  console.log(`     ready after ${Date.now() - t0} ms`);
  await settle();
  let s = await state();
  check(s.valid === true, 'the bundled example is valid');
  check(s.senses.length === 2, `the example has two trim loops (senses ${JSON.stringify(s.senses)})`);
  check(s.triangles > 50, `a mesh is shown (${s.triangles} triangles)`);

  // ---- the 3D view shows a shaded patch ----
  const img0 = await shot('01-initial.png');
  const view = s.rects.view3d;
  const st = regionStats(img0, view, [0x24, 0x27, 0x2e]);
  check(st.share > 0.1, `3D view: ${(100 * st.share).toFixed(1)}% of its pixels are not background (want > 10%)`);
  check(st.shades > 60, `3D view: ${st.shades} distinct shades (lit shading, want > 60)`);
  const dst = regionStats(img0, s.rects.diagram, [0xf4, 0xf4, 0xf2]);
  check(dst.share > 0.1, `diagram: ${(100 * dst.share).toFixed(1)}% drawn (want > 10%)`);

  // ---- toggle the outer loop's sense with a real click (keep inside -> hole: the band
  // outside it is kept instead) ----
  const tri0 = s.triangles;
  const sense0 = s.senses[0];
  await page.mouse.click(...center(s.rects.sense_0));
  await waitFor((v) => window.__nurbsEditor.senses[0] !== v, 'the sense to toggle', 10000);
  await settle();
  s = await state();
  check(s.senses[0] === 1 - sense0, `loop 0 sense toggled ${sense0} -> ${s.senses[0]}`);
  check(s.valid && s.triangles !== tri0, `re-meshed after the toggle (${tri0} -> ${s.triangles} triangles)`);
  const img1 = await shot('02-sense-toggled.png');
  const ch1 = changedShare(img0, img1, s.rects.diagram);
  check(ch1 > 0.05, `the diagram changed after the toggle (${(100 * ch1).toFixed(1)}% of pixels)`);
  const ch1v = changedShare(img0, img1, s.rects.view3d);
  check(ch1v > 0.03, `the 3D view changed after the toggle (${(100 * ch1v).toFixed(1)}% of pixels)`);

  // ---- undo restores it ----
  await page.mouse.click(...center(s.rects.undo));
  await settle();
  s = await state();
  check(s.senses[0] === sense0 && s.triangles === tri0, `undo restored the sense (${s.senses[0]}) and the mesh (${s.triangles})`);

  // ---- drag a control point in the 3D view ----
  const handle = s.handles3d.find((h) => h[0] === 15) ?? s.handles3d[Math.floor(s.handles3d.length / 2)];
  const k = handle[0];
  const p0 = s.points[k];
  const before = await shot('03-before-drag.png');
  await page.mouse.move(handle[1], handle[2]);
  await page.mouse.down();
  for (let i = 1; i <= 12; i++) {
    await page.mouse.move(handle[1], handle[2] - 6 * i);
    await page.waitForTimeout(30);
  }
  await page.mouse.up();
  await settle();
  s = await state();
  const p1 = s.points[k];
  const moved = Math.hypot(p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]);
  check(moved > 0.1, `dragging control point ${k} moved it by ${moved.toFixed(3)}`);
  check(s.valid, 'still valid after the drag');
  const img2 = await shot('04-after-drag.png');
  const ch2 = changedShare(before, img2, s.rects.view3d);
  check(ch2 > 0.01, `the 3D view changed after the drag (${(100 * ch2).toFixed(1)}% of pixels)`);
  console.log(`     re-mesh ${s.remeshMs.toFixed(2)} ms, UI frame ${s.frameMs.toFixed(2)} ms (${s.triangles} triangles)`);

  // ---- move the tolerance slider to its low end: a finer mesh ----
  const tol0 = s.tolerance, triB = s.triangles;
  const sl = s.rects.tolerance_slider;
  await page.mouse.move(sl[0] + sl[2] * 0.5, sl[1] + sl[3] / 2);
  await page.mouse.down();
  for (let i = 1; i <= 8; i++) {
    await page.mouse.move(sl[0] + sl[2] * (0.5 - 0.06 * i), sl[1] + sl[3] / 2);
    await page.waitForTimeout(30);
  }
  await page.mouse.up();
  await settle();
  s = await state();
  check(s.tolerance < tol0 * 0.5, `the slider lowered the tolerance ${tol0.toExponential(2)} -> ${s.tolerance.toExponential(2)}`);
  check(s.triangles > triB, `a finer mesh: ${triB} -> ${s.triangles} triangles`);
  check(s.maxDeviation <= s.tolerance * 1.0001, `achieved deviation ${s.maxDeviation.toExponential(2)} <= tolerance`);
  const img3 = await shot('05-fine-tolerance.png');
  check(changedShare(img2, img3, s.rects.diagram) > 0.0 || s.triangles > triB, 'the view was redrawn after the slider');

  // ---- state persists across a reload ----
  const pts = s.points[k];
  await page.waitForTimeout(2600); // > the app's auto-save interval
  await page.reload();
  await waitFor(() => window.__nurbsEditor && window.__nurbsEditor.ready, 'the app after reload', 60000);
  await settle();
  s = await state();
  const same = Math.hypot(...[0, 1, 2].map((c) => s.points[k][c] - pts[c]));
  check(same < 1e-9, `the dragged point persisted across the reload (off by ${same})`);
  check(Math.abs(s.tolerance - tol0) > 1e-12, 'the tolerance persisted across the reload');
  await shot('06-after-reload.png');

  // ---- performance: a 10x10 bicubic with 3 trim loops at the default tolerance ----
  for (const [name, times] of [['add_nu', 4], ['add_nv', 4], ['add_circle', 1], ['tolerance_default', 1]]) {
    for (let i = 0; i < times; i++) {
      const r0 = (await state()).revision;
      await page.mouse.click(...center((await state()).rects[name]));
      await settle();
      if (name !== 'tolerance_default') await waitFor((r) => window.__nurbsEditor.revision > r, `${name} to apply`, 5000).catch(() => {});
    }
  }
  s = await state();
  const np = s.points.length;
  check(np === 100 && s.senses.length === 3 && s.valid, `built a 10x10 patch with 3 loops (${np} points, ${s.senses.length} loops, valid ${s.valid})`);
  await shot('07-10x10-three-loops.png');
  const hk = s.handles3d.find((h) => h[0] === 44) ?? s.handles3d[40];
  const samples = [];
  await page.mouse.move(hk[1], hk[2]);
  await page.mouse.down();
  for (let i = 1; i <= 20; i++) {
    await page.mouse.move(hk[1] + 2 * i, hk[2] - 3 * i);
    await page.waitForTimeout(40);
    const t = await state();
    samples.push([t.remeshMs, t.frameMs]);
  }
  await page.mouse.up();
  await settle();
  s = await state();
  const med = (xs) => xs.slice().sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  const remesh = samples.map((x) => x[0]), frame = samples.map((x) => x[1]);
  console.log(`     10x10, 3 loops, default tolerance: ${s.triangles} triangles; re-mesh median ${med(remesh).toFixed(2)} ms (max ${Math.max(...remesh).toFixed(2)}), UI frame incl. re-mesh median ${med(frame).toFixed(2)} ms (max ${Math.max(...frame).toFixed(2)}) [SwiftShader, shared machine; figures only, not asserted]`);
  await shot('08-10x10-after-drag.png');

  // ---- the File menu: downloads (save JSON, OBJ, GLB, PNG) and opening a file ----
  async function openMenu(menu, item) {
    await settle();
    const f0 = (await state()).frame;
    await page.mouse.click(...center((await state()).rects[menu]));
    // A fresh frame with the menu open (the global of an idle app can be stale).
    await page.waitForFunction(([n, f]) => window.__nurbsEditor.frame >= f + 2 && window.__nurbsEditor.rects[n], [item, f0], { timeout: 5000 });
    await page.waitForTimeout(100);
    return (await state()).rects[item];
  }
  async function download(item) {
    const rect = await openMenu('menu_file', item);
    await shot(`menu-${item}.png`);
    const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 15000 }), page.mouse.click(...center(rect))]);
    await settle();
    return { name: dl.suggestedFilename(), bytes: fs.readFileSync(await dl.path()) };
  }
  s = await state();
  const saved = await download('file_save');
  const doc = JSON.parse(saved.bytes.toString('utf8'));
  check(saved.name === 'patch.json' && doc.nu * doc.nv === s.points.length && doc['trimcurves.nloops'] === s.senses.length,
    `Save JSON downloaded the document (${saved.name}: nu ${doc.nu} x nv ${doc.nv}, ${doc['trimcurves.nloops']} loops)`);
  const obj = (await download('file_obj')).bytes.toString('utf8');
  const nv = obj.split('\n').filter((l) => l.startsWith('v ')).length;
  const nf = obj.split('\n').filter((l) => l.startsWith('f ')).length;
  check(nv === s.vertices && nf === s.triangles, `OBJ export: ${nv} vertices, ${nf} faces (app: ${s.vertices}, ${s.triangles})`);
  const glb = (await download('file_glb')).bytes;
  check(glb.subarray(0, 4).toString('latin1') === 'glTF', `GLB export starts with glTF (${glb.length} bytes)`);
  const png = (await download('file_png')).bytes;
  const pimg = PNG.sync.read(png);
  check(pimg.width === 1024 && pimg.height === 1024, `PNG diagram export: ${pimg.width}x${pimg.height}`);
  fs.writeFileSync(path.join(artifacts, '09-exported-diagram.png'), png);

  check(consoleErrors.length === 0, `no console errors (${consoleErrors.slice(0, 3).join(' | ')})`);
} catch (e) {
  check(false, `exception: ${e.stack ?? e}`);
} finally {
  await context.close();
  server.close();
  fs.rmSync(userDir, { recursive: true, force: true });
}
console.log(failures ? `\n${failures} check(s) FAILED` : '\nall editor e2e checks passed');
process.exit(failures ? 1 : 0);
