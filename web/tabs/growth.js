import * as THREE from 'three';
import { $, client, downloadBytes, showError } from '../session.js';
import { clearGrowthView, crackSpec, disposeObject, setGrowthButtons, showGrowthSurface, showGrowthVectors, updateSection } from './cracks.js';
import { camera, controls, guardPick, model, raycaster, renderer, scene } from '../viewer.js';
import { registerTab } from '../tabs.js';

// ---- Growth tab (thesis chapter 6.3-6.4) ----------------------------------------------------------
// The worker holds the growth session; the page shows the grown surface in place of the model, the
// obstacle, the painted growth vectors and the ring snapshots (cut by a clipping plane).
export const growthView = {
  active: false, playing: false, surface: null, obstacle: null, vectors: null, rings: [], stepsDone: 0,
  brush: false, diag: 1, checker: null, bark: null, lastRing: 0,
  preview: null, offset: [0, 0, 0], obstacleFile: null, drag: null, previewToken: 0,
};
renderer.localClippingEnabled = true;
export const sectionPlane = new THREE.Plane(new THREE.Vector3(0, 0, -1), 0);
for (const [id, fmt] of [['growth-eccentricity', (v) => v], ['growth-obstacle-angle', (v) => `${v}°`],
  ['growth-obstacle-gap', (v) => Number(v).toFixed(2)], ['growth-brush-magnitude', (v) => v], ['growth-brush-radius', (v) => v],
  ['growth-crack-threshold', (v) => Number(v).toFixed(2)], ['growth-crack-alpha', (v) => Number(v).toFixed(2)],
  ['growth-crack-esa', (v) => `${Number(v).toFixed(2)}π`], ['growth-crack-gain', (v) => Number(v).toFixed(1)],
  ['growth-crack-curvature', (v) => Number(v).toFixed(2)], ['growth-crack-width', (v) => Number(v).toFixed(1)],
  ['growth-crack-depth', (v) => Number(v).toFixed(2)]]) {
  $(id).addEventListener('input', () => { $(`${id}-value`).textContent = fmt($(id).value); });
}

function growthOptions() {
  const num = (id) => Number($(id).value);
  return {
    speed: num('growth-speed'), subdivision: num('growth-subdivision'), c: num('growth-c'),
    eccentricity: num('growth-eccentricity'), allometric: !$('growth-constant').checked, reverse: $('growth-reverse').checked,
  };
}

export function checkerTexture() {
  if (growthView.checker) return growthView.checker;
  const c = document.createElement('canvas');
  c.width = c.height = 256;
  const g = c.getContext('2d');
  for (let y = 0; y < 8; ++y) for (let x = 0; x < 8; ++x) {
    g.fillStyle = (x + y) % 2 ? '#3b2a1d' : '#e8d6b8';
    g.fillRect(x * 32, y * 32, 32, 32);
  }
  growthView.checker = repeatingTexture(c);
  return growthView.checker;
}

// A canvas as a colour texture repeated 4 x 4 times per UV unit.
function repeatingTexture(canvas) {
  const t = new THREE.CanvasTexture(canvas);
  t.wrapS = t.wrapT = THREE.RepeatWrapping;
  t.repeat.set(4, 4);
  t.colorSpace = THREE.SRGBColorSpace;
  t.anisotropy = 4;
  return t;
}

