// Browser test of the npm package's browser entry (pkg/browser.js, top-level await init):
// serves the repository on 127.0.0.1 (random port), opens examples/three/ in Debian's headless
// Chromium, waits for the page's summary, and checks the pixels of the WebGL canvas show a shaded
// mesh and the trim diagram image decoded. Saves a screenshot to tests/artifacts/.
import { createServer } from 'node:http';
import { readFile, mkdir, mkdtemp, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join, normalize, extname, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';

const ROOT = normalize(join(dirname(fileURLToPath(import.meta.url)), '..', '..'));
const TYPES = {
  '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.json': 'application/json',
  '.wasm': 'application/wasm', '.png': 'image/png', '.css': 'text/css',
};

const server = createServer(async (req, res) => {
  const path = normalize(join(ROOT, decodeURIComponent(new URL(req.url, 'http://x').pathname)));
  if (!path.startsWith(ROOT)) {
    res.writeHead(403).end();
    return;
  }
  try {
    const file = path.endsWith('/') ? join(path, 'index.html') : path;
    const body = await readFile(file);
    res.writeHead(200, { 'content-type': TYPES[extname(file)] ?? 'application/octet-stream' }).end(body);
  } catch {
    res.writeHead(404).end('not found');
  }
});
await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const base = `http://127.0.0.1:${server.address().port}`;

const profile = await mkdtemp(join(tmpdir(), 'nurbs-chromium-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: '/usr/bin/chromium',
  headless: true,
  viewport: { width: 1100, height: 620 },
  args: [
    '--headless=new', '--no-sandbox', '--disable-background-networking', '--disable-component-update',
    '--disable-sync', '--no-first-run', '--disable-quic', '--disable-default-apps', '--disable-extensions',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist',
  ],
});

let failed = false;
try {
  for (const patch of ['trimmed-bicubic', 'quarter-cylinder']) {
    const page = await context.newPage();
    const problems = [];
    page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
    page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
    page.on('response', (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()} ${r.url()}`); });
    const t0 = Date.now();
    await page.goto(`${base}/examples/three/index.html?patch=${patch}`);
    await page.waitForFunction(() => window.nurbsExample !== undefined, null, { timeout: 60000 });
    const summary = await page.evaluate(() => window.nurbsExample);
    console.log(`${patch}: ${JSON.stringify(summary)} (${Date.now() - t0} ms)`);
    assert.equal(summary.error, undefined, `page error: ${summary.error}`);
    assert.ok(summary.triangles > 10, 'a mesh with triangles');
    assert.ok(summary.maxDeviation <= summary.tolerance);

    // Read the canvas back (preserveDrawingBuffer) and look at its pixels: the mesh must cover a
    // good part of it, differ from the background, and be shaded (many distinct colours).
    const stats = await page.evaluate(() => {
      const src = document.getElementById('view');
      const c = document.createElement('canvas');
      c.width = src.width;
      c.height = src.height;
      const g = c.getContext('2d');
      g.drawImage(src, 0, 0);
      const d = g.getImageData(0, 0, c.width, c.height).data;
      const bg = [0x1d, 0x22, 0x30];
      let covered = 0;
      const colours = new Set();
      for (let i = 0; i < d.length; i += 4) {
        if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 40) {
          covered += 1;
          colours.add((d[i] >> 3) * 1024 + (d[i + 1] >> 3) * 32 + (d[i + 2] >> 3));
        }
      }
      const img = document.getElementById('diagram');
      return { fraction: covered / (c.width * c.height), colours: colours.size, diagram: [img.naturalWidth, img.naturalHeight] };
    });
    console.log(`${patch}: canvas ${JSON.stringify(stats)}`);
    assert.ok(stats.fraction > 0.05, `the mesh covers ${stats.fraction} of the canvas`);
    assert.ok(stats.colours > 20, `shaded: ${stats.colours} colours`);
    assert.deepEqual(stats.diagram, [384, 384], 'the trim diagram decoded');
    assert.deepEqual(problems, [], 'no page errors');

    await mkdir(join(ROOT, 'tests', 'artifacts'), { recursive: true });
    const shot = join(ROOT, 'tests', 'artifacts', `pkg-browser-${patch}.png`);
    await page.screenshot({ path: shot });
    console.log(`screenshot: ${shot}`);
    await page.close();
  }
} catch (e) {
  failed = true;
  console.error(e);
} finally {
  await context.close();
  server.close();
  await rm(profile, { recursive: true, force: true });
}
if (failed) process.exit(1);
console.log('browser test of the package passed');
