// Formwerk web app: UI thread. Renders with three.js and talks to the wasm worker; never runs
// geometry work itself.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { WorkerClient } from './worker_client.js';
import { droppedEntries, modelFromEntries } from './files.js';
import { RENDER_STYLES, applyRenderStyle } from './render_styles.js';

const $ = (id) => document.getElementById(id);

// ---- worker ---------------------------------------------------------------------------------
const progressBox = $('progress');
const client = new WorkerClient(new URL('./worker.js', import.meta.url), {
  onBusy(stage) {
    $('progress-text').textContent = stage || 'Working…';
    progressBox.hidden = false;
  },
  onIdle() { progressBox.hidden = true; },
  onProgress(stage, value) {
    if (stage) $('progress-text').textContent = stage;
    const bar = $('progress-bar');
    if (typeof value === 'number') {
      bar.classList.remove('indeterminate');
      bar.style.width = `${Math.round(value * 100)}%`;
    } else {
      bar.classList.add('indeterminate');
      bar.style.width = '30%';
    }
  },
});
// The model's source bytes are kept so that a cancelled (restarted) worker gets it back; after an
// abstraction they are the edited model's GLB, so cancelling keeps the user's work (the undo
// history, which lives in the worker, is lost).
let currentSource = null; // {kind: 'sample', name} | {kind: 'file', name, bytes}

$('cancel-button').addEventListener('click', async () => {
  client.restart();
  clearLods();  // the restarted worker no longer holds the levels
  clearGestalt();  // nor the grouping, the gallery or the history
  clearStylize();  // nor the styles
  clearGrowthView();  // nor the growth session (the model is shown again)
  resetSketchState();
  if (currentSource) {
    try {
      await restoreSource(currentSource);
    } catch (e) {
      showError(e.message);
    }
  }
});

async function restoreSource(src) {
  if (src.kind === 'sample') await client.call('sample', { name: src.name });
  else await client.call('load', { bytes: src.bytes.slice(0), name: src.name, files: copyFiles(src.files) });
}

// ---- three.js scene ---------------------------------------------------------------------------
const viewport = $('viewport');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
renderer.outputColorSpace = THREE.SRGBColorSpace;
viewport.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x30353c);
const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 1000);
camera.position.set(2, 1.5, 3);
const controls = new OrbitControls(camera, renderer.domElement);
controls.enableDamping = true;
scene.add(new THREE.HemisphereLight(0xf4f1ea, 0x4a4036, 1.1));
const sun = new THREE.DirectionalLight(0xffffff, 1.7);
sun.position.set(3, 5, 4);
scene.add(sun);
const grid = new THREE.GridHelper(10, 20, 0x555b63, 0x40454c);
scene.add(grid);

let model = null; // {mesh: THREE.Mesh, faceElement: Uint32Array, geometry, info, name, highlight}
let wireframe = false;

function resize() {
  const w = viewport.clientWidth, h = viewport.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
}
new ResizeObserver(resize).observe(viewport);
resize();
let frameTimes = [];
renderer.setAnimationLoop((time) => {
  controls.update();
  if (forest) updateForest(time);
  renderer.render(scene, camera);
});

function makeMaterials(geometry) {
  const textures = geometry.textures.map((t) => {
    const tex = new THREE.DataTexture(t.rgba, t.width, t.height, THREE.RGBAFormat);
    tex.colorSpace = THREE.SRGBColorSpace;
    tex.wrapS = tex.wrapT = THREE.RepeatWrapping;
    tex.magFilter = THREE.LinearFilter;
    tex.minFilter = THREE.LinearMipmapLinearFilter;
    tex.generateMipmaps = true;
    tex.needsUpdate = true;
    return tex;
  });
  const defs = geometry.materials.length ? geometry.materials
    : [{ base_color: [0.8, 0.78, 0.74, 1], texture: -1, alpha_mask: false, alpha_cutoff: 0.5, double_sided: false }];
  return defs.map((m) => new THREE.MeshStandardMaterial({
    color: new THREE.Color().setRGB(m.base_color[0], m.base_color[1], m.base_color[2], THREE.LinearSRGBColorSpace),
    map: m.texture >= 0 && geometry.uvs ? textures[m.texture] : null,
    alphaTest: m.alpha_mask ? m.alpha_cutoff : 0,
    // Keeps thin alpha-tested detail (needles, leaf tips) visible at a distance under MSAA.
    alphaToCoverage: m.alpha_mask,
    // Open meshes (leaf quads, soups) are seen from both sides.
    side: THREE.DoubleSide,
    roughness: 0.85,
    metalness: 0,
    wireframe,
  }));
}

// The worker sends triangles grouped by material (one draw group each) and faceElement, the
// element of each triangle in that order, for picking.
function buildModel(result) {
  const g = result.geometry;
  const geometry = new THREE.BufferGeometry();
  for (const grp of g.groups) geometry.addGroup(grp.start, grp.count, grp.material);
  geometry.setAttribute('position', new THREE.BufferAttribute(g.positions, 3));
  geometry.setAttribute('normal', new THREE.BufferAttribute(g.normals, 3));
  if (g.uvs) geometry.setAttribute('uv', new THREE.BufferAttribute(g.uvs, 2));
  geometry.setIndex(new THREE.BufferAttribute(g.indices, 1));
  geometry.computeBoundingSphere();
  geometry.computeBoundingBox();
  const mesh = new THREE.Mesh(geometry, makeMaterials(g));
  return { mesh, faceElement: g.faceElement, faceTriangle: g.faceTriangle, index: g.indices, geometry: g, info: result.info, name: result.name, highlight: null };
}

function showModel(result, { keepView = false, keepStyles = false } = {}) {
  clearGrowthView();  // a new or edited model: the growth starts again from it
  clearLods();
  clearGestalt();
  if (!keepStyles) clearStylize();
  if (model) {
    model.renderStyle?.restore();
    scene.remove(model.mesh);
    model.mesh.geometry.dispose();
    for (const m of model.mesh.material) { m.map?.dispose(); m.dispose(); }
    clearHighlight();
  }
  model = buildModel(result);
  scene.add(model.mesh);
  showRenderStyle();
  if (!keepView) fitView();
  document.body.dataset.elements = String(result.geometry.elementNames.length);
  renderInfo();
  $('model-name').textContent = result.name;
  document.body.dataset.model = result.name;
}

function fitView() {
  if (!model) return;
  const box = model.mesh.geometry.boundingBox;
  const sphere = model.mesh.geometry.boundingSphere;
  const center = sphere.center, r = Math.max(sphere.radius, 1e-6);
  const dist = r / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2)) * 1.1;
  const dir = new THREE.Vector3(0.6, 0.45, 1).normalize();
  camera.position.copy(center).addScaledVector(dir, dist);
  camera.near = dist / 100;
  camera.far = dist * 100;
  camera.updateProjectionMatrix();
  controls.target.copy(center);
  controls.update();
  grid.position.set(center.x, box.min.y, center.z);
  grid.scale.setScalar(Math.max(r, 1e-6) / 2.5);
}

// ---- picking and highlight --------------------------------------------------------------------
const raycaster = new THREE.Raycaster();
let downAt = null;
renderer.domElement.addEventListener('pointerdown', (e) => { downAt = [e.clientX, e.clientY]; });
renderer.domElement.addEventListener('pointerup', (e) => {
  if (!downAt || Math.hypot(e.clientX - downAt[0], e.clientY - downAt[1]) > 4 || !model) return;
  // Not while the grown surface stands in for the model (a click there paints or does nothing).
  if (!model.mesh.visible || growthView.brush) return;
  const rect = renderer.domElement.getBoundingClientRect();
  const ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
  raycaster.setFromCamera(ndc, camera);
  const hit = raycaster.intersectObject(model.mesh, false)[0];
  if (hit) selectElement(model.faceElement[hit.faceIndex]);
  else selectElement(-1);
  if (hit && stylize && !$('stylize-segment').closest('.tab-panel').hidden) pickSegment(model.geometry.elementNames[model.faceElement[hit.faceIndex]], e.shiftKey);
});

function clearHighlight() {
  if (model?.highlight) {
    scene.remove(model.highlight);
    model.highlight.geometry.dispose();
    model.highlight.material.dispose();
    model.highlight = null;
  }
}

