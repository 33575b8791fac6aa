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
async function waitFor(pred, what, timeout = 20000, arg = null) {
  try {
    await page.waitForFunction(pred, arg, { timeout, polling: 100 });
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
// Waits until the app has drawn `n` more frames (nudging it with harmless pointer moves: an idle
// egui app does not repaint, and its published state is that of its last frame).
async function frames(n = 2) {
  const f = (await state()).frame;
  for (let i = 0; i < 50; i++) {
    await page.mouse.move(2 + (i % 2), 890);
    if ((await state()).frame >= f + n) return true;
    await page.waitForTimeout(20);
  }
  return false;
}
// The rect of a widget once it has been the same in 3 consecutive frames (a popup menu is laid
// out invisibly in its first frame and may move before it settles).
async function stableRect(name, timeout = 10000) {
  const t0 = Date.now();
  let last = null, same = 0;
  while (Date.now() - t0 < timeout) {
    await frames(1);
    const r = (await state()).rects[name];
    if (r && last && r.every((x, i) => Math.abs(x - last[i]) < 0.5)) {
      if (++same >= 2) return r;
    } else {
      same = 0;
    }
    last = r;
  }
  throw new Error(`the widget ${name} did not appear/settle`);
}
async function shot(name) {
  const buf = await page.screenshot({ path: path.join(artifacts, name) });
  return PNG.sync.read(buf);
}
const center = (r) => [r[0] + r[2] / 2, r[1] + r[3] / 2];
// Opens a top menu and returns the settled rect of one of its items.
async function openMenu(menu, item) {
  for (let attempt = 0; attempt < 3; attempt++) {
    await page.mouse.click(...center(await stableRect(menu)));
    // A frame with the item (the menu opened), then the item's settled rect.
    for (let i = 0; i < 40 && !(await state()).rects[item]; i++) await frames(1);
    if ((await state()).rects[item]) return await stableRect(item, 30000);
  }
  throw new Error(`menu ${menu}: no ${item}`);
}
const med = (xs) => xs.slice().sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const p95 = (xs) => xs.slice().sort((a, b) => a - b)[Math.min(xs.length - 1, Math.floor(xs.length * 0.95))];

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
  console.log(`     ready after ${Date.now() - t0} ms; WebGL ${JSON.stringify(await page.evaluate(() => window.__nurbsRenderer))}`);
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
  await waitFor((v) => window.__nurbsEditor.senses[0] !== v, 'the sense to toggle', 20000, sense0);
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
  const p44 = s.points[hk[0]];
  await page.mouse.move(hk[1], hk[2]);
  await page.mouse.down();
  for (let i = 1; i <= 10; i++) {
    await page.mouse.move(hk[1] + 2 * i, hk[2] - 3 * i);
    await page.waitForTimeout(30);
  }
  await page.mouse.up();
  await settle();
  s = await state();
  check(Math.hypot(...[0, 1, 2].map((c) => s.points[hk[0]][c] - p44[c])) > 1e-3 && s.valid, `dragged point ${hk[0]} of the built 10x10 patch`);
  await shot('08-10x10-after-drag.png');

  // ---- the examples menu: pick the bundled 10x10 bicubic with 3 trim loops ----
  const exName = 'trimmed-10x10-3loops.json';
  const exText = JSON.parse(fs.readFileSync(path.join(repo, 'examples', 'patches', exName), 'utf8'));
  const beforeEx = await shot('10-before-example.png');
  const rev0 = s.revision;
  // egui drops a click whose press and release are more than 0.8 s apart in its frames (a
  // heavily loaded machine): pick the item again if nothing happened.
  for (let attempt = 0; attempt < 3 && (await state()).revision === rev0; attempt++) {
    await page.mouse.click(...center(await openMenu('menu_examples', `example_${exName}`)));
    for (let i = 0; i < 20 && (await state()).revision === rev0; i++) await frames(1);
  }
  await waitFor((r) => window.__nurbsEditor.revision > r, 'the example to load', 30000, rev0) && await frames(3);
  s = await state();
  const exPts = exText.P.length / 3;
  check(s.valid && s.points.length === exPts && s.senses.length === exText['trimcurves.sense'].length
    && Math.abs(s.points[11][2] - exText.P[35]) < 1e-12,
  `Examples menu loaded ${exName} (${s.points.length} points, ${s.senses.length} loops, ${s.triangles} triangles)`);
  const imgEx = await shot('11-example-10x10-3loops.png');
  const chEx = changedShare(beforeEx, imgEx, s.rects.diagram);
  check(chEx > 0.05, `the diagram changed after picking the example (${(100 * chEx).toFixed(1)}% of pixels)`);

  // ---- performance: drag a control point of that example at the default tolerance; the page
  // samples the app's published timings on every animation frame ----
  if (s.toleranceRel !== 1e-3) {
    await page.mouse.click(...center(s.rects.tolerance_default));
    await frames(2);
  }
  s = await state();
  const hp = s.handles3d.find((h) => h[0] === 44) ?? s.handles3d[40];
  await page.evaluate(() => {
    window.__samples = [];
    let last = -1;
    const tick = (t) => {
      if (!window.__samples) return;
      const e = window.__nurbsEditor;
      if (e && e.frame !== last) {
        last = e.frame;
        window.__samples.push({ t, frame: e.frame, remeshCount: e.remeshCount, ...e.timings });
      }
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  await page.mouse.move(hp[1], hp[2]);
  await page.mouse.down();
  for (let i = 1; i <= 60; i++) {
    await page.mouse.move(hp[1] + (i % 20) * 1.5, hp[2] - (i % 20) * 2.5);
    await page.waitForTimeout(16);
  }
  await page.mouse.up();
  await frames(3);
  const samples = await page.evaluate(() => { const s = window.__samples; window.__samples = null; return s; });
  s = await state();
  // Frames that re-meshed; a frame's full CPU time is reported by eframe in the next frame.
  const remeshed = [], cpu = [], intervals = [];
  for (let i = 1; i < samples.length; i++) {
    if (samples[i].remeshCount !== samples[i - 1].remeshCount) {
      remeshed.push(samples[i]);
      if (i + 1 < samples.length && samples[i + 1].frame === samples[i].frame + 1) cpu.push(samples[i + 1].cpu_frame);
      intervals.push(samples[i].t - samples[i - 1].t);
    }
  }
  check(remeshed.length >= 10, `the drag re-meshed in ${remeshed.length} frames (${s.triangles} triangles)`);
  const fig = (name, xs) => `${name} median ${med(xs).toFixed(2)} ms, p95 ${p95(xs).toFixed(2)} ms`;
  if (remeshed.length) {
    const col = (k) => remeshed.map((x) => x[k]);
    console.log(`     ${exName}, default tolerance, ${s.triangles} triangles, ${remeshed.length} re-meshing frames while dragging P44:`);
    console.log(`       ${fig('validate', col('validate'))}; ${fig('tessellate', col('tessellate'))}; ${fig('isoparms', col('isoparms'))}; ${fig('buffers', col('buffers'))}`);
    console.log(`       ${fig('re-mesh', col('remesh'))}; ${fig('scene', col('scene'))}; ${fig('panels', col('panels'))}; ${fig('views', col('views'))}; ${fig('publish', col('publish'))}`);
    console.log(`       ${fig('UI pass', col('ui'))}; ${fig('frame CPU (eframe, incl. paint)', cpu.length ? cpu : [0])}; ${fig('interval since the previous frame', intervals)}`);
    console.log(`       [headless Chromium, WebGL on SwiftShader, load ${os.loadavg().map((x) => x.toFixed(2)).join(' ')}; figures only, not asserted]`);
    fs.writeFileSync(path.join(artifacts, 'drag-timings.json'), JSON.stringify({ example: exName, triangles: s.triangles, load: os.loadavg(), samples }, null, 1));
  }
  await shot('12-example-after-drag.png');

  // ---- File > Open JSON…: the real <input type=file> the app creates, through the file chooser ----
  const openName = 'islands.json';
  const openText = JSON.parse(fs.readFileSync(path.join(repo, 'examples', 'patches', openName), 'utf8'));
  const beforeOpen = await shot('13-before-open.png');
  let chooser = null;
  for (let attempt = 0; attempt < 3 && !chooser; attempt++) {
    const openRect = await openMenu('menu_file', 'file_open');
    [chooser] = await Promise.all([page.waitForEvent('filechooser', { timeout: 20000 }).catch(() => null), page.mouse.click(...center(openRect))]);
  }
  const openPath = path.join(repo, 'examples', 'patches', openName);
  if (chooser) {
    check(!chooser.isMultiple(), 'the file picker asks for one file');
    await chooser.setFiles(openPath);
  } else {
    // Chromium shows no chooser without a fresh user activation (a click egui handled too late
    // on a loaded machine): set the file on the <input type=file> the app created instead.
    const inputs = await page.locator('input[type=file]').count();
    check(inputs > 0, `File > Open JSON… created an <input type=file> (${inputs}; no chooser event)`);
    if (inputs > 0) await page.locator('input[type=file]').last().setInputFiles(openPath);
  }
  for (let i = 0; i < 100 && (await state()).status !== `opened ${openName}`; i++) await frames(1);
  await frames(3);
  s = await state();
  const openPts = (openText.P ?? openText.Pw).length / (openText.P ? 3 : 4);
  check(s.valid && s.points.length === openPts && s.senses.length === openText['trimcurves.sense'].length,
    `opened ${openName} through the file picker (${s.points.length} points, ${s.senses.length} loops, status "${s.status}")`);
  const imgOpen = await shot('14-opened-file.png');
  const chOpen = changedShare(beforeOpen, imgOpen, s.rects.diagram);
  check(chOpen > 0.05, `the diagram changed after opening the file (${(100 * chOpen).toFixed(1)}% of pixels)`);

  // ---- the File menu: downloads (save JSON, OBJ, GLB, PNG) and opening a file ----
  async function download(item) {
    const rect = await openMenu('menu_file', item);
    await shot(`15-menu-${item}.png`);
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
  fs.writeFileSync(path.join(artifacts, '16-exported-diagram.png'), png);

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
