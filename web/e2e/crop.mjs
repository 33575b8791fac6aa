// Crops the e2e's screenshots to the editor's views for docs/ (the README's pictures):
// node web/e2e/crop.mjs  (after the e2e; reads tests/artifacts/web/, writes docs/editor-*.png).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { PNG } from 'pngjs';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const art = path.join(repo, 'tests', 'artifacts', 'web');
// The central panel of the e2e's 1400x900 page (the 3D view and the diagram), below the menu.
const [x0, y0, w, h] = [364, 32, 1036, 834];
const shots = [['21-gaussian.png', 'editor-gaussian.png'], ['22-mean.png', 'editor-mean.png'],
  ['24-zebra.png', 'editor-zebra.png'], ['26b-deviation.png', 'editor-deviation.png'],
  ['28-hover-diagram.png', 'editor-linked.png'],
  ['30-focus-knot.png', 'editor-focus-knot.png']];
// Whole pages (the panels show what the picture is about).
for (const [from, to] of [['40-model-closed.png', 'editor-model.png'], ['41c-formats-docs.png', 'editor-formats.png']]) {
  fs.copyFileSync(path.join(art, from), path.join(repo, 'docs', to));
  console.log(`docs/${to}: the whole page of ${from}`);
}
for (const [from, to] of shots) {
  const src = PNG.sync.read(fs.readFileSync(path.join(art, from)));
  const out = new PNG({ width: w, height: h });
  PNG.bitblt(src, out, x0, y0, w, h, 0, 0);
  fs.writeFileSync(path.join(repo, 'docs', to), PNG.sync.write(out, { colorType: 2 }));
  console.log(`docs/${to}: ${w}x${h} from ${from}`);
}
