import * as THREE from 'three';
import { RENDER_STYLES, applyRenderStyle } from '../render_styles.js';
import { $, client, downloadBytes, setCurrentSource, showError } from '../session.js';
import { layerMode } from './sketch.js';
import { downloadCurrent } from '../toolbar.js';
import { camera, controls, model, onModelShown, onPick, raycaster, renderer, scene, showModel, wireframe } from '../viewer.js';
import { registerTab } from '../tabs.js';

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
export let stylize = null; // {segments: analyses, styles: Map(segment id -> style), selected: id, aligned: Map(id -> families)}
const PLANE_PATTERNS = ['parallel_planes', 'crossed_planes', 'orthogonal_planes'];

export function clearStylize() {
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
export function pickSegment(elementName, add = false) {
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
    setCurrentSource({ kind: 'file', name: `${(model?.name || 'model').replace(/\.[^.]+$/, '')}.glb`, bytes: result.glb.buffer.slice(0) });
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
export function showRenderStyle() {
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

registerTab({ id: 'stylize', reset(reason, { keepStyles } = {}) { if (reason !== 'load' && !keepStyles) clearStylize(); } });
onModelShown(showRenderStyle);
onPick((name, shiftKey) => { if (stylize && !$('stylize-segment').closest('.tab-panel').hidden) pickSegment(name, shiftKey); });
