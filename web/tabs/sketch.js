import * as THREE from 'three';
import { $, client, setCurrentSource, showError } from '../session.js';
import { editGroups, runGrouping } from './gestalt.js';
import { downloadCurrent } from '../toolbar.js';
import { buildModel, camera, controls, model, scene, showModel, sun, viewport } from '../viewer.js';
import { registerTab } from '../tabs.js';

// ---- sketching (thesis Sec. 5.5.2): strokes on an SVG layer over the view ---------------------------
const sketchLayer = $('sketch-layer');
let strokes = []; // [{points: [[x, y, t], ...], el}]
let drawing = null;
let sketching = false;
export let layerMode = null; // 'sketch' | 'lasso' | 'direction' | null: what strokes on the layer are for
let lasso = null; // the last lasso, as a sketch (camera and one stroke)
export let direction = null; // [x, y, z] preferred by the user, or null
const MODE_BUTTONS = { sketch: 'gestalt-sketch-mode', lasso: 'gestalt-lasso-mode', direction: 'gestalt-direction-mode',
  cut: 'gestalt-cut-mode', join: 'gestalt-join-mode' };

function setLayerMode(mode) {
  layerMode = mode;
  sketching = mode === 'sketch';
  for (const [m, id] of Object.entries(MODE_BUTTONS)) $(id).setAttribute('aria-pressed', String(m === mode));
  sketchLayer.toggleAttribute('hidden', !mode);  // an SVG element has no `hidden` property
  controls.enabled = !mode;
  document.body.dataset.sketchMode = mode || '';
  if (mode !== 'lasso') sketchLayer.querySelectorAll('polyline.lasso').forEach((el) => el.remove());
}
function setSketchMode(on) { setLayerMode(on ? 'sketch' : null); }
function clearStrokes() {
  strokes = [];
  sketchLayer.querySelectorAll('polyline:not(.lasso)').forEach((el) => el.remove());
  $('gestalt-sketch-apply').disabled = true;
  $('gestalt-sketch-clear').disabled = true;
}
for (const [m, id] of Object.entries(MODE_BUTTONS)) $(id).addEventListener('click', () => setLayerMode(layerMode === m ? null : m));
$('gestalt-sketch-clear').addEventListener('click', clearStrokes);
sketchLayer.addEventListener('pointerdown', (e) => {
  const r = sketchLayer.getBoundingClientRect();
  const el = document.createElementNS('http://www.w3.org/2000/svg', 'polyline');
  if (layerMode === 'lasso') {
    sketchLayer.querySelectorAll('polyline.lasso').forEach((old) => old.remove());
    el.classList.add('lasso');
  }
  sketchLayer.appendChild(el);
  drawing = { points: [], el };
  sketchLayer.setPointerCapture(e.pointerId);
  addPoint(e, r);
});
function addPoint(e, r) {
  drawing.points.push([e.clientX - r.left, e.clientY - r.top, performance.now() / 1000]);
  drawing.el.setAttribute('points', drawing.points.map((p) => `${p[0]},${p[1]}`).join(' '));
}
sketchLayer.addEventListener('pointermove', (e) => { if (drawing) addPoint(e, sketchLayer.getBoundingClientRect()); });
sketchLayer.addEventListener('pointerup', () => {
  if (!drawing) return;
  const done = drawing;
  drawing = null;
  if (done.points.length < 2) {
    done.el.remove();
    return;
  }
  if (layerMode === 'lasso') {
    lasso = { ...currentSketch(), strokes: [{ points: done.points }] };  // with the camera it was drawn in
    $('gestalt-auto-result').textContent = 'Lasso drawn: Auto-abstract works inside it.';
    return;
  }
  if (layerMode === 'direction') {
    done.el.remove();
    setLayerMode(null);
    setDirection(strokeDirection(done.points));
    return;
  }
  if (layerMode === 'cut' || layerMode === 'join') {
    done.el.remove();
    editGroups(layerMode, { ...currentSketch(), strokes: [{ points: done.points }] });
    return;
  }
  strokes.push(done);
  $('gestalt-sketch-apply').disabled = strokes.length === 0;
  $('gestalt-sketch-clear').disabled = strokes.length === 0;
});

