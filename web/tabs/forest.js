import * as THREE from 'three';
import { $, client, downloadBytes, showError } from '../session.js';
import { layoutLods, lods } from './lod.js';
import { camera, controls, frameTimes, grid, model, onFrame, scene } from '../viewer.js';
import { registerTab } from '../tabs.js';

// ---- Forest view: instances of the tree on a terrain, each drawn at the level its screen size
// asks for (the chain's screen-coverage hints 0.4, 0.13, 0.044, ...), as the thesis's Fig. 3.7.
export let forest = null;
const LEVEL_TINTS = [0xffffff, 0xff6060, 0x60ff60, 0x6080ff, 0xffff60, 0xff60ff];

function forestMaterials(m, level, tint) {
  return (m.mesh.userData.shadedMaterials ?? m.mesh.material).map((mat) => {
    const c = mat.clone();
    if (tint) c.color.multiply(new THREE.Color(LEVEL_TINTS[level % LEVEL_TINTS.length]));
    return c;
  });
}

function buildForest() {
  const sources = [model, ...lods.map((l) => l.model)];
  const box = model.mesh.geometry.boundingBox;
  const size = box.getSize(new THREE.Vector3());
  const radius = model.mesh.geometry.boundingSphere.radius;
  const count = 300, side = Math.sqrt(count) * Math.max(size.x, size.z) * 1.6;
  let seed = 7;
  const rand = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
  const positions = [];
  for (let i = 0; i < count; ++i) positions.push({ x: (rand() - 0.5) * side, z: (rand() - 0.5) * side, r: rand() * Math.PI * 2, s: 0.8 + 0.4 * rand() });
  const group = new THREE.Group();
  const tint = $('lod-forest-colour').checked;
  const levels = sources.map((m, i) => {
    const mesh = new THREE.InstancedMesh(m.mesh.geometry, forestMaterials(m, i, tint), count);
    mesh.count = 0;
    mesh.frustumCulled = false;
    group.add(mesh);
    return { mesh, triangles: m.mesh.geometry.index.count / 3 };
  });
  const ground = new THREE.Mesh(new THREE.PlaneGeometry(side * 1.2, side * 1.2),
    new THREE.MeshStandardMaterial({ color: 0x5d6b3c, roughness: 1 }));
  ground.rotation.x = -Math.PI / 2;
  ground.position.y = box.min.y;
  group.add(ground);
  scene.add(group);
  // Level k > 0 (lods[k - 1]) is drawn below its chain hint; level 0, the original, above the first.
  const hints = [Infinity, ...lods.map((l) => l.screenCoverage)];
  forest = { group, levels, positions, radius, ground, side, hints, counts: [] };
  model.mesh.visible = false;
  for (const l of lods) l.model.mesh.visible = false;
  grid.visible = false;
  camera.position.set(0, side * 0.12, side * 0.62);
  camera.near = radius / 50;
  camera.far = side * 4;
  camera.updateProjectionMatrix();
  controls.target.set(0, 0, 0);
  controls.update();
  $('forest-stats').hidden = false;
  $('lod-forest').textContent = 'Close forest view';
  document.body.dataset.forest = '1';
}

export function closeForest() {
  if (!forest) return;
  scene.remove(forest.group);
  for (const l of forest.levels) { l.mesh.dispose(); for (const m of l.mesh.material) m.dispose(); }
  forest.ground.geometry.dispose();
  forest.ground.material.dispose();
  forest = null;
  grid.visible = true;
  $('forest-stats').hidden = true;
  $('lod-forest').textContent = 'Forest view';
  document.body.dataset.forest = '';
  if (model) layoutLods();
}

const forestMatrix = new THREE.Matrix4(), forestQuat = new THREE.Quaternion(), forestUp = new THREE.Vector3(0, 1, 0);
export function updateForest(time) {
  const tanHalf = Math.tan(THREE.MathUtils.degToRad(camera.fov / 2));
  const hints = forest.hints;
  const counts = forest.levels.map(() => 0);
  const p = new THREE.Vector3();
  for (const t of forest.positions) {
    p.set(t.x, 0, t.z);
    const coverage = (t.s * forest.radius) / (Math.max(1e-6, p.distanceTo(camera.position)) * tanHalf);
    let level = 0;
    while (level + 1 < forest.levels.length && coverage < hints[level + 1]) ++level;
    forestQuat.setFromAxisAngle(forestUp, t.r);
    forestMatrix.compose(p, forestQuat, new THREE.Vector3(t.s, t.s, t.s));
    forest.levels[level].mesh.setMatrixAt(counts[level]++, forestMatrix);
  }
  let triangles = 0;
  forest.levels.forEach((l, i) => {
    l.mesh.count = counts[i];
    l.mesh.instanceMatrix.needsUpdate = true;
    triangles += counts[i] * l.triangles;
  });
  frameTimes.push(time);
  while (frameTimes.length > 30) frameTimes.shift();
  const fps = frameTimes.length > 1 ? (1000 * (frameTimes.length - 1)) / (frameTimes[frameTimes.length - 1] - frameTimes[0]) : 0;
  forest.counts = counts;
  forest.triangles = triangles;
  $('forest-stats').textContent = `${forest.positions.length} trees, ${triangles.toLocaleString('en')} triangles, ${fps.toFixed(0)} fps\n` +
    counts.map((c, i) => `${i ? 'lod' + i : 'full'}: ${c}`).join('  ');
}

$('lod-forest').addEventListener('click', () => {
  if (forest) closeForest();
  else if (model && lods.length) buildForest();
});
$('lod-forest-colour').addEventListener('change', () => {
  if (!forest) return;
  const view = { position: camera.position.clone(), target: controls.target.clone() };
  closeForest();
  buildForest();
  camera.position.copy(view.position);
  controls.target.copy(view.target);
  controls.update();
});

$('lod-overlay-button').addEventListener('click', async () => {
  const show = $('lod-show').value;
  const level = show.startsWith('lod') ? Number(show.slice(3)) - 1 : lods.length - 1;
  // The current view direction, from the model towards the eye.
  const towardEye = camera.getWorldDirection(new THREE.Vector3()).negate().toArray();
  try {
    const { rgba, resolution } = await client.call('lodOverlay', { level, towardEye, resolution: 256 });
    const canvas = $('lod-overlay');
    canvas.width = canvas.height = resolution;
    canvas.getContext('2d').putImageData(new ImageData(new Uint8ClampedArray(rgba.buffer), resolution, resolution), 0, 0);
    canvas.hidden = false;
    document.body.dataset.lodOverlay = String(level + 1);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});
$('lod-download').addEventListener('click', async () => {
  try {
    const { bytes } = await client.call('lodChain');
    const base = model.name.replace(/\.[^.]+$/, '') || 'tree';
    downloadBytes(bytes, `${base}-lod-chain.glb`);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});

registerTab({ id: 'forest' });
onFrame((time) => { if (forest) updateForest(time); });