function selectElement(id) {
  if (!model) return;
  clearHighlight();
  document.querySelectorAll('#element-list li.selected').forEach((li) => li.classList.remove('selected'));
  if (id < 0) {
    $('selection').textContent = 'Nothing selected.';
    document.body.dataset.selected = '';
    return;
  }
  const tris = [];
  for (let k = 0; k < model.faceElement.length; ++k) if (model.faceElement[k] === id) tris.push(k);
  const idx = new Uint32Array(tris.length * 3);
  tris.forEach((k, j) => idx.set(model.index.subarray(3 * k, 3 * k + 3), 3 * j));
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', model.mesh.geometry.getAttribute('position'));
  geo.setIndex(new THREE.BufferAttribute(idx, 1));
  const mat = new THREE.MeshBasicMaterial({ color: 0xe8a33d, transparent: true, opacity: 0.55, side: THREE.DoubleSide,
    depthTest: true, polygonOffset: true, polygonOffsetFactor: -2, polygonOffsetUnits: -2 });
  model.highlight = new THREE.Mesh(geo, mat);
  scene.add(model.highlight);
  const name = model.geometry.elementNames[id] ?? `element ${id}`;
  $('selection').textContent = `${name} (id ${id}, ${tris.length} triangles)`;
  document.body.dataset.selected = name;
  const li = document.querySelector(`#element-list li[data-id="${id}"]`);
  if (li) li.classList.add('selected');
}

// ---- panels -------------------------------------------------------------------------------------
function renderInfo() {
  const i = model.info;
  const fmt = (v) => (Math.abs(v) >= 1000 || Math.abs(v) < 0.01 ? v.toExponential(2) : v.toFixed(3));
  const rows = [
    ['Model', model.name],
    ['Vertices', i.vertices.toLocaleString('en')],
    ['Triangles', i.triangles.toLocaleString('en')],
    ['Elements', i.elements.length.toLocaleString('en')],
    ['Closed', i.closed ? 'yes' : `no (${i.boundary_edges} boundary edges, ${i.boundary_loops} loops)`],
    ['Manifold', i.manifold ? 'yes' : `no (${i.non_manifold_edges} edges, ${i.non_manifold_vertices} vertices)`],
    ['Size', i.bounds.max.map((m, k) => fmt(m - i.bounds.min[k])).join(' × ')],
    ['Materials', i.materials.length ? i.materials.join(', ') : 'none'],
    ...(i.warnings?.length ? [['Read with', i.warnings.join('; ')]] : []),
  ];
  const dl = $('info-list');
  dl.replaceChildren(...rows.flatMap(([k, v]) => {
    const dt = document.createElement('dt'); dt.textContent = k;
    const dd = document.createElement('dd'); dd.textContent = v;
    return [dt, dd];
  }));
  const list = $('element-list');
  const shown = i.elements.slice(0, 500);
  list.replaceChildren(...shown.map((el) => {
    const li = document.createElement('li');
    li.textContent = `${el.name} (${el.triangles})`;
    if (el.path && el.path !== el.name) li.title = el.path;  // where the object sits in the file
    li.dataset.id = el.id;
    li.addEventListener('click', () => selectElement(el.id));
    return li;
  }));
  if (i.elements.length > shown.length) {
    const li = document.createElement('li');
    li.textContent = `… ${i.elements.length - shown.length} more`;
    list.appendChild(li);
  }
  $('selection').textContent = 'Click the model to pick an element.';
  $('tet-result').textContent = '';
}

document.querySelectorAll('.tabs button').forEach((b) => b.addEventListener('click', () => {
  document.querySelectorAll('.tabs button').forEach((x) => x.setAttribute('aria-selected', String(x === b)));
  document.querySelectorAll('.tab-panel').forEach((p) => { p.hidden = p.dataset.panel !== b.dataset.tab; });
}));

