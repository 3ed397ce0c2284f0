import * as THREE from 'three';
import { $, client, showError } from '../session.js';
import { barkTexture, checkerTexture, growthSurfaceHit, growthView, refreshObstaclePreview, sectionPlane } from './growth.js';
import { clearHighlight, controls, model, renderer, scene, wireframe } from '../viewer.js';
import { registerTab } from '../tabs.js';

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
export function crackSpec() {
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

export function disposeObject(o) {
  if (!o) return;
  scene.remove(o);
  o.geometry?.dispose();
  if (o.material && !Array.isArray(o.material)) o.material.dispose();
}

export function showGrowthSurface(result) {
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

export function showGrowthVectors(vectors) {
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

export function updateSection() {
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

export function setGrowthButtons() {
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

export function clearGrowthView() {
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

registerTab({ id: 'cracks' });