// A line on the screen as a direction in the world: its ends unprojected at the depth of the
// orbit centre.
function strokeDirection(points) {
  const w = viewport.clientWidth, h = viewport.clientHeight;
  const depth = controls.target.clone().project(camera).z;
  const at = ([x, y]) => new THREE.Vector3(x / w * 2 - 1, 1 - y / h * 2, depth).unproject(camera);
  const d = at(points.at(-1)).sub(at(points[0]));
  return d.lengthSq() > 0 ? d.normalize().toArray() : null;
}
function setDirection(d) {
  direction = d;
  $('gestalt-direction').textContent = d ? `Favouring groups along (${d.map((x) => x.toFixed(2)).join(', ')}).` : 'No preferred direction.';
  $('gestalt-direction-clear').disabled = !d;
  document.body.dataset.direction = d ? d.map((x) => x.toFixed(2)).join(',') : '';
  return runGrouping();
}
$('gestalt-direction-clear').addEventListener('click', () => setDirection(null));
$('gestalt-degree').addEventListener('input', (e) => { $('gestalt-degree-value').textContent = `${e.target.value}%`; });
$('gestalt-auto').addEventListener('click', async () => {
  if (!model) return;
  const degree = Number($('gestalt-degree').value) / 100;
  try {
    const result = await client.call('autoAbstract', { lasso, degree });
    const r = result.report;
    $('gestalt-auto-result').textContent = `${r.steps.length} step${r.steps.length > 1 ? 's' : ''}: ${r.elements_before} → ` +
      `${r.elements_after} elements (${r.steps.map((st) => OPERATOR_NAMES[st.operator]).join(', ')}; ${r.seconds.toFixed(2)} s)`;
    lasso = null;
    setLayerMode(null);
    clearGalleryView();
    await showEdit(result);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});

window.addEventListener('keydown', (e) => {
  if (e.target.closest?.('input, select, textarea')) return;
  if (e.key === 'Enter' && sketching && strokes.length) interpretSketch();
  else if ((e.ctrlKey || e.metaKey) && e.key.toLowerCase() === 'z') { e.preventDefault(); historyStep(e.shiftKey ? 'redo' : 'undo'); }
  else if ((e.ctrlKey || e.metaKey) && e.key.toLowerCase() === 'y') { e.preventDefault(); historyStep('redo'); }
});
$('gestalt-sketch-apply').addEventListener('click', () => interpretSketch());

// The sketch as the core reads it: canvas pixels of the view, its camera's matrices, timed strokes.
function currentSketch() {
  camera.updateMatrixWorld();
  return {
    width: Math.max(1, Math.round(viewport.clientWidth)),
    height: Math.max(1, Math.round(viewport.clientHeight)),
    camera: { view: Array.from(camera.matrixWorldInverse.elements), projection: Array.from(camera.projectionMatrix.elements) },
    strokes: strokes.map((k) => ({ points: k.points })),
  };
}

let galleryShots = null; // a small renderer for the gallery's thumbnails
function thumbnail(result) {
  if (!galleryShots) {
    galleryShots = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    galleryShots.outputColorSpace = THREE.SRGBColorSpace;
  }
  const w = 280, h = Math.max(1, Math.round(280 * viewport.clientHeight / Math.max(1, viewport.clientWidth)));
  galleryShots.setSize(w, h, false);
  const m = buildModel(result);
  const s = new THREE.Scene();
  s.background = scene.background;
  s.add(new THREE.HemisphereLight(0xf4f1ea, 0x4a4036, 1.1));
  const light = sun.clone();
  s.add(light, m.mesh);
  galleryShots.render(s, camera);
  const url = galleryShots.domElement.toDataURL('image/png');
  m.mesh.geometry.dispose();
  for (const mat of m.mesh.material) { mat.map?.dispose(); mat.dispose(); }
  return url;
}

function clearGalleryView() {
  $('gestalt-gallery').textContent = '';
  $('gestalt-transfer').disabled = true;
  $('gestalt-sketch-result').textContent = '';
  document.body.dataset.gallery = '';
}

const OPERATOR_NAMES = { embrace: 'embraced', summarize: 'summarised', base_shape: 'base shape' };

async function interpretSketch() {
  if (!model || !strokes.length) return;
  const sketch = currentSketch();
  try {
    const { report, alternatives } = await client.call('sketch', { sketch, options: { embrace: $('gestalt-embrace').value, gallery: 4 } });
    clearGalleryView();
    const sets = report.stroke_sets.map((k) => k.shape).join(', ');
    $('gestalt-sketch-result').textContent = `${report.stroke_sets.length} stroke set${report.stroke_sets.length > 1 ? 's' : ''} (${sets}) → ` +
      `${OPERATOR_NAMES[report.operator]}; ${alternatives.length} alternative${alternatives.length > 1 ? 's' : ''} (${(report.seconds * 1000).toFixed(0)} ms)`;
    const box = $('gestalt-gallery');
    alternatives.forEach((alt, i) => {
      const g = report.gallery[i];
      const b = document.createElement('button');
      b.dataset.index = String(i);
      b.title = `${g.type} group of ${g.members.length} elements, score ${g.score.toFixed(2)}`;
      const img = document.createElement('img');
      img.alt = `alternative ${i + 1}`;
      img.src = thumbnail(alt);
      const label = document.createElement('span');
      label.textContent = `${i + 1}. ${g.type} ×${g.members.length} → ${g.elements} el.`;
      b.append(img, label);
      b.addEventListener('click', () => applyAlternative(i));
      box.appendChild(b);
    });
    document.body.dataset.gallery = String(alternatives.length);
    clearStrokes();
    await applyAlternative(0);
  } catch (e) {
    if (!e.cancelled) showError(e.message);  // the strokes stay, to be redrawn or cleared
  }
}

function showEdit(result) {
  setCurrentSource({ kind: 'file', name: `${(model?.name || 'model').replace(/\.[^.]+$/, '')}.glb`, bytes: result.glb.buffer.slice(0) });
  showModel(result, { keepView: true });
  $('gestalt-undo').disabled = result.history.undo === 0;
  $('gestalt-redo').disabled = result.history.redo === 0;
  document.body.dataset.history = `${result.history.undo}/${result.history.redo}`;
  return runGrouping();
}

$('gestalt-transfer').addEventListener('click', async () => {
  try {
    const result = await client.call('transfer');
    $('gestalt-sketch-result').textContent = `Repeated on ${result.report.copies} cop${result.report.copies > 1 ? 'ies' : 'y'}: ` +
      `${result.report.elements} elements.`;
    $('gestalt-transfer').disabled = true;
    document.querySelectorAll('#gestalt-gallery button.chosen').forEach((b) => b.classList.remove('chosen'));
    await showEdit(result);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});

async function applyAlternative(index) {
  try {
    const result = await client.call('applyAlternative', { index });
    $('gestalt-transfer').disabled = false;
    document.querySelectorAll('#gestalt-gallery button').forEach((b) => b.classList.toggle('chosen', b.dataset.index === String(index)));
    await showEdit(result);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
}

async function historyStep(op) {
  if ($(op === 'undo' ? 'gestalt-undo' : 'gestalt-redo').disabled) return;
  try {
    const result = await client.call(op);
    $('gestalt-transfer').disabled = true;
    document.querySelectorAll('#gestalt-gallery button.chosen').forEach((b) => b.classList.remove('chosen'));
    await showEdit(result);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
}
$('gestalt-undo').addEventListener('click', () => historyStep('undo'));
$('gestalt-redo').addEventListener('click', () => historyStep('redo'));
$('gestalt-export-stl').addEventListener('click', () => downloadCurrent('stl'));

// A new model (file or sample): no strokes, gallery or history.
export function resetSketchState() {
  clearStrokes();
  clearGalleryView();
  setLayerMode(null);
  lasso = null;
  direction = null;
  $('gestalt-direction').textContent = 'No preferred direction.';
  $('gestalt-auto-result').textContent = '';
  for (const id of ['gestalt-sketch-mode', 'gestalt-lasso-mode', 'gestalt-direction-mode', 'gestalt-auto', 'gestalt-direction-clear',
    'gestalt-cut-mode', 'gestalt-join-mode']) $(id).disabled = true;
  $('gestalt-undo').disabled = true;
  $('gestalt-redo').disabled = true;
  document.body.dataset.history = '0/0';
}

// Strokes, gallery and history belong to a model the user loaded: a shown abstraction keeps them.
registerTab({ id: 'sketch', reset(reason) { if (reason !== 'model') resetSketchState(); } });
