import * as THREE from 'three';
import { $, client, showError } from '../session.js';
import { closeForest } from './forest.js';
import { buildModel, camera, controls, model, scene } from '../viewer.js';
import { registerTab } from '../tabs.js';

// ---- LoD tab -------------------------------------------------------------------------------------
export let lods = []; // [{model, stats, f1}] per level, finest first

function disposeModel(m) {
  scene.remove(m.mesh);
  m.mesh.geometry.dispose();
  for (const mat of m.mesh.material) { mat.map?.dispose(); mat.dispose(); }
}

export function clearLods() {
  for (const l of lods) disposeModel(l.model);
  lods = [];
  closeForest();
  $('lod-evaluate').disabled = $('lod-download').disabled = $('lod-overlay-button').disabled = $('lod-forest').disabled = true;
  $('lod-overlay').hidden = true;
  $('lod-table').replaceChildren();
  $('lod-boxplot').hidden = true;
  $('lod-show').replaceChildren(Object.assign(document.createElement('option'), { value: 'all', textContent: 'original and levels side by side' }));
  if (model) model.mesh.visible = true;
}

export function layoutLods() {
  if (!model) return;
  const show = $('lod-show').value;
  const box = model.mesh.geometry.boundingBox;
  const step = (box.max.x - box.min.x) * 1.15;
  model.mesh.visible = show === 'all' || show === 'original';
  model.mesh.position.set(0, 0, 0);
  lods.forEach((l, i) => {
    l.model.mesh.visible = show === 'all' || show === `lod${i + 1}`;
    l.model.mesh.position.set(show === 'all' ? (i + 1) * step : 0, 0, 0);
  });
  // Frame what is visible.
  const all = new THREE.Box3();
  for (const m of [model, ...lods.map((l) => l.model)]) if (m.mesh.visible) all.expandByObject(m.mesh);
  const sphere = all.getBoundingSphere(new THREE.Sphere());
  const dist = sphere.radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2)) * 1.05;
  camera.position.copy(sphere.center).addScaledVector(new THREE.Vector3(0, 0.25, 1).normalize(), dist);
  camera.near = dist / 100;
  camera.far = dist * 100;
  camera.updateProjectionMatrix();
  controls.target.copy(sphere.center);
  controls.update();
}

function renderLodTable() {
  const head = ['', 'triangles', 'billboards', 'F1 mean', 'F1 worst'];
  const rows = [['original', model.info.triangles.toLocaleString('en'), '–', '1', '1'],
    ...lods.map((l, i) => [`lod${i + 1}`, l.stats.triangles.toLocaleString('en'), String(l.stats.billboards),
      l.f1 ? l.f1.mean.toFixed(3) : '', l.f1 ? l.f1.min.toFixed(3) : ''])];
  const table = $('lod-table');
  table.replaceChildren(...[head, ...rows].map((r, ri) => {
    const tr = document.createElement('tr');
    for (const c of r) tr.appendChild(Object.assign(document.createElement(ri ? 'td' : 'th'), { textContent: c }));
    return tr;
  }));
}

function drawBoxplot() {
  const canvas = $('lod-boxplot');
  canvas.hidden = false;
  const g = canvas.getContext('2d');
  const W = canvas.width, H = canvas.height, left = 34, bottom = 18, top = 8;
  g.fillStyle = '#1b1e22';
  g.fillRect(0, 0, W, H);
  const lo = Math.min(0.7, ...lods.map((l) => l.f1.min)), hi = 1;
  const y = (v) => top + (H - top - bottom) * (hi - v) / (hi - lo);
  g.strokeStyle = '#555b63';
  g.fillStyle = '#9aa3ad';
  g.font = '10px sans-serif';
  for (let k = 0; k <= 4; ++k) {
    const v = lo + (hi - lo) * k / 4;
    g.beginPath(); g.moveTo(left, y(v)); g.lineTo(W - 4, y(v)); g.stroke();
    g.fillText(v.toFixed(2), 2, y(v) + 3);
  }
  const slot = (W - left) / lods.length;
  lods.forEach((l, i) => {
    const cx = left + slot * (i + 0.5), w = Math.min(28, slot * 0.5), d = l.f1;
    g.strokeStyle = '#e8a33d';
    g.beginPath(); g.moveTo(cx, y(d.min)); g.lineTo(cx, y(d.q1)); g.moveTo(cx, y(d.q3)); g.lineTo(cx, y(d.max)); g.stroke();
    g.strokeRect(cx - w / 2, y(d.q3), w, Math.max(1, y(d.q1) - y(d.q3)));
    g.beginPath(); g.moveTo(cx - w / 2, y(d.median)); g.lineTo(cx + w / 2, y(d.median)); g.stroke();
    g.fillStyle = '#e6e6e6';
    g.fillText(`lod${i + 1}`, cx - 10, H - 4);
  });
}

$('lod-build').addEventListener('click', async () => {
  if (!model) return;
  const levels = $('lod-levels').value.split(',').map((x) => x.trim()).filter(Boolean).map(Number);
  const budget = Number($('lod-budget').value);  // the core checks both (a message naming the option)
  try {
    const result = await client.call('lod', { levels, budget, occlusion: $('lod-occlusion').checked,
      atlasTexels: Number($('lod-atlas').value) });
    clearLods();
    lods = result.map((r) => ({ model: buildModel(r), stats: r.stats, screenCoverage: r.screenCoverage, f1: null }));
    for (const l of lods) scene.add(l.model.mesh);
    const show = $('lod-show');
    show.append(Object.assign(document.createElement('option'), { value: 'original', textContent: 'original' }),
      ...lods.map((_, i) => Object.assign(document.createElement('option'), { value: `lod${i + 1}`, textContent: `lod${i + 1}` })));
    layoutLods();
    renderLodTable();
    $('lod-evaluate').disabled = $('lod-download').disabled = $('lod-overlay-button').disabled = $('lod-forest').disabled = false;
    document.body.dataset.lods = String(lods.length);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});
$('lod-show').addEventListener('change', layoutLods);
$('lod-evaluate').addEventListener('click', async () => {
  try {
    const reports = await client.call('lodEvaluate', { views: 24, resolution: 192, mode: 'alpha' });
    reports.forEach((r, i) => { if (lods[i]) lods[i].f1 = r.f1; });
    renderLodTable();
    drawBoxplot();
    document.body.dataset.lodEvaluated = '1';
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});

// The worker's levels belong to the model shown.
registerTab({ id: 'lod', reset(reason) { if (reason !== 'load') clearLods(); } });
