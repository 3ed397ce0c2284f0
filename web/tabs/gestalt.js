import * as THREE from 'three';
import { $, client, showError } from '../session.js';
import { direction } from './sketch.js';
import { camera, grid, model, raycaster, renderer, scene } from '../viewer.js';
import { registerTab } from '../tabs.js';

// ---- Gestalt tab ---------------------------------------------------------------------------------
let gestalt = null; // {result, overlay, triangleGroups, colours}

const GROUP_COLOURS = [0x4e79a7, 0xf28e2b, 0x59a14f, 0xe15759, 0x76b7b2, 0xedc948, 0xb07aa1, 0xff9da7, 0x9c755f, 0x86bcb6];

export function clearGestalt() {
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

export async function runGrouping() {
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
export async function editGroups(kind, sketch) {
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

registerTab({ id: 'gestalt', reset(reason) { if (reason !== 'load') clearGestalt(); } });