// A tileable bark tile (seeded, so every session shows the same bark): cells of a jittered grid,
// stretched along v, with dark furrows where two cells meet (the second minus the first distance).
export function barkTexture() {
  if (growthView.bark) return growthView.bark;
  const size = 256, cellsU = 6, cellsV = 3;
  let seed = 7;
  const rand = () => ((seed = (seed * 1664525 + 1013904223) >>> 0) / 4294967296);
  const pts = [];
  for (let j = 0; j < cellsV; ++j) for (let i = 0; i < cellsU; ++i) pts.push([(i + 0.15 + 0.7 * rand()) / cellsU, (j + 0.15 + 0.7 * rand()) / cellsV, rand()]);
  const c = document.createElement('canvas');
  c.width = c.height = size;
  const g = c.getContext('2d');
  const img = g.createImageData(size, size);
  for (let y = 0; y < size; ++y) for (let x = 0; x < size; ++x) {
    const u = x / size, v = y / size;
    let d1 = 9, d2 = 9, tone = 0;
    for (const [pu, pv, t] of pts) for (const du of [-1, 0, 1]) for (const dv of [-1, 0, 1]) {
      const dx = (u - pu - du) * cellsU, dy = (v - pv - dv) * cellsV;  // distances in cells, wrapped
      const d = Math.hypot(dx, dy);
      if (d < d1) { d2 = d1; d1 = d; tone = t; } else if (d < d2) d2 = d;
    }
    const furrow = Math.min(1, (d2 - d1) / 0.35);
    const grain = 0.85 + 0.15 * Math.sin(60 * u + 9 * tone) * Math.sin(7 * v * 6.283 + 3 * tone);
    const k = (0.25 + 0.75 * furrow) * grain * (0.8 + 0.35 * tone);
    const o = 4 * (y * size + x);
    img.data[o] = Math.min(255, 120 * k + 12); img.data[o + 1] = Math.min(255, 84 * k + 8); img.data[o + 2] = Math.min(255, 56 * k + 6);
    img.data[o + 3] = 255;
  }
  g.putImageData(img, 0, 0);
  growthView.bark = repeatingTexture(c);
  return growthView.bark;
}


// ---- The obstacle before Start: a preview the user drags on the ground plane ------------------
function growthTabShown() { return !$('growth-start').closest('.tab-panel').hidden; }
function obstacleSpec() {
  const kind = $('growth-obstacle').value;
  if (kind === 'none') return null;
  const offset = [...growthView.offset];
  if (kind === 'mesh') return growthView.obstacleFile ? { kind, offset, bytes: growthView.obstacleFile.bytes, name: growthView.obstacleFile.name } : null;
  return { kind, angle: Number($('growth-obstacle-angle').value), gap: Number($('growth-obstacle-gap').value), offset };
}
function showObstacleCenter() {
  const p = growthView.preview;
  if (!p) {
    delete document.body.dataset.growthObstacleCenter;
    return;
  }
  const c = p.geometry.boundingBox.getCenter(new THREE.Vector3()).add(p.position);
  document.body.dataset.growthObstacleCenter = c.toArray().map((x) => x.toFixed(4)).join(',');
}
export async function refreshObstaclePreview() {
  const token = ++growthView.previewToken;
  disposeObject(growthView.preview);
  growthView.preview = null;
  showObstacleCenter();
  if (growthView.active || !model || !growthTabShown()) return;
  const spec = obstacleSpec();
  if (!spec) return;
  try {
    // The preview's geometry is made without the offset; the offset is the mesh's position.
    const r = await client.call('growthObstaclePreview', { obstacle: { ...spec, offset: [0, 0, 0] } });
    if (token !== growthView.previewToken || !r || growthView.active) return;
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(r.positions, 3));
    geometry.setIndex(new THREE.BufferAttribute(r.indices, 1));
    geometry.computeVertexNormals();
    geometry.computeBoundingBox();
    growthView.preview = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ color: 0xc0392b, roughness: 0.6, transparent: true, opacity: 0.7 }));
    growthView.preview.position.fromArray(growthView.offset);
    scene.add(growthView.preview);
    showObstacleCenter();
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
}
for (const id of ['growth-obstacle', 'growth-obstacle-angle', 'growth-obstacle-gap'])
  $(id).addEventListener('change', () => {
    growthView.offset = [0, 0, 0];
    refreshObstaclePreview();
  });
