import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { $ } from './session.js';
import { resetTabs } from './tabs.js';

// The viewer: the three.js scene, camera and fit, the model on display, picking and highlight. It
// knows no tab: the tabs hook into it (a frame, a pick, a shown model) and the registry (tabs.js)
// clears them when the model changes.
// ---- three.js scene ---------------------------------------------------------------------------
const frameHooks = [], pickHooks = [], pickGuards = [], modelHooks = [];
// fn(time) before each frame is drawn (the forest switches its trees' levels).
export function onFrame(fn) { frameHooks.push(fn); }
// fn(elementName, shiftKey) after a click picks an element of the model.
export function onPick(fn) { pickHooks.push(fn); }
// Clicks pick nothing while a guard says no (the growth brush paints instead).
export function guardPick(fn) { pickGuards.push(fn); }
// fn() after a model is shown (its info, its render style).
export function onModelShown(fn) { modelHooks.push(fn); }
export const viewport = $('viewport');
export const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
renderer.outputColorSpace = THREE.SRGBColorSpace;
viewport.appendChild(renderer.domElement);
export const scene = new THREE.Scene();
scene.background = new THREE.Color(0x30353c);
export const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 1000);
camera.position.set(2, 1.5, 3);
export const controls = new OrbitControls(camera, renderer.domElement);
controls.enableDamping = true;
scene.add(new THREE.HemisphereLight(0xf4f1ea, 0x4a4036, 1.1));
export const sun = new THREE.DirectionalLight(0xffffff, 1.7);
sun.position.set(3, 5, 4);
scene.add(sun);
export const grid = new THREE.GridHelper(10, 20, 0x555b63, 0x40454c);
scene.add(grid);

export let model = null; // {mesh: THREE.Mesh, faceElement: Uint32Array, geometry, info, name, highlight}
export let wireframe = false;
export function setWireframe(on) {
  wireframe = on;
  if (model) for (const m of model.mesh.material) m.wireframe = wireframe;
  if (model) for (const m of model.mesh.userData.shadedMaterials ?? []) m.wireframe = wireframe;
}

function resize() {
  const w = viewport.clientWidth, h = viewport.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
}
new ResizeObserver(resize).observe(viewport);
resize();
export let frameTimes = [];
renderer.setAnimationLoop((time) => {
  controls.update();
  for (const f of frameHooks) f(time);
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
export function buildModel(result) {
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

export function showModel(result, { keepView = false, keepStyles = false } = {}) {
  resetTabs('model', { keepStyles });  // a new or edited model: growth, levels, grouping start again from it
  if (model) {
    model.renderStyle?.restore();
    scene.remove(model.mesh);
    model.mesh.geometry.dispose();
    for (const m of model.mesh.material) { m.map?.dispose(); m.dispose(); }
    clearHighlight();
  }
  model = buildModel(result);
  scene.add(model.mesh);
  if (!keepView) fitView();
  document.body.dataset.elements = String(result.geometry.elementNames.length);
  for (const f of modelHooks) f();
  $('model-name').textContent = result.name;
  document.body.dataset.model = result.name;
}

export function fitView() {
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
export const raycaster = new THREE.Raycaster();
let downAt = null;
renderer.domElement.addEventListener('pointerdown', (e) => { downAt = [e.clientX, e.clientY]; });
renderer.domElement.addEventListener('pointerup', (e) => {
  if (!downAt || Math.hypot(e.clientX - downAt[0], e.clientY - downAt[1]) > 4 || !model) return;
  // Not while the grown surface stands in for the model (a click there paints or does nothing).
  if (!model.mesh.visible || pickGuards.some((allowed) => !allowed())) return;
  const rect = renderer.domElement.getBoundingClientRect();
  const ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
  raycaster.setFromCamera(ndc, camera);
  const hit = raycaster.intersectObject(model.mesh, false)[0];
  if (hit) selectElement(model.faceElement[hit.faceIndex]);
  else selectElement(-1);
  if (hit) for (const f of pickHooks) f(model.geometry.elementNames[model.faceElement[hit.faceIndex]], e.shiftKey);
});

export function clearHighlight() {
  if (model?.highlight) {
    scene.remove(model.highlight);
    model.highlight.geometry.dispose();
    model.highlight.material.dispose();
    model.highlight = null;
  }
}

export function selectElement(id) {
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
