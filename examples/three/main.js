// The three.js example of nurbs-patch: load a patch in the attribute form, tessellate it, show
// it shaded, and show its trim diagram beside it. `?patch=<name>` picks another file of
// examples/patches/. When done, `window.nurbsExample` holds a summary (the browser test waits
// for it).
import * as THREE from 'three';
import { NurbsPatch } from 'nurbs-patch';

const status = document.getElementById('status');
const name = new URLSearchParams(location.search).get('patch') ?? 'trimmed-bicubic';

try {
  const text = await (await fetch(`../patches/${encodeURIComponent(name)}.json`)).text();
  // Throws an Error listing every problem (its .errors: [{attribute, index, kind, message}]).
  const patch = NurbsPatch.fromJSON(text);

  // Tolerance in model units: 1e-3 of the size of the patch, measured on a coarse grid of
  // surface points (evaluateGrid returns a Float64Array of x, y, z per point).
  const [u0, u1] = patch.uRange;
  const [v0, v1] = patch.vRange;
  const steps = (a, b) => Array.from({ length: 9 }, (_, k) => a + ((b - a) * k) / 8);
  const { points } = patch.evaluateGrid(steps(u0, u1), steps(v0, v1));
  const box = new THREE.Box3().setFromArray(points);
  const tolerance = 1e-3 * box.getSize(new THREE.Vector3()).length();
  const mesh = patch.tessellate({ tolerance });

  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(mesh.positions, 3));
  geometry.setAttribute('normal', new THREE.BufferAttribute(mesh.normals, 3));
  geometry.setAttribute('uv', new THREE.BufferAttribute(mesh.uvs, 2));
  geometry.setIndex(new THREE.BufferAttribute(mesh.indices, 1));
  geometry.computeBoundingSphere();

  const canvas = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(canvas.width, canvas.height, false);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x1d2230);
  const surface = new THREE.Mesh(
    geometry,
    new THREE.MeshStandardMaterial({ color: 0xe0a040, roughness: 0.55, metalness: 0.1, side: THREE.DoubleSide }),
  );
  scene.add(surface);
  const wire = new THREE.LineSegments(
    new THREE.WireframeGeometry(geometry),
    new THREE.LineBasicMaterial({ color: 0x000000, transparent: true, opacity: 0.15 }),
  );
  scene.add(wire);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x334455, 1.2));
  const sun = new THREE.DirectionalLight(0xffffff, 2.0);
  sun.position.set(1, -2, 3);
  scene.add(sun);

  const { center, radius } = geometry.boundingSphere;
  const camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, radius / 100, radius * 100);
  camera.up.set(0, 0, 1);
  const distance = (1.15 * radius) / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2));
  camera.position.copy(center).add(new THREE.Vector3(0.9, -1.6, 1.3).normalize().multiplyScalar(distance));
  camera.lookAt(center);
  renderer.render(scene, camera);

  const png = patch.trimDiagramPng({ width: 384, height: 384 });
  const img = document.getElementById('diagram');
  await new Promise((resolve, reject) => {
    img.onload = resolve;
    img.onerror = () => reject(new Error('the trim diagram PNG did not decode'));
    img.src = URL.createObjectURL(new Blob([png], { type: 'image/png' }));
  });

  const summary = {
    patch: name,
    vertices: mesh.positions.length / 3,
    triangles: mesh.indices.length / 3,
    tolerance,
    maxDeviation: mesh.maxDeviation,
    diagramBytes: png.length,
  };
  status.textContent = `${name}: ${summary.triangles} triangles, ${summary.vertices} vertices, ` +
    `max deviation ${mesh.maxDeviation.toExponential(2)} (tolerance ${tolerance.toExponential(2)})`;
  patch.free();
  window.nurbsExample = summary;
} catch (e) {
  status.className = 'error';
  status.textContent = `${e.message}`;
  window.nurbsExample = { error: e.message, errors: e.errors ?? null };
}