$('growth-obstacle-file').addEventListener('change', async () => {
  const f = $('growth-obstacle-file').files[0];
  if (!f) return;
  growthView.obstacleFile = { bytes: await f.arrayBuffer(), name: f.name };
  growthView.offset = [0, 0, 0];
  $('growth-obstacle').value = 'mesh';
  refreshObstaclePreview();
});
document.querySelectorAll('.tabs button').forEach((b) => b.addEventListener('click', () => refreshObstaclePreview()));
// Capture phase on the viewport: a press on the preview drags it (the orbit controls stay still).
$('viewport').addEventListener('pointerdown', (e) => {
  const p = growthView.preview;
  if (!p || growthView.active || e.button !== 0) return;
  const rect = renderer.domElement.getBoundingClientRect();
  raycaster.setFromCamera(new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1), camera);
  const hit = raycaster.intersectObject(p, false)[0];
  if (!hit) return;
  controls.enabled = false;
  growthView.drag = { plane: new THREE.Plane(new THREE.Vector3(0, 1, 0), -hit.point.y), start: hit.point.clone(), from: p.position.clone(), pointer: e.pointerId };
  renderer.domElement.setPointerCapture?.(e.pointerId);
  e.stopPropagation();
}, true);
renderer.domElement.addEventListener('pointermove', (e) => {
  const d = growthView.drag;
  if (!d || !growthView.preview) return;
  const rect = renderer.domElement.getBoundingClientRect();
  raycaster.setFromCamera(new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1), camera);
  const at = raycaster.ray.intersectPlane(d.plane, new THREE.Vector3());
  if (!at) return;
  growthView.preview.position.set(d.from.x + at.x - d.start.x, d.from.y, d.from.z + at.z - d.start.z);
  growthView.offset = growthView.preview.position.toArray();
  showObstacleCenter();
});
window.addEventListener('pointerup', () => {
  if (!growthView.drag) return;
  growthView.drag = null;
  controls.enabled = true;
  document.body.dataset.growthObstacleOffset = growthView.offset.map((x) => x.toFixed(4)).join(',');
});

$('growth-start').addEventListener('click', async () => {
  if (!model) return;
  clearGrowthView();
  if ($('growth-obstacle').value === 'mesh' && !growthView.obstacleFile) return showError('Choose an obstacle mesh file first.');
  const obstacle = obstacleSpec();
  const animationEvery = Math.max(0, Math.round(Number($('growth-anim-every').value) || 0));
  try {
    ++growthView.previewToken;  // a preview still on its way is not shown
    growthView.edgeLength = 0;
    const r = await client.call('growthStart', { options: growthOptions(), obstacle, animationEvery, cracks: crackSpec() });
    growthView.active = true;
    disposeObject(growthView.preview);  // the embedded obstacle replaces the preview
    growthView.preview = null;
    growthView.diag = model.mesh.geometry.boundingSphere.radius * 2;
    if (r.obstacle) {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(r.obstacle.positions, 3));
      geometry.setIndex(new THREE.BufferAttribute(r.obstacle.indices, 1));
      geometry.computeVertexNormals();
      // Flat: the remeshed obstacle's sharp edges would otherwise shade as smooth blobs.
      growthView.obstacle = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ color: 0xc0392b, roughness: 0.6, transparent: true, opacity: 0.85, flatShading: true }));
      scene.add(growthView.obstacle);
      geometry.computeBoundingBox();
      document.body.dataset.growthEmbeddedCenter = geometry.boundingBox.getCenter(new THREE.Vector3()).toArray().map((x) => x.toFixed(4)).join(',');
    }
    showGrowthSurface(r);
    updateSection();
  } catch (e) {
    if (!e.cancelled) showError(e.message);  // the model stays as it was
  }
  setGrowthButtons();
});

async function growthStepOnce(count = 1) {
  const r = await client.call('growthStep', { count });
  showGrowthSurface(r);
  if ($('growth-section').checked) updateSection();
  if ($('growth-vectors').checked) showGrowthVectors((await client.call('growthVectors')).vectors);
}