function downloadBytes(bytes, fileName) {
  const types = { glb: 'model/gltf-binary', stl: 'model/stl', obj: 'model/obj', gltf: 'model/gltf+json', png: 'image/png', zip: 'application/zip' };
  const type = types[fileName.split('.').pop().toLowerCase()] || 'application/octet-stream';
  const url = URL.createObjectURL(new Blob([bytes], { type }));
  const a = Object.assign(document.createElement('a'), { href: url, download: fileName });
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

// ---- errors ---------------------------------------------------------------------------------
function showError(message) {
  $('error-text').textContent = message;
  $('error').hidden = false;
  document.body.dataset.error = message;
}
$('error-close').addEventListener('click', () => { $('error').hidden = true; });

// ---- loading ----------------------------------------------------------------------------------
// One file or several at once (a .gltf with its .bin and images, an OBJ with its .mtl and
// textures, a folder, a ZIP archive): see files.js for which is the model.
async function loadFiles(entries) {
  let picked;
  try {
    picked = await modelFromEntries(entries);
  } catch (e) {
    showError(e.message);
    return;
  }
  // The worker takes the bytes; a copy stays here to load the model again after a cancel.
  const source = { kind: 'file', name: picked.name, bytes: picked.bytes.buffer.slice(0), files: copyFiles(picked.files) };
  try {
    const result = await client.call('load', { bytes: picked.bytes.buffer, name: picked.name, files: picked.files }, transferOf(picked));
    currentSource = source;
    $('error').hidden = true;
    resetSketchState();
    showModel(result);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
}
function copyFiles(files) {
  return Object.fromEntries(Object.entries(files ?? {}).map(([k, v]) => [k, new Uint8Array(v).slice()]));
}
function transferOf(picked) {
  return [picked.bytes.buffer, ...Object.values(picked.files).map((b) => b.buffer)];
}

async function loadSample(name) {
  try {
    const result = await client.call('sample', { name });
    currentSource = { kind: 'sample', name };
    resetSketchState();
    showModel(result);
    $('stylize-lobes').value = name === 'crown' ? '4' : '0';  // the crown sample is stylized as lobes
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
}

$('open-button').addEventListener('click', () => $('file-input').click());
$('open-folder-button').addEventListener('click', () => $('folder-input').click());
for (const id of ['file-input', 'folder-input']) {
  $(id).addEventListener('change', (e) => {
    // A picked folder's files carry their path inside it.
    const files = [...e.target.files].map((file) => ({ path: file.webkitRelativePath || file.name, file }));
    if (files.length) loadFiles(files);
    e.target.value = '';
  });
}
$('sample-select').addEventListener('change', (e) => loadSample(e.target.value));
$('fit-button').addEventListener('click', fitView);
$('wireframe-toggle').addEventListener('change', (e) => {
  wireframe = e.target.checked;
  if (model) for (const m of model.mesh.material) m.wireframe = wireframe;
  if (model) for (const m of model.mesh.userData.shadedMaterials ?? []) m.wireframe = wireframe;
});
// Downloads the current model (as the worker holds it, edits included) in the given format.
async function downloadCurrent(extension) {
  if (!model) return;
  try {
    const base = model.name.replace(/\.[^.]+$/, '') || 'model';
    const { bytes, fileName } = await client.call('export', { fileName: `${base}.${extension}` });
    downloadBytes(bytes, fileName);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
}
$('export-button').addEventListener('click', () => downloadCurrent('glb'));
$('tet-button').addEventListener('click', async () => {
  const quality = Number($('tet-quality').value);
  const maxVolume = Number($('tet-volume').value);
  $('tet-result').textContent = '';
  try {
    const s = await client.call('tetrahedralize', { quality, maxVolume });
    $('tet-result').textContent = `${s.tets.toLocaleString('en')} tets, ${s.points.toLocaleString('en')} points\n` +
      `dihedral angles ${s.min_dihedral_deg.toFixed(1)}°–${s.max_dihedral_deg.toFixed(1)}°\nvolume ${s.volume.toPrecision(5)}`;
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});

// Drag and drop anywhere on the page; the viewport shows where it lands.
for (const type of ['dragenter', 'dragover']) {
  window.addEventListener(type, (e) => { e.preventDefault(); viewport.classList.add('dragging'); });
}
window.addEventListener('dragleave', (e) => { if (e.target === document.documentElement || !e.relatedTarget) viewport.classList.remove('dragging'); });
window.addEventListener('drop', (e) => {
  e.preventDefault();
  viewport.classList.remove('dragging');
  droppedEntries(e.dataTransfer).then((entries) => { if (entries.length) loadFiles(entries); }, (err) => showError(err.message));
});

// ---- Gestalt tab ---------------------------------------------------------------------------------
let gestalt = null; // {result, overlay, triangleGroups, colours}

const GROUP_COLOURS = [0x4e79a7, 0xf28e2b, 0x59a14f, 0xe15759, 0x76b7b2, 0xedc948, 0xb07aa1, 0xff9da7, 0x9c755f, 0x86bcb6];

function clearGestalt() {
  if (gestalt?.overlay) {
    scene.remove(gestalt.overlay);
    gestalt.overlay.geometry.dispose();
    gestalt.overlay.material.dispose();
  }
  gestalt = null;
  $('gestalt-groups').textContent = '';
  $('gestalt-summary').textContent = '';
  $('gestalt-hover').innerHTML = '&nbsp;';
  document.body.dataset.groups = '';
}

// One overlay mesh: each triangle of a multi-element group in its group's colour (singletons stay
// as they are), drawn just in front of the model.
function buildGestaltOverlay(result, triangleGroups) {
  const pos = model.mesh.geometry.getAttribute('position');
  const colourOf = new Map();
  let next = 0;
  result.groups.forEach((g, i) => { if (g.members.length > 1) colourOf.set(i, new THREE.Color(GROUP_COLOURS[next++ % GROUP_COLOURS.length])); });
  const positions = [], colours = [];
  for (let t = 0; t < model.faceTriangle.length; ++t) {
    const c = colourOf.get(triangleGroups[model.faceTriangle[t]]);
    if (!c) continue;
    for (let k = 0; k < 3; ++k) {
      const v = model.index[3 * t + k];
      positions.push(pos.getX(v), pos.getY(v), pos.getZ(v));
      colours.push(c.r, c.g, c.b);
    }
  }
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  geo.setAttribute('color', new THREE.Float32BufferAttribute(colours, 3));
  const mat = new THREE.MeshBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.7, side: THREE.DoubleSide,
    polygonOffset: true, polygonOffsetFactor: -1, polygonOffsetUnits: -1 });
  return { overlay: new THREE.Mesh(geo, mat), colourOf };
}

function describeGroup(result, i) {
  const g = result.groups[i];
  const first = result.elements[g.members[0]]?.name ?? '';
  const kind = g.grid ? `grid of ${g.grid.rows} rows × ${g.grid.columns}` : g.type;  // two row families
  return `${kind}: ${g.members.length} element${g.members.length > 1 ? 's' : ''} (${first}${g.members.length > 1 ? ', …' : ''})`;
}

$('gestalt-run').addEventListener('click', () => runGrouping());

async function runGrouping() {
  if (!model) return;
  clearGestalt();
  try {
    camera.updateMatrixWorld();
    const view = $('gestalt-view').checked
      ? { view: Array.from(camera.matrixWorldInverse.elements), projection: Array.from(camera.projectionMatrix.elements) } : null;
    showGrouping(await client.call('gestalt', { visibility: $('gestalt-visibility').checked, direction, view }));
    for (const id of ['gestalt-sketch-mode', 'gestalt-lasso-mode', 'gestalt-direction-mode', 'gestalt-auto', 'gestalt-cut-mode', 'gestalt-join-mode'])
      $(id).disabled = false;
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
}

// The cut and join tools (the worker keeps the edit for later sketches).
async function editGroups(kind, sketch) {
  try {
    const result = await client.call('editGroups', { kind, sketch });
    clearGestalt();
    showGrouping(result);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
}

function showGrouping(result) {
  const { triangleGroups } = result;
  const { overlay, colourOf } = buildGestaltOverlay(result, triangleGroups);
  gestalt = { result, triangleGroups, overlay };
  scene.add(overlay);
  const multi = result.groups.filter((g) => g.members.length > 1).length;
  $('gestalt-summary').textContent = `${result.elements.length} elements, ${result.candidates.length} candidate groups, ` +
    `${multi} groups of several elements (energy ${result.energy.toFixed(2)}, ${result.seconds.toFixed(2)} s)`;
  const list = $('gestalt-groups');
  result.groups.forEach((g, i) => {
    if (g.members.length < 2) return;
    const li = document.createElement('li');
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = `#${colourOf.get(i).getHexString()}`;
    li.append(swatch, document.createTextNode(describeGroup(result, i)));
    li.dataset.group = String(i);
    list.appendChild(li);
  });
  document.body.dataset.groups = String(multi);
}

// ---- sketching (thesis Sec. 5.5.2): strokes on an SVG layer over the view ---------------------------
const sketchLayer = $('sketch-layer');
let strokes = []; // [{points: [[x, y, t], ...], el}]
let drawing = null;
let sketching = false;
let layerMode = null; // 'sketch' | 'lasso' | 'direction' | null: what strokes on the layer are for
let lasso = null; // the last lasso, as a sketch (camera and one stroke)
let direction = null; // [x, y, z] preferred by the user, or null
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
  currentSource = { kind: 'file', name: `${(model?.name || 'model').replace(/\.[^.]+$/, '')}.glb`, bytes: result.glb.buffer.slice(0) };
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
function resetSketchState() {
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

// For the browser tests: where a world point appears on the page (client pixels).
window.formwerkView = {
  project(x, y, z) {
    camera.updateMatrixWorld();
    const v = new THREE.Vector3(x, y, z).project(camera);
    const r = renderer.domElement.getBoundingClientRect();
    return { x: r.left + (v.x + 1) / 2 * r.width, y: r.top + (1 - v.y) / 2 * r.height };
  },
  // Look straight at the model's front (-z), its bounding box filling the view.
  front() {
    if (!model) return;
    const box = model.mesh.geometry.boundingBox, c = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3());
    const dist = Math.max(size.x / camera.aspect, size.y) / 2 / Math.tan(THREE.MathUtils.degToRad(camera.fov / 2)) * 1.15 + size.z;
    camera.position.set(c.x, c.y, box.max.z + dist);
    controls.target.copy(c);
    controls.update();
  },
};

// Hover: the group under the pointer (Gestalt tab, after grouping).
renderer.domElement.addEventListener('pointermove', (e) => {
  if (!gestalt || !model || $('gestalt-groups').closest('.tab-panel').hidden) return;
  const rect = renderer.domElement.getBoundingClientRect();
  const ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
  raycaster.setFromCamera(ndc, camera);
  const hit = raycaster.intersectObject(model.mesh, false)[0];
  const g = hit ? gestalt.triangleGroups[model.faceTriangle[hit.faceIndex]] : -1;
  document.querySelectorAll('#gestalt-groups li.hover').forEach((li) => li.classList.remove('hover'));
  if (g < 0) {
    $('gestalt-hover').innerHTML = '&nbsp;';
    document.body.dataset.hoverGroup = '';
    return;
  }
  $('gestalt-hover').textContent = `Group ${g}: ${describeGroup(gestalt.result, g)}`;
  document.body.dataset.hoverGroup = gestalt.result.groups[g].type;
  document.querySelector(`#gestalt-groups li[data-group="${g}"]`)?.classList.add('hover');
});

// ---- Stylize tab ---------------------------------------------------------------------------------
const PATTERNS = ['parallel_planes', 'crossed_planes', 'orthogonal_planes', 'tubes', 'rings', 'spheres', 'spirals',
  'random_splines', 'space_colonization', 'voronoi'];
const patternLabel = (p) => p.replace(/_/g, ' ');
// Pictograms of the fill patterns (Fig. 4.4), 20 x 20 strokes in the button's text colour.
const PATTERN_ICONS = {
  parallel_planes: 'M3 5h14M3 10h14M3 15h14',
  crossed_planes: 'M3 6h14M3 14h14M6 3v14M14 3v14',
  orthogonal_planes: 'M3 6h14M3 14h14M6 3v14M14 3v14M10 8l2-2M10 16l2-2',
  tubes: 'M5 3v14M10 3v14M15 3v14M4 3h2M9 3h2M14 3h2M4 17h2M9 17h2M14 17h2',
  rings: 'M4 5a6 2 0 1 0 12 0a6 2 0 1 0-12 0M4 10a6 2 0 1 0 12 0a6 2 0 1 0-12 0M4 15a6 2 0 1 0 12 0a6 2 0 1 0-12 0',
  spheres: 'M3 6a3 3 0 1 0 6 0a3 3 0 1 0-6 0M11 6a3 3 0 1 0 6 0a3 3 0 1 0-6 0M3 14a3 3 0 1 0 6 0a3 3 0 1 0-6 0M11 14a3 3 0 1 0 6 0a3 3 0 1 0-6 0',
  spirals: 'M10 10m0-1a1 1 0 1 1-1 1a2.5 2.5 0 1 1 2.5 2.5a4 4 0 1 1 4-4a5.5 5.5 0 1 1-5.5 5.5',
  random_splines: 'M2 6c4-4 6 6 10 2s4-4 6-2M2 14c3 3 6-5 9-1s5 2 7-1',
  space_colonization: 'M10 18V9M10 9L5 4M10 9l5-5M10 12l-4-2M10 13l4-2M5 4l-2 1M15 4l2 1',
  voronoi: 'M3 4l5 3 5-4M8 7l-1 6 6 3M13 3l1 6-1 7M7 13l-4 3M14 9l4 1',
};
function patternIcon(pattern) {
  const svg = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
  svg.setAttribute('viewBox', '0 0 20 20');
  svg.setAttribute('width', '20');
  svg.setAttribute('height', '20');
  svg.setAttribute('aria-hidden', 'true');
  svg.classList.add('pattern-icon');
  const path = document.createElementNS('http://www.w3.org/2000/svg', 'path');
  path.setAttribute('d', PATTERN_ICONS[pattern] || '');
  path.setAttribute('fill', 'none');
  path.setAttribute('stroke', 'currentColor');
  path.setAttribute('stroke-width', '1.6');
  path.setAttribute('stroke-linecap', 'round');
  svg.appendChild(path);
  return svg;
}
let stylize = null; // {segments: analyses, styles: Map(segment id -> style), selected: id, aligned: Map(id -> families)}
const PLANE_PATTERNS = ['parallel_planes', 'crossed_planes', 'orthogonal_planes'];

function clearStylize() {
  setSurfaceStrokeMode(false);
  clearFeatureLines();
  stylize = null;
  $('stylize-segment').replaceChildren();
  $('stylize-suggestions').replaceChildren();
  $('stylize-summary').textContent = '';
  $('stylize-result').textContent = '';
  $('stylize-fit').textContent = 'Click the model or choose a segment.';
  for (const id of ['stylize-segment', 'stylize-pattern', 'stylize-count', 'stylize-thickness', 'stylize-orientation', 'stylize-auto', 'stylize-unstyle'])
    $(id).disabled = true;
  document.body.dataset.stylizeSegments = '';
  document.body.dataset.stylizeStyled = '0';
  $('stylize-stroke-mode').disabled = true;
  $('stylize-strokes-clear').disabled = true;
  $('stylize-merge').disabled = true;
  document.body.dataset.stylizeAligned = '0';
  document.body.dataset.stylizeMerging = '0';
}

// ---- strokes on the surface (Sec. 4.4.2): a repeated edge the plane patterns align to --------------
let surfaceStroke = null; // {points: [[x, y, z]], line} while drawing
let strokeMode = false;
let featureLines = null; // the detected copies' sharp edges, drawn over the model
function clearFeatureLines() {
  if (!featureLines) return;
  scene.remove(featureLines);
  featureLines.geometry.dispose();
  featureLines.material.dispose();
  featureLines = null;
}
function setSurfaceStrokeMode(on) {
  strokeMode = on;
  $('stylize-stroke-mode').setAttribute('aria-pressed', String(on));
  controls.enabled = !on && !layerMode;
  document.body.dataset.strokeMode = on ? 'surface' : '';
}
function surfacePoint(e) {
  const rect = renderer.domElement.getBoundingClientRect();
  const ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
  raycaster.setFromCamera(ndc, camera);
  const hit = model && raycaster.intersectObject(model.mesh, false)[0];
  return hit ? model.mesh.worldToLocal(hit.point.clone()) : null;
}
function drawStrokeLine() {
  const g = new THREE.BufferGeometry().setFromPoints(surfaceStroke.points.map((p) => model.mesh.localToWorld(new THREE.Vector3(...p))));
  if (surfaceStroke.line) {
    surfaceStroke.line.geometry.dispose();
    surfaceStroke.line.geometry = g;
  } else {
    surfaceStroke.line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: 0xe8a33d, depthTest: false }));
    surfaceStroke.line.renderOrder = 10;
    scene.add(surfaceStroke.line);
  }
}
function endSurfaceStroke() {
  if (!surfaceStroke) return null;
  const done = surfaceStroke;
  surfaceStroke = null;
  if (done.line) {
    scene.remove(done.line);
    done.line.geometry.dispose();
    done.line.material.dispose();
  }
  return done.points;
}
$('stylize-stroke-mode').addEventListener('click', () => setSurfaceStrokeMode(!strokeMode));
renderer.domElement.addEventListener('pointerdown', (e) => {
  if (!strokeMode || !stylize) return;
  const p = surfacePoint(e);
  if (!p) return;
  renderer.domElement.setPointerCapture(e.pointerId);
  surfaceStroke = { points: [[p.x, p.y, p.z]], line: null };
});
renderer.domElement.addEventListener('pointermove', (e) => {
  if (!surfaceStroke) return;
  const p = surfacePoint(e);
  if (!p) return;
  surfaceStroke.points.push([p.x, p.y, p.z]);
  drawStrokeLine();
});
renderer.domElement.addEventListener('pointerup', async () => {
  const points = endSurfaceStroke();
  if (!points) return;
  if (points.length < 2) return showError('Draw the stroke along an edge of the surface (it left the model).');
  const id = stylize.selected;
  try {
    const rep = await client.call('stylizeRepetition', { stroke: points });
    const families = stylize.aligned.get(id) || [];
    if (families.length === 3) families.shift();  // a plane pattern has at most three families
    families.push({ normal: rep.axis, origin: rep.origin, spacing: rep.spacing, count: rep.count });
    stylize.aligned.set(id, families);
    showFeatureLines(rep.edges);
    showAlignment(id);
    // A plane pattern with a family per stroke (the one chosen, if it has enough families).
    const current = stylize.styles.get(id)?.pattern;
    const keep = PLANE_PATTERNS.indexOf(current) >= families.length - 1;
    await setStyle(id, { pattern: keep ? current : PLANE_PATTERNS[families.length - 1] });
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});
function showFeatureLines(edges) {
  clearFeatureLines();
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(edges.flat(), 3));
  featureLines = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0x3d7be8, depthTest: false }));
  featureLines.renderOrder = 9;
  featureLines.applyMatrix4(model.mesh.matrixWorld);
  scene.add(featureLines);
}
function showAlignment(id) {
  const families = stylize?.aligned.get(id) || [];
  $('stylize-strokes-clear').disabled = !families.length;
  document.body.dataset.stylizeAligned = String(families.length);
  $('stylize-aligned').textContent = families.length
    ? 'Planes aligned to ' + families.map((f) => `${f.count} edges ${f.spacing.toPrecision(3)} apart`).join(' and ') + '.'
    : 'Plane patterns follow the segment\'s axes; draw along a repeated edge to align them.';
}
$('stylize-strokes-clear').addEventListener('click', () => {
  stylize.aligned.delete(stylize.selected);
  clearFeatureLines();
  showAlignment(stylize.selected);
  if (stylize.styles.has(stylize.selected)) setStyle(stylize.selected);
});