$('growth-step').addEventListener('click', async () => {
  try {
    await growthStepOnce(1);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});

$('growth-play').addEventListener('click', async () => {
  if (growthView.playing) {
    growthView.playing = false;  // the loop stops after the step in flight
    setGrowthButtons();
    return;
  }
  growthView.playing = true;
  setGrowthButtons();
  try {
    while (growthView.playing && growthView.active) {
      await growthStepOnce(2);
      await new Promise((resolve) => requestAnimationFrame(resolve));
    }
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
  growthView.playing = false;
  setGrowthButtons();
});

$('growth-reset').addEventListener('click', () => clearGrowthView());

$('growth-brush').addEventListener('click', () => {
  growthView.brush = !growthView.brush;
  $('growth-brush').setAttribute('aria-pressed', String(growthView.brush));
  document.body.dataset.growthBrush = String(growthView.brush);
});
$('growth-brush-clear').addEventListener('click', async () => {
  try {
    const r = await client.call('growthClearField');
    showGrowthVectors(r.vectors);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});
// The brush (Sec. 6.4.4): a click on the surface paints the magnitude there; a drag along the surface
// also paints the drag's direction (the growth turns that way). Capture phase: the view stays still.
export function growthSurfaceHit(e) {
  const rect = renderer.domElement.getBoundingClientRect();
  raycaster.setFromCamera(new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1), camera);
  return raycaster.intersectObject(growthView.surface, false)[0] || null;
}
$('viewport').addEventListener('pointerdown', (e) => {
  if (!growthView.brush || !growthView.surface || e.button !== 0) return;
  const hit = growthSurfaceHit(e);
  if (!hit) return;
  controls.enabled = false;
  growthView.stroke = { start: hit.point.clone(), x: e.clientX, y: e.clientY };
  e.stopPropagation();
}, true);
window.addEventListener('pointerup', async (e) => {
  const stroke = growthView.stroke;
  if (!stroke) return;
  growthView.stroke = null;
  controls.enabled = true;
  if (!growthView.surface) return;
  let direction;
  if (Math.hypot(e.clientX - stroke.x, e.clientY - stroke.y) > 4) {
    // Where the drag ended: on the surface, or on the plane through the start facing the camera.
    let end = growthSurfaceHit(e)?.point;
    if (!end) {
      const normal = camera.getWorldDirection(new THREE.Vector3());
      end = raycaster.ray.intersectPlane(new THREE.Plane().setFromNormalAndCoplanarPoint(normal, stroke.start), new THREE.Vector3());
    }
    if (end && end.distanceTo(stroke.start) > 1e-6 * growthView.diag) direction = end.clone().sub(stroke.start).normalize().toArray();
  }
  const brush = { center: stroke.start.toArray(), radius: Number($('growth-brush-radius').value) * growthView.diag,
    magnitude: Number($('growth-brush-magnitude').value), ...(direction ? { direction } : {}) };
  try {
    const r = await client.call('growthPaint', { brush });
    if (!$('growth-vectors').checked) $('growth-vectors').checked = true;
    showGrowthVectors(r.vectors);
    document.body.dataset.growthPainted = String(Number(document.body.dataset.growthPainted || 0) + 1);
    document.body.dataset.growthBrushDirection = direction ? direction.map((x) => x.toFixed(3)).join(',') : '';
  } catch (err) {
    if (!err.cancelled) showError(err.message);
  }
});

// Downloads what the worker's `op` makes (the grown surface, the animation zip) as model-name + suffix.
async function downloadGrowth(op, suffix) {
  try {
    const fileName = `${(model?.name || 'model').replace(/\.[^.]+$/, '')}${suffix}`;
    const r = await client.call(op, { fileName });
    downloadBytes(r.bytes, r.fileName);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
}
$('growth-export-anim').addEventListener('click', () => downloadGrowth('growthExportAnimation', '-growth.zip'));
$('growth-export').addEventListener('click', () => downloadGrowth('growthExport', '-grown.glb'));

registerTab({ id: 'growth', reset(reason) { if (reason !== 'load') clearGrowthView(); } });
guardPick(() => !growthView.brush);