$('stylize-pattern').replaceChildren(...PATTERNS.map((p) => Object.assign(document.createElement('option'), {
  value: p, textContent: patternLabel(p) })));

$('stylize-run').addEventListener('click', async () => {
  try {
    const { segments } = await client.call('stylizeAnalyze', { lobes: Math.max(0, Math.min(64, Math.round(Number($('stylize-lobes').value) || 0))),
      sdfClusters: Math.max(0, Math.min(16, Math.round(Number($('stylize-sdf').value) || 0))) });
    stylize = { segments, styles: new Map(), selected: -1, aligned: new Map(), merging: [] };
    const kinds = {};
    for (const s of segments) kinds[s.primitive] = (kinds[s.primitive] || 0) + 1;
    $('stylize-summary').textContent = `${segments.length} segment${segments.length === 1 ? '' : 's'}: ` +
      Object.entries(kinds).map(([k, n]) => `${n} ${k === 'none' ? 'irregular' : k + '-like'}`).join(', ') + '.';
    $('stylize-segment').replaceChildren(...segments.map((s) => Object.assign(document.createElement('option'), { value: String(s.id), textContent: s.name })));
    for (const id of ['stylize-segment', 'stylize-auto', 'stylize-stroke-mode']) $(id).disabled = false;
    showMerging();
    document.body.dataset.stylizeSegments = String(segments.length);
    chooseSegment(segments[0].id);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});

// The segment a picked element belongs to: its own name, or a part "<segment>_<pattern>_<i>".
// With shift, it joins the selection to merge (the chosen segment stays).
function pickSegment(elementName, add = false) {
  if (!stylize || !elementName) return;
  const s = stylize.segments.find((x) => x.name === elementName) ||
    stylize.segments.find((x) => PATTERNS.some((p) => elementName.startsWith(`${x.name}_${p}_`)));
  if (!s) return;
  if (add && stylize.selected >= 0) {
    if (!stylize.merging.includes(stylize.selected)) stylize.merging.push(stylize.selected);
    if (!stylize.merging.includes(s.id)) stylize.merging.push(s.id);
    showMerging();
    return;
  }
  stylize.merging = [];
  showMerging();
  chooseSegment(s.id);
}
function showMerging() {
  const ids = stylize?.merging || [];
  $('stylize-merge').disabled = ids.length < 2;
  document.body.dataset.stylizeMerging = String(ids.length);
  $('stylize-merge').textContent = ids.length >= 2 ? `Merge ${ids.length} segments` : 'Merge selected';
  $('stylize-merge').title = ids.length >= 2 ? ids.map((i) => stylize.segments[i].name).join(' + ')
    : 'Shift-click segments to select several, then merge them into one segment';
}
// The selection as one segment: ids after the merged ones move up, so styles and alignments follow.
$('stylize-merge').addEventListener('click', async () => {
  const ids = [...stylize.merging].sort((a, b) => a - b);
  try {
    const { segments, merged } = await client.call('stylizeMerge', { ids });
    const removed = ids.slice(1);
    const renumber = (old) => old - removed.filter((r) => r < old).length;
    const styles = new Map(), aligned = new Map();
    for (const [id, st] of stylize.styles) if (!ids.includes(id)) styles.set(renumber(id), { ...st, segment: renumber(id) });
    for (const [id, f] of stylize.aligned) if (!ids.includes(id)) aligned.set(renumber(id), f);
    stylize = { ...stylize, segments, styles, aligned, merging: [] };
    $('stylize-segment').replaceChildren(...segments.map((x) => Object.assign(document.createElement('option'), { value: String(x.id), textContent: x.name })));
    document.body.dataset.stylizeSegments = String(segments.length);
    $('stylize-summary').textContent = `${segments.length} segments: ${segments[merged].name} merged.`;
    showMerging();
    chooseSegment(merged);
    await applyStyles();
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});

function chooseSegment(id) {
  const s = stylize.segments[id];
  stylize.selected = id;
  $('stylize-segment').value = String(id);
  document.body.dataset.stylizeSelected = s.name;
  const fit = s.primitive === 'none' ? 'no primitive fits (irregular)'
    : `${s.primitive}-like (RMS ${(100 * s.fits[s.primitive].rms).toFixed(1)}% of its size, ${(100 * s.fits[s.primitive].inliers).toFixed(0)}% within the threshold)`;
  $('stylize-fit').textContent = `${s.name}: ${fit}; proposed ${s.counts.join(' × ')} primitives along its axes.`;
  $('stylize-suggestions').replaceChildren(...s.suggestions.map((p, i) => {
    const b = document.createElement('button');
    b.append(patternIcon(p), ` ${i + 1}. ${patternLabel(p)}`);
    b.dataset.pattern = p;
    b.title = `Fill ${s.name} with ${patternLabel(p)}`;
    b.addEventListener('click', () => setStyle(id, { pattern: p }));
    return b;
  }));
  const style = stylize.styles.get(id);
  for (const c of ['stylize-pattern', 'stylize-count', 'stylize-thickness', 'stylize-orientation']) $(c).disabled = false;
  $('stylize-unstyle').disabled = !style;
  $('stylize-pattern').value = style?.pattern || s.suggestions[0];
  $('stylize-count').value = String(['space_colonization', 'voronoi'].includes(style?.pattern) ? Math.round((style?.count ?? 0) / 25) : (style?.count ?? 0));
  $('stylize-thickness').value = String(style?.thickness ?? 0.03);
  $('stylize-orientation').value = String(Math.round((style?.orientation ?? 0) * 180 / Math.PI));
  showSliderValues();
  showAlignment(id);
}
$('stylize-segment').addEventListener('change', () => chooseSegment(Number($('stylize-segment').value)));

// The count slider's meaning per pattern: primitives per family, strands, turns; for the
// seed-point patterns (attractors, Voronoi seeds) it steps by 25.
const COUNT_UNITS = { random_splines: 'strands', spirals: 'turns', space_colonization: 'attractors', voronoi: 'seeds' };
function countFromSlider() {
  const n = Number($('stylize-count').value), p = $('stylize-pattern').value;
  return p === 'space_colonization' || p === 'voronoi' ? 25 * n : n;
}
function showSliderValues() {
  const n = countFromSlider(), unit = COUNT_UNITS[$('stylize-pattern').value];
  $('stylize-count-value').textContent = n ? `${n}${unit ? ' ' + unit : ''}` : 'proposed';
  $('stylize-thickness-value').textContent = `${(100 * Number($('stylize-thickness').value)).toFixed(1)}%`;
  $('stylize-orientation-value').textContent = `${$('stylize-orientation').value}°`;
}

// The chosen segment's style from the controls (a pattern given replaces the selector's).
function setStyle(id, { pattern } = {}) {
  if (pattern) $('stylize-pattern').value = pattern;
  const style = { segment: id, pattern: $('stylize-pattern').value, count: countFromSlider(),
    thickness: Number($('stylize-thickness').value), orientation: Number($('stylize-orientation').value) * Math.PI / 180 };
  const families = stylize.aligned.get(id);
  if (families?.length && PLANE_PATTERNS.includes(style.pattern))
    style.families = families.map(({ normal, origin, spacing }) => ({ normal, origin, spacing }));
  stylize.styles.set(id, style);
  return applyStyles();
}

let styleTimer = null;
for (const id of ['stylize-count', 'stylize-thickness', 'stylize-orientation']) {
  $(id).addEventListener('input', () => {
    showSliderValues();
    if (!stylize || !stylize.styles.has(stylize.selected)) return;
    clearTimeout(styleTimer);
    styleTimer = setTimeout(() => setStyle(stylize.selected), 250);  // live, once the slider rests
  });
}
$('stylize-pattern').addEventListener('change', () => {
  showSliderValues();
  if (stylize && stylize.selected >= 0) setStyle(stylize.selected);
});

async function applyStyles() {
  const styles = [...stylize.styles.values()];
  try {
    const result = await client.call('stylizeApply', { styles });
    currentSource = { kind: 'file', name: `${(model?.name || 'model').replace(/\.[^.]+$/, '')}.glb`, bytes: result.glb.buffer.slice(0) };
    showModel(result, { keepView: true, keepStyles: true });
    $('gestalt-undo').disabled = result.history.undo === 0;
    $('gestalt-redo').disabled = result.history.redo === 0;
    document.body.dataset.history = `${result.history.undo}/${result.history.redo}`;
    $('stylize-result').textContent = styles.length
      ? `${styles.length} segment${styles.length === 1 ? '' : 's'} styled: ${result.geometry.elementNames.length} parts and segments.`
      : 'No styles: the model as it was.';
    $('stylize-unstyle').disabled = !stylize.styles.has(stylize.selected);
    document.body.dataset.stylizeStyled = String(styles.length);
  } catch (e) {
    if (!e.cancelled) {
      stylize.styles.delete(stylize.selected);  // the refused style is not kept
      showError(e.message);
    }
  }
}

$('stylize-auto').addEventListener('click', () => {
  for (const s of stylize.segments) {
    stylize.styles.set(s.id, { segment: s.id, pattern: s.suggestions[0] });
  }
  return applyStyles();
});
$('stylize-unstyle').addEventListener('click', () => {
  stylize.styles.delete(stylize.selected);
  return applyStyles();
});
// STL for 3D printing: once the segments are analysed, every styled part and unstyled segment
// united into one watertight solid, with the printability report; else the model as it is.
$('stylize-export-stl').addEventListener('click', async () => {
  if (!stylize.segments.length) return downloadCurrent('stl');
  try {
    const base = (model?.name || 'model').replace(/\.[^.]+$/, '');
    const printSize = Number($('stylize-print-size').value), resolution = Number($('stylize-print-resolution').value);
    if (!(printSize > 0 && printSize <= 10000)) return showError('The print size must be between 0 and 10000 mm.');
    if (!(resolution > 0 && resolution <= 10)) return showError('The printer resolution must be between 0 and 10 mm.');
    const { bytes, fileName, report: r } = await client.call('stylizePrint', {
      styles: [...stylize.styles.values()], fileName: `${base}-print.stl`, printSize, resolution });
    downloadBytes(bytes, fileName);
    $('stylize-result').textContent = `Printable STL: ${r.printable ? 'ready to print' : 'check before printing'} — ` +
      `${r.closed ? 'closed' : 'not closed'}, ${r.manifold ? 'manifold' : 'not manifold'}, ` +
      `${r.self_intersecting ? 'self-intersecting' : 'no self-intersections'}, ${r.components} shell${r.components === 1 ? '' : 's'}` +
      `${r.voids ? ` (${r.voids} enclosed voids)` : ''}; at ${printSize} mm the thinnest walls are ${r.thickness_p01_mm.toFixed(2)} mm ` +
      `(1st percentile; ${(100 * r.thin_fraction).toFixed(1)}% below a ${resolution} mm printer).`;
    document.body.dataset.stylizePrintable = String(r.printable);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});

// ---- render styles (thesis Sec. 4.6) ----------------------------------------------------------
$('render-style').replaceChildren(...Object.entries(RENDER_STYLES).map(([value, textContent]) =>
  Object.assign(document.createElement('option'), { value, textContent })));
function showRenderStyle() {
  if (!model) return;
  model.renderStyle?.restore();
  model.mesh.userData.shadedMaterials = model.mesh.material;
  model.renderStyle = applyRenderStyle(model.mesh, $('render-style').value, { wireframe });
  document.body.dataset.renderStyle = $('render-style').value;
}
$('render-style').addEventListener('change', showRenderStyle);
// The view as it is on screen (the canvas keeps its drawing buffer).
$('export-png').addEventListener('click', () => {
  renderer.render(scene, camera);
  renderer.domElement.toBlob(async (blob) => {
    if (!blob) return showError('the view could not be captured');
    const base = (model?.name || 'view').replace(/\.[^.]+$/, '');
    downloadBytes(new Uint8Array(await blob.arrayBuffer()), `${base}-${$('render-style').value}.png`);
  }, 'image/png');
});

// ---- LoD tab -------------------------------------------------------------------------------------
let lods = []; // [{model, stats, f1}] per level, finest first

function disposeModel(m) {
  scene.remove(m.mesh);
  m.mesh.geometry.dispose();
  for (const mat of m.mesh.material) { mat.map?.dispose(); mat.dispose(); }
}

function clearLods() {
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

function layoutLods() {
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
  const budget = Math.max(0, Math.floor(Number($('lod-budget').value) || 0));
  if (!budget && (!levels.length || levels.some((e) => !(e > 0 && e < 1)))) {
    showError('Levels must be epsilon values between 0 and 1, separated by commas (for example 0.01,0.025,0.035).');
    return;
  }
  try {
    const result = await client.call('lod', { levels, budget, occlusion: $('lod-occlusion').checked,
      atlasTexels: Number($('lod-atlas').value) });
    clearLods();
    lods = result.map((r) => ({ model: buildModel(r), stats: r.stats, f1: null }));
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
// ---- Forest view: instances of the tree on a terrain, each drawn at the level its screen size
// asks for (the chain's screen-coverage hints 0.4, 0.13, 0.044, ...), as the thesis's Fig. 3.7.
let forest = null;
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
  forest = { group, levels, positions, radius, ground, side, counts: [] };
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

function closeForest() {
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
function updateForest(time) {
  const tanHalf = Math.tan(THREE.MathUtils.degToRad(camera.fov / 2));
  const hints = forest.levels.map((_, i) => 0.4 / 3 ** (i - 1));  // level 0 (the original) above the first hint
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

// Hooks for automated tests and embedding pages: where an element appears on screen (CSS pixels,
// relative to the canvas), or null when it is not in the view.
window.formwerkApp = {
  forestState() {
    return forest ? { counts: forest.counts, triangles: forest.triangles, trees: forest.positions.length } : null;
  },
  elementScreenPosition(id) {
    if (!model) return null;
    const pos = model.mesh.geometry.getAttribute('position');
    const c = new THREE.Vector3(), p = new THREE.Vector3();
    let n = 0;
    for (let k = 0; k < model.faceElement.length; ++k) {
      if (model.faceElement[k] !== id) continue;
      for (let j = 0; j < 3; ++j) c.add(p.fromBufferAttribute(pos, model.index[3 * k + j]));
      n += 3;
    }
    if (!n) return null;
    c.divideScalar(n).project(camera);
    if (Math.abs(c.x) > 1 || Math.abs(c.y) > 1) return null;
    const rect = renderer.domElement.getBoundingClientRect();
    return { x: (c.x + 1) / 2 * rect.width, y: (1 - c.y) / 2 * rect.height };
  },
};

// ---- start ------------------------------------------------------------------------------------
(async () => {
  try {
    const { samples, threads } = await client.call('init');
    $('engine-info').textContent = `wasm · ${threads} thread${threads === 1 ? '' : 's'}`;
    const select = $('sample-select');
    select.replaceChildren(...samples.map((s) => Object.assign(document.createElement('option'), { value: s, textContent: s })));
    const initial = new URLSearchParams(location.search).get('sample') || 'tree';
    select.value = samples.includes(initial) ? initial : samples[0];
    await loadSample(select.value);
  } catch (e) {
    showError(`Formwerk could not start: ${e.message}`);
  } finally {
    document.body.dataset.ready = '1';
  }
})();

// ---- Growth tab (thesis chapter 6.3-6.4) ----------------------------------------------------------
// The worker holds the growth session; the page shows the grown surface in place of the model, the
// obstacle, the painted growth vectors and the ring snapshots (cut by a clipping plane).
const growthView = {
  active: false, playing: false, surface: null, obstacle: null, vectors: null, rings: [], stepsDone: 0,
  brush: false, diag: 1, checker: null, bark: null, lastRing: 0,
  preview: null, offset: [0, 0, 0], obstacleFile: null, drag: null, previewToken: 0,
};
renderer.localClippingEnabled = true;
const sectionPlane = new THREE.Plane(new THREE.Vector3(0, 0, -1), 0);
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

function checkerTexture() {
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
function barkTexture() {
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

// ---- Bark cracks (Sec. 6.5) ---------------------------------------------------------------------
// Species presets: the initial stress pattern (Fig. 6.13) with cracking parameters from Table 6.2.
const crackPresets = {
  none: { cpi: 10, rpi: 1, alpha: 0.4, esa: 0.4 },
  vertical: { cpi: 10, rpi: 1, alpha: 0.6, esa: 0.4 },     // Table 6.2 "Tree close-up" (RPI 0 there)
  horizontal: { cpi: 8, rpi: 1, alpha: 0.4, esa: 0.5 },    // "Hand"
  mixed: { cpi: 15, rpi: 5, alpha: 0.3, esa: 0.3 },        // "Kitten"
};
$('growth-crack-preset').addEventListener('change', () => {
  const p = crackPresets[$('growth-crack-preset').value];
  $('growth-crack-cpi').value = p.cpi;
  $('growth-crack-rpi').value = p.rpi;
  for (const [id, v] of [['growth-crack-alpha', p.alpha], ['growth-crack-esa', p.esa]]) {
    $(id).value = v;
    $(id).dispatchEvent(new Event('input'));
  }
  sendCrackOptions();
});
function crackSpec() {
  const num = (id) => Number($(id).value);
  const edge = growthView.edgeLength || 0;
  return {
    enabled: $('growth-cracks').checked,
    pattern: $('growth-crack-preset').value,
    options: {
      threshold: num('growth-crack-threshold'), cpi: Math.max(1, Math.round(num('growth-crack-cpi'))),
      rpi: Math.max(0, Math.round(num('growth-crack-rpi'))), tipStress: num('growth-crack-alpha'),
      snapAngle: num('growth-crack-esa') * Math.PI, gain: num('growth-crack-gain'), curvature: num('growth-crack-curvature'),
    },
    geometry: { width: edge > 0 ? num('growth-crack-width') * edge : 0, depth: num('growth-crack-depth') },
  };
}
// While growing, a changed parameter goes to the worker at once (the surface is redrawn).
let crackOptionsPending = false;
async function sendCrackOptions() {
  if (!growthView.active) return;
  if (crackOptionsPending) return;
  crackOptionsPending = true;
  await Promise.resolve();
  crackOptionsPending = false;
  try {
    const r = await client.call('growthCracks', { cracks: crackSpec() });
    showGrowthSurface(r);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
  setGrowthButtons();
}
for (const id of ['growth-cracks', 'growth-crack-threshold', 'growth-crack-cpi', 'growth-crack-rpi', 'growth-crack-alpha',
  'growth-crack-esa', 'growth-crack-gain', 'growth-crack-curvature', 'growth-crack-width', 'growth-crack-depth'])
  $(id).addEventListener('change', sendCrackOptions);
$('growth-crack-lines').addEventListener('change', () => showCrackLines(growthView.crackLines));

function showCrackLines(lines) {
  disposeObject(growthView.cracks);
  growthView.cracks = null;
  growthView.crackLines = lines || null;
  if (!lines || !$('growth-crack-lines').checked) return;
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(lines, 3));
  growthView.cracks = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: 0xffd54a, depthTest: false }));
  growthView.cracks.renderOrder = 2;
  scene.add(growthView.cracks);
}

function showCrackStats(result) {
  const c = result.cracks;
  if (!c) {
    $('growth-crack-stats').textContent = '';
    delete document.body.dataset.growthCrackEdges;
    showCrackLines(null);
    return;
  }
  const s = c.stats;
  growthView.maxStress = s.max_stress;
  document.body.dataset.growthCrackEdges = String(s.crack_edges);
  document.body.dataset.growthCrackComponents = String(s.crack_components);
  document.body.dataset.growthCrackSegments = String(c.lines.length / 6);
  let deepest = 0;
  for (const d of c.depth) deepest = Math.max(deepest, d);
  document.body.dataset.growthCrackDepth = deepest.toFixed(5);
  $('growth-crack-stats').textContent = `${s.crack_edges} crack edges in ${s.crack_components} crack${s.crack_components === 1 ? '' : 's'}, ` +
    `length ${Number(s.crack_length).toFixed(3)}, largest separation stress ${Number(s.max_stress).toFixed(3)}.`;
  showCrackLines(c.lines);
}

$('growth-crack-now').addEventListener('click', async () => {
  try {
    showGrowthSurface(await client.call('growthCrackStroke', { stroke: null, iterations: 10 }));
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});
$('growth-crack-stroke').addEventListener('click', () => {
  growthView.crackStroke = !growthView.crackStroke;
  if (growthView.crackStroke && growthView.brush) $('growth-brush').click();  // one tool at a time
  $('growth-crack-stroke').setAttribute('aria-pressed', String(growthView.crackStroke));
  document.body.dataset.growthCrackStroke = String(growthView.crackStroke);
});
// The stroke tool: a drag along the surface collects its points; on release the stroke's stress is set
// and the bark cracks along it. Capture phase: the view stays still.
$('viewport').addEventListener('pointerdown', (e) => {
  if (!growthView.crackStroke || !growthView.surface || e.button !== 0) return;
  const hit = growthSurfaceHit(e);
  if (!hit) return;
  controls.enabled = false;
  growthView.crackPath = [hit.point.toArray()];
  e.stopPropagation();
}, true);
renderer.domElement.addEventListener('pointermove', (e) => {
  if (!growthView.crackPath) return;
  const hit = growthSurfaceHit(e);
  if (!hit) return;
  const last = growthView.crackPath[growthView.crackPath.length - 1];
  if (hit.point.distanceTo(new THREE.Vector3(...last)) > 0.005 * growthView.diag) growthView.crackPath.push(hit.point.toArray());
});
window.addEventListener('pointerup', async () => {
  const path = growthView.crackPath;
  if (!path) return;
  growthView.crackPath = null;
  controls.enabled = true;
  if (path.length < 2) return;
  // The stroke's stress exceeds every node's now, so its crack goes first within the CPI budget; its
  // radius is the core's default (two edge lengths: whole fans of triangles around the stroke).
  const radius = 2 * (growthView.edgeLength || 0.02 * growthView.diag);
  const stress = Math.max(3 * Number($('growth-crack-threshold').value), 1.2 * (growthView.maxStress || 0));
  try {
    const r = await client.call('growthCrackStroke', { stroke: { points: path, radius: 0, stress }, iterations: 20 });
    showGrowthSurface(r);
    // Crack segments along the stroke: both ends within two radii of it.
    const near = (p) => {
      let best = Infinity;
      for (let i = 1; i < path.length; ++i) {
        const a = new THREE.Vector3(...path[i - 1]), b = new THREE.Vector3(...path[i]);
        best = Math.min(best, new THREE.Line3(a, b).closestPointToPoint(p, true, new THREE.Vector3()).distanceTo(p));
      }
      return best < 2 * radius;
    };
    let along = 0;
    const lines = growthView.crackLines || [];
    for (let i = 0; i < lines.length; i += 6)
      if (near(new THREE.Vector3(lines[i], lines[i + 1], lines[i + 2])) && near(new THREE.Vector3(lines[i + 3], lines[i + 4], lines[i + 5]))) ++along;
    document.body.dataset.growthCrackAlongStroke = String(along);
    document.body.dataset.growthCrackStrokes = String(Number(document.body.dataset.growthCrackStrokes || 0) + 1);
  } catch (err) {
    if (!err.cancelled) showError(err.message);
  }
});

function growthMaterial(crackShading = !!growthView.surface?.geometry.getAttribute('color')) {
  const checker = $('growth-checker').checked, bark = $('growth-bark').checked && !checker;
  const m = new THREE.MeshStandardMaterial({
    vertexColors: crackShading,
    color: checker || bark ? 0xffffff : 0x9a7452, map: checker ? checkerTexture() : (bark ? barkTexture() : null), roughness: 0.9, metalness: 0,
    side: THREE.DoubleSide, clippingPlanes: $('growth-section').checked ? [sectionPlane] : [], wireframe,
  });
  if (bark) {
    // Constant bark cell size (thesis Sec. 6.4.6): a mip pyramid whose level k repeats the tile 2^k
    // times per UV unit, sampled at level log2(texture magnification) per fragment and blended
    // between the two nearest levels, so new cells appear as the surface stretches.
    m.onBeforeCompile = (shader) => {
      shader.vertexShader = 'attribute float magnification;\nvarying float vMagnification;\n' +
        shader.vertexShader.replace('#include <uv_vertex>', '#include <uv_vertex>\n  vMagnification = magnification;');
      shader.fragmentShader = 'varying float vMagnification;\n' + shader.fragmentShader.replace('#include <map_fragment>', `
        #ifdef USE_MAP
          float barkLevel = clamp(log2(max(vMagnification, 1e-4)), -4.0, 12.0);
          float barkBase = floor(barkLevel);
          vec4 barkA = texture2D(map, vMapUv * exp2(barkBase));
          vec4 barkB = texture2D(map, vMapUv * exp2(barkBase + 1.0));
          diffuseColor *= mix(barkA, barkB, barkLevel - barkBase);
        #endif`);
    };
    m.customProgramCacheKey = () => 'growth-bark';
  }
  return m;
}

function disposeObject(o) {
  if (!o) return;
  scene.remove(o);
  o.geometry?.dispose();
  if (o.material && !Array.isArray(o.material)) o.material.dispose();
}

function showGrowthSurface(result) {
  const g = result.geometry;
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(g.positions, 3));
  geometry.setAttribute('normal', new THREE.BufferAttribute(g.normals, 3));
  if (g.uvs) geometry.setAttribute('uv', new THREE.BufferAttribute(g.uvs, 2));
  if (result.cracks?.depth?.length === g.positions.length / 3) {
    // Darker inside the cracks: the displaced depth over the deepest.
    const d = result.cracks.depth;
    let deepest = 0;
    for (const x of d) deepest = Math.max(deepest, x);
    const colors = new Float32Array(d.length * 3);
    for (let i = 0; i < d.length; ++i) {
      const k = deepest > 0 ? 1 - 0.8 * Math.min(1, d[i] / (0.6 * deepest)) : 1;
      colors[3 * i] = colors[3 * i + 1] = colors[3 * i + 2] = k;
    }
    geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  }
  if (result.magnification) {
    geometry.setAttribute('magnification', new THREE.BufferAttribute(result.magnification, 1));
    let max = 0;
    for (const x of result.magnification) max = Math.max(max, x);
    document.body.dataset.growthMagnification = max.toFixed(3);
  }
  geometry.setIndex(new THREE.BufferAttribute(g.indices, 1));
  geometry.computeBoundingSphere();
  disposeObject(growthView.surface);
  growthView.surface = new THREE.Mesh(geometry, growthMaterial(!!geometry.getAttribute('color')));
  scene.add(growthView.surface);
  if (model) {
    model.mesh.visible = false;
    clearHighlight();  // a picked element of the hidden model
  }
  const s = result.stats;
  growthView.stepsDone = s.step ?? 0;
  document.body.dataset.growthStep = String(growthView.stepsDone);
  document.body.dataset.growthVertices = String(s.interface_vertices);
  document.body.dataset.growthInverted = String(s.inverted_tets ?? 0);
  $('growth-stats').textContent = `Step ${s.step} (age ${Number(s.age).toFixed(3)}): ${s.interface_vertices} surface vertices, ` +
    `${s.interface_triangles} triangles, ${s.tets} tets, minimum tet quality ${Number(s.min_tet_quality).toFixed(3)}, ` +
    `${s.inverted_tets ?? 0} inverted, ${s.frozen_vertices} frozen at obstacles or contacts, volume ${Number(s.volume).toFixed(4)}` +
    (s.ms_total !== undefined ? `, ${Number(s.ms_total).toFixed(0)} ms` : '') + '.' +
    (result.animation?.every ? ` Animation: ${result.animation.frames} frame${result.animation.frames === 1 ? '' : 's'}` +
      (result.animation.full ? ' (recording stopped: 512 MB of frames).' : '.') : '');
  growthView.frames = result.animation?.frames ?? 0;
  document.body.dataset.growthFrames = String(growthView.frames);
  if (s.edge_length) growthView.edgeLength = s.edge_length;
  showCrackStats(result);
  // Ring snapshots: the surface every N steps (and the start).
  const every = Number($('growth-rings-every').value);
  if (every > 0 && (growthView.stepsDone === 0 || growthView.stepsDone - growthView.lastRing >= every)) {
    growthView.lastRing = growthView.stepsDone;
    const ringGeometry = geometry.clone();
    const shade = growthView.rings.length % 2 ? 0x6b4a2e : 0xd9b88c;
    const ring = new THREE.Mesh(ringGeometry, new THREE.MeshStandardMaterial({
      color: shade, side: THREE.DoubleSide, roughness: 1, clippingPlanes: [sectionPlane] }));
    ring.visible = $('growth-section').checked;
    growthView.rings.push(ring);
    scene.add(ring);
  }
  document.body.dataset.growthRings = String(growthView.rings.length);
}

function showGrowthVectors(vectors) {
  disposeObject(growthView.vectors);
  growthView.vectors = null;
  if (!$('growth-vectors').checked || !vectors) return;
  const n = vectors.length / 6, len = 0.04 * growthView.diag;
  const pos = new Float32Array(6 * n);
  for (let i = 0; i < n; ++i) {
    for (let k = 0; k < 3; ++k) {
      pos[6 * i + k] = vectors[6 * i + k];
      pos[6 * i + 3 + k] = vectors[6 * i + k] + len * vectors[6 * i + 3 + k];
    }
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  growthView.vectors = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: 0x5fd35f }));
  scene.add(growthView.vectors);
}

function updateSection() {
  const on = $('growth-section').checked;
  const box = new THREE.Box3();
  if (growthView.surface) box.setFromObject(growthView.surface);
  const depth = Number($('growth-section-depth').value);
  sectionPlane.constant = box.isEmpty() ? 0 : box.min.z + depth * (box.max.z - box.min.z);
  for (const r of growthView.rings) r.visible = on;
  if (growthView.surface) {
    growthView.surface.material.dispose();
    growthView.surface.material = growthMaterial();
  }
}
$('growth-section').addEventListener('change', updateSection);
$('growth-section-depth').addEventListener('input', updateSection);
$('growth-checker').addEventListener('change', () => {
  if ($('growth-checker').checked) $('growth-bark').checked = false;
  if (!growthView.surface) return;
  if ($('growth-checker').checked && !growthView.surface.geometry.getAttribute('uv'))
    showError('This model has no texture coordinates; the checkerboard needs a model with UVs (e.g. the trunk sample).');
  updateSection();
});
$('growth-bark').addEventListener('change', () => {
  if ($('growth-bark').checked) $('growth-checker').checked = false;
  document.body.dataset.growthBark = String($('growth-bark').checked);
  if (!growthView.surface) return;
  if ($('growth-bark').checked && !growthView.surface.geometry.getAttribute('magnification')) {
    $('growth-bark').checked = false;
    showError('This model has no texture coordinates; the bark texture needs a model with UVs (e.g. the trunk sample).');
  }
  updateSection();
});
$('growth-vectors').addEventListener('change', async () => {
  if (!growthView.active) return;
  try {
    const r = await client.call('growthVectors');
    showGrowthVectors(r.vectors);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});

function setGrowthButtons() {
  const a = growthView.active;
  $('growth-play').disabled = !a;
  $('growth-step').disabled = !a || growthView.playing;
  $('growth-reset').disabled = !a;
  $('growth-brush').disabled = !a;
  $('growth-brush-clear').disabled = !a;
  $('growth-export').disabled = !a;
  $('growth-crack-stroke').disabled = !a || !$('growth-cracks').checked;
  $('growth-crack-now').disabled = !a || !$('growth-cracks').checked;
  $('growth-export-anim').disabled = !a || !growthView.frames;
  $('growth-start').disabled = growthView.playing;
  $('growth-play').textContent = growthView.playing ? 'Pause' : 'Play';
  $('growth-play').setAttribute('aria-pressed', String(growthView.playing));
  document.body.dataset.growthPlaying = String(growthView.playing);
}

function clearGrowthView() {
  growthView.playing = false;
  growthView.active = false;
  disposeObject(growthView.surface);
  disposeObject(growthView.obstacle);
  disposeObject(growthView.vectors);
  disposeObject(growthView.cracks);
  for (const r of growthView.rings) disposeObject(r);
  Object.assign(growthView, { surface: null, obstacle: null, vectors: null, cracks: null, crackLines: null, rings: [], stepsDone: 0, lastRing: 0, frames: 0 });
  delete document.body.dataset.growthCrackEdges;
  if ($('growth-crack-stats')) $('growth-crack-stats').textContent = '';
  if (model) model.mesh.visible = true;
  delete document.body.dataset.growthStep;
  delete document.body.dataset.growthFrames;
  $('growth-stats').textContent = '';
  setGrowthButtons();
  refreshObstaclePreview();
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
async function refreshObstaclePreview() {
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
function growthSurfaceHit(e) {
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
