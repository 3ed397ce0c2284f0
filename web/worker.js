// Module worker that owns the Formwerk wasm module and the current model. All heavy work happens
// here; the page only renders. Messages:
//   page -> worker: {id, op, args}
//   worker -> page: {id, type: 'progress', stage, value?} | {id, type: 'result', value} |
//                   {id, type: 'error', message}
// A model that fails to load never replaces the current one.
//
// On a cross-origin isolated page (scripts/serve sends COOP/COEP) the threaded build runs the core's
// parallel loops on every core; elsewhere, or where it was not built, the single-threaded one.
async function loadFormwerk() {
  if (self.crossOriginIsolated) {
    try {
      const threaded = await import('/build/wasm-threads/formwerk.js');
      return await threaded.createFormwerk();
    } catch (e) {
      // Not built, or its workers could not start: the single-threaded build does the same work.
      console.warn('Formwerk: the threaded wasm build is unavailable, using one thread:', e?.message ?? e);
    }
  }
  return (await import('/build/wasm/formwerk.js')).createFormwerk();
}
const formwerkReady = loadFormwerk();
let current = null; // FormwerkMesh
let currentName = '';
let lodLevels = []; // FormwerkMesh per level of the current model, finest first
let session = null; // GestaltSession of the current model (after 'gestalt')
let sourceSession = null; // the session the current gallery came from (for transfer)
let gallery = []; // FormwerkMesh per alternative of the last sketch (one of them may be current)
const undoStack = [], redoStack = []; // earlier / undone models (FormwerkMesh), newest last
let styleSession = null; // StylizeSession of the model the styles apply to (it keeps its own copy)
let styled = null; // the model the last styles made (current while they are shown)
let growth = null; // GrowthSession of the current model (after 'growthStart')
let growthSurface = null; // FormwerkMesh: the last grown surface
// Animation frames recorded while growing: {step, name, glb, vertices, triangles, magnification}.
const animation = { every: 0, frames: [], bytes: 0, full: false, step: 0 };
const kMaxAnimationBytes = 512 * 1024 * 1024;
// Bark cracks (thesis Sec. 6.5): the displayed surface is the displaced crack geometry with these
// options ({width, depth} in mesh units and over the width); exports check it for self-intersections.
let crackGeometry = null;
function clearGrowth() {
  growth?.delete();
  growth = null;
  crackGeometry = null;
  growthSurface?.delete();
  growthSurface = null;
  Object.assign(animation, { every: 0, frames: [], bytes: 0, full: false, step: 0 });
}

function owned(mesh) {
  return mesh === current || undoStack.includes(mesh) || redoStack.includes(mesh);
}
function clearGallery() {
  for (const m of gallery) if (!owned(m)) m.delete();
  gallery = [];
  if (sourceSession && sourceSession !== session) sourceSession.delete();
  sourceSession = null;
}
function clearSession() {
  if (session !== sourceSession) session?.delete();
  session = null;
}
function clearStyles() {
  styleSession?.delete();
  styleSession = null;
  styled = null;
}
function clearHistory() {
  for (const m of [...undoStack, ...redoStack]) if (m !== current) m.delete();
  undoStack.length = 0;
  redoStack.length = 0;
}

function clearLevels() {
  for (const l of lodLevels) l.delete();
  lodLevels = [];
}

// Triangles reordered by material (a counting sort, stable) so the page draws one group per
// material without sorting on the UI thread; faceElement[k] is the element of sorted triangle k,
// faceTriangle[k] its index in the mesh.
function groupByMaterial(geometry) {
  const { indices, elementIds, materialIds } = geometry;
  const nt = elementIds.length;
  const nm = Math.max(1, geometry.materials.length);
  const starts = new Uint32Array(nm + 1);
  for (let t = 0; t < nt; ++t) starts[materialIds[t] + 1]++;
  for (let m = 0; m < nm; ++m) starts[m + 1] += starts[m];
  const next = starts.slice(0, nm);
  const sorted = new Uint32Array(indices.length);
  const faceElement = new Uint32Array(nt);
  const faceTriangle = new Uint32Array(nt); // the mesh's own index of sorted triangle k
  for (let t = 0; t < nt; ++t) {
    const k = next[materialIds[t]]++;
    faceTriangle[k] = t;
    sorted[3 * k] = indices[3 * t];
    sorted[3 * k + 1] = indices[3 * t + 1];
    sorted[3 * k + 2] = indices[3 * t + 2];
    faceElement[k] = elementIds[t];
  }
  const groups = [];
  for (let m = 0; m < nm; ++m) {
    if (starts[m + 1] > starts[m]) groups.push({ start: 3 * starts[m], count: 3 * (starts[m + 1] - starts[m]), material: m });
  }
  geometry.indices = sorted;
  geometry.faceElement = faceElement;
  geometry.faceTriangle = faceTriangle;
  geometry.groups = groups;
  delete geometry.elementIds;
  delete geometry.materialIds;
}

function geometryMessage(mesh, name) {
  const geometry = mesh.geometry();
  const info = mesh.info();
  groupByMaterial(geometry);
  const transfer = [geometry.positions.buffer, geometry.normals.buffer, geometry.indices.buffer,
    geometry.faceElement.buffer, geometry.faceTriangle.buffer];
  if (geometry.uvs) transfer.push(geometry.uvs.buffer);
  for (const t of geometry.textures) transfer.push(t.rgba.buffer);
  return { value: { name, info, geometry }, transfer };
}

// A new model from a file or a sample: history, gallery and grouping start afresh.
function replaceCurrent(mesh, name) {
  clearGrowth();
  clearLevels();
  clearSession();
  clearStyles();
  const old = current;
  current = null;
  clearGallery();
  clearHistory();
  if (old) old.delete();
  current = mesh;
  currentName = name;
}

// The current model becomes `mesh` by an edit (an abstraction, undo, redo): no deletion, the caller
// keeps the old one in the history.
function editCurrent(mesh, { keepStyles = false } = {}) {
  clearGrowth();
  clearLevels();
  clearSession();
  if (!keepStyles) clearStyles();  // another edit, undo or redo: styles start again from an analysis
  current = mesh;
}

function editMessage(extra) {
  const msg = geometryMessage(current, currentName);
  const glb = current.toGLB(); // the page keeps it: a cancelled (restarted) worker gets the edit back
  Object.assign(msg.value, extra);
  msg.value.glb = glb;
  msg.value.history = { undo: undoStack.length, redo: redoStack.length };
  msg.transfer.push(glb.buffer);
  return msg;
}

// ---- growth obstacles: closed boxes and prisms placed beside the model's bounds ----------------
function bounds(mesh) {
  const p = mesh.geometry().positions;
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; i += 3) for (let k = 0; k < 3; ++k) { lo[k] = Math.min(lo[k], p[i + k]); hi[k] = Math.max(hi[k], p[i + k]); }
  return { lo, hi };
}
// A box (size: along the radial direction, height, along the tangent) at centre c, turned by angle
// theta about the vertical, as OBJ lines appended to `obj` (vertex numbering continues).
function boxObj(obj, c, size, theta, sides = 4) {
  const base = obj.count;
  const [sr, sh, st] = size.map((x) => x / 2);
  const cos = Math.cos(theta), sin = Math.sin(theta);
  const pts = [];
  if (sides === 4) {
    for (const [r, t] of [[-sr, -st], [sr, -st], [sr, st], [-sr, st]]) pts.push([r, t]);
  } else {
    for (let k = 0; k < sides; ++k) pts.push([sr * Math.cos((2 * Math.PI * k) / sides), st * Math.sin((2 * Math.PI * k) / sides)]);
  }
  for (const y of [-sh, sh])
    for (const [r, t] of pts) {
      // radial axis (cos, 0, sin), tangent axis (-sin, 0, cos)
      obj.lines.push(`v ${c[0] + r * cos - t * sin} ${c[1] + y} ${c[2] + r * sin + t * cos}`);
    }
  const n = pts.length, v = (i) => base + i + 1;
  obj.count += 2 * n;
  for (let k = 1; k + 1 < n; ++k) {
    obj.lines.push(`f ${v(0)} ${v(k + 1)} ${v(k)}`);
    obj.lines.push(`f ${v(n)} ${v(n + k)} ${v(n + k + 1)}`);
  }
  for (let k = 0; k < n; ++k) {
    const k1 = (k + 1) % n;
    obj.lines.push(`f ${v(k)} ${v(k1)} ${v(n + k1)}`);
    obj.lines.push(`f ${v(k)} ${v(n + k1)} ${v(n + k)}`);
  }
}
function obstacleObj(mesh, { kind, angle = 180, gap = 0.1, offset = [0, 0, 0] }) {
  const { lo, hi } = bounds(mesh);
  const W = Math.max(hi[0] - lo[0], hi[2] - lo[2]), H = hi[1] - lo[1];
  const cx = (lo[0] + hi[0]) / 2, cz = (lo[2] + hi[2]) / 2;
  const theta = (angle * Math.PI) / 180;
  const dir = [Math.cos(theta), Math.sin(theta)], tan = [-Math.sin(theta), Math.cos(theta)];
  // Distance from the centre to the bounds in this direction, then the gap.
  const reach = Math.min(Math.abs((hi[0] - lo[0]) / 2 / (dir[0] || 1e-9)), Math.abs((hi[2] - lo[2]) / 2 / (dir[1] || 1e-9)));
  const d0 = reach + gap * W;
  const at = (dist, along = 0, y = lo[1] + H / 2) =>
    [cx + dir[0] * dist + tan[0] * along + offset[0], y + offset[1], cz + dir[1] * dist + tan[1] * along + offset[2]];
  const obj = { lines: [], count: 0 };
  if (kind === 'box') boxObj(obj, at(d0 + 0.15 * W), [0.3 * W, 0.5 * H, 0.3 * W], theta);
  else if (kind === 'cylinder') boxObj(obj, at(d0 + 0.12 * W), [0.24 * W, 0.8 * H, 0.24 * W], theta, 24);
  else if (kind === 'sign') {
    const plateH = 0.25 * H, t = 0.03 * W;
    boxObj(obj, at(d0 + t / 2, 0, lo[1] + 0.55 * H), [t, plateH, 0.9 * W], theta);          // the plate, facing the model
    boxObj(obj, at(d0 + 2 * t + 0.04 * W, 0, lo[1] + 0.36 * H), [0.08 * W, 0.72 * H, 0.08 * W], theta);  // its post
  } else if (kind === 'fence') {
    for (const along of [-0.6, -0.2, 0.2, 0.6]) boxObj(obj, at(d0 + 0.04 * W, along * W, lo[1] + 0.35 * H), [0.08 * W, 0.7 * H, 0.08 * W], theta);
  } else {
    return null;
  }
  return new TextEncoder().encode(obj.lines.join('\n') + '\n');
}

// A loaded mesh moved by `offset`, as OBJ bytes (positions and triangles only).
function translatedObj(mesh, offset) {
  const g = mesh.geometry();
  const lines = [];
  for (let i = 0; i < g.positions.length; i += 3)
    lines.push(`v ${g.positions[i] + offset[0]} ${g.positions[i + 1] + offset[1]} ${g.positions[i + 2] + offset[2]}`);
  for (let t = 0; t < g.indices.length; t += 3) lines.push(`f ${g.indices[t] + 1} ${g.indices[t + 1] + 1} ${g.indices[t + 2] + 1}`);
  return new TextEncoder().encode(lines.join('\n') + '\n');
}

// The obstacle the page describes, {kind, angle, gap, offset} or {kind: 'mesh', bytes, name, offset},
// as a loaded mesh (the caller deletes it), or null for none.
function obstacleMesh(fw, obstacle) {
  if (!obstacle || obstacle.kind === 'none') return null;
  if (obstacle.kind === 'mesh') {
    if (!obstacle.bytes) throw new Error('load an obstacle mesh first');
    const loaded = fw.loadMesh(new Uint8Array(obstacle.bytes), obstacle.name || 'obstacle');
    try {
      return fw.loadMesh(translatedObj(loaded, obstacle.offset || [0, 0, 0]), 'obstacle.obj');
    } finally {
      loaded.delete();
    }
  }
  const bytes = obstacleObj(current, obstacle);
  return bytes ? fw.loadMesh(bytes, 'obstacle.obj') : null;
}

function obstacleGeometry(mesh) {
  const g = mesh.geometry();
  return { value: { positions: g.positions, indices: g.indices }, transfer: [g.positions.buffer, g.indices.buffer] };
}

// The surface to show: the grown wood, with the cracks displaced into it when cracking is on.
function refreshGrowthSurface(checked = false) {
  growthSurface?.delete();
  growthSurface = null;
  growthSurface = crackGeometry ? growth.crackedSurface({ ...crackGeometry, checkIntersections: checked }) : growth.surface();
}

// Records the current surface as an animation frame (a GLB) when recording.
function recordFrame(stats) {
  if (!animation.every || animation.full) return;
  if (animation.bytes > kMaxAnimationBytes) {
    animation.full = true;
    return;
  }
  const step = stats.step ?? 0;
  if (crackGeometry) refreshGrowthSurface(true);  // exported frames are free of self-intersections
  const glb = growthSurface.export('frame.glb');
  const mag = growth.magnification();
  let sum = 0, max = 0;
  for (const x of mag) { sum += x; max = Math.max(max, x); }
  animation.frames.push({ step, name: `step_${String(step).padStart(5, '0')}.glb`, glb,
    vertices: growthSurface.vertexCount, triangles: growthSurface.triangleCount,
    magnification: mag.length ? { mean: sum / mag.length, max } : null });
  animation.bytes += glb.length;
}

function growthMessage(stats) {
  const msg = geometryMessage(growthSurface, currentName + ' (grown)');
  msg.value.stats = stats;
  const mag = growth.magnification();
  if (mag.length) {
    msg.value.magnification = mag;
    msg.transfer.push(mag.buffer);
  }
  msg.value.animation = { frames: animation.frames.length, every: animation.every, full: animation.full };
  if (crackGeometry) {
    const lines = growth.crackLines();
    const depth = growth.crackDepth();
    msg.value.cracks = { lines, depth, stats: growth.crackStats() };
    msg.transfer.push(lines.buffer, depth.buffer);
  }
  return msg;
}

// Crack options from the page: {enabled, options: {threshold, cpi, ...}, pattern, geometry: {width, depth}}.
function applyCracks(cracks, initial) {
  if (!cracks?.enabled) {
    if (growth.cracksEnabled()) growth.disableCracks();
    crackGeometry = null;
    return;
  }
  const first = !growth.cracksEnabled();
  // The pattern is added to the stress once: when cracking starts.
  growth.enableCracks({ ...cracks.options, pattern: first || initial ? (cracks.pattern || 'none') : 'none' });
  crackGeometry = { ...(cracks.geometry || {}) };
}

const ops = {
  async init() {
    const fw = await formwerkReady;
    return { value: { samples: fw.sampleNames(), threads: fw.threads } };
  },
  async load({ bytes, name, files }, progress) {
    const fw = await formwerkReady;
    progress('reading ' + name);
    const mesh = fw.loadMesh(new Uint8Array(bytes), name, files ? { files } : {});
    try {
      progress('preparing geometry');
      const msg = geometryMessage(mesh, name);
      replaceCurrent(mesh, name);
      return msg;
    } catch (e) {
      mesh.delete();
      throw e;
    }
  },
  async sample({ name }, progress) {
    const fw = await formwerkReady;
    progress('generating sample ' + name);
    const mesh = fw.sample(name);
    const msg = geometryMessage(mesh, name);
    replaceCurrent(mesh, name);
    return msg;
  },
  async export({ fileName }) {
    if (!current) throw new Error('there is no model to export');
    const bytes = current.export(fileName);
    return { value: { bytes, fileName }, transfer: [bytes.buffer] };
  },
  // Levels: one per epsilon, or a single one within a triangle budget.
  async lod({ levels, budget, occlusion, atlasTexels }, progress) {
    const fw = await formwerkReady;
    if (!current) throw new Error('there is no model to simplify');
    const specs = budget > 0 ? [{ budget }] : levels.map((epsilon) => ({ epsilon }));
    if (!specs.length) throw new Error('give at least one epsilon or a triangle budget');
    const built = [];
    try {
      for (const [i, spec] of specs.entries()) {
        progress(`building level ${i + 1} of ${specs.length}`, i / specs.length);
        built.push(fw.buildLod(current, { ...spec, occlusion, atlasTexels }));
      }
    } catch (e) {
      for (const b of built) b.mesh.delete();
      throw e;
    }
    clearLevels();
    lodLevels = built.map((b) => b.mesh);
    const out = [], transfer = [];
    for (const [i, b] of built.entries()) {
      const msg = geometryMessage(b.mesh, `lod${i + 1}`);
      out.push({ stats: b.stats, ...msg.value });
      transfer.push(...msg.transfer);
    }
    return { value: out, transfer };
  },
  async lodEvaluate({ views, resolution, mode }, progress) {
    const fw = await formwerkReady;
    if (!lodLevels.length) throw new Error('build the levels first');
    const out = [];
    for (const [i, level] of lodLevels.entries()) {
      progress(`evaluating level ${i + 1} of ${lodLevels.length}`, i / lodLevels.length);
      out.push(fw.evaluateLod(current, level, { views, resolution, mode }));
    }
    return { value: out };
  },
  async lodOverlay({ level, towardEye, resolution }) {
    const fw = await formwerkReady;
    if (!lodLevels[level]) throw new Error('build the levels first');
    const rgba = fw.lodOverlay(current, lodLevels[level], towardEye, resolution, 'alpha');
    return { value: { rgba, resolution }, transfer: [rgba.buffer] };
  },
  async lodChain() {
    const fw = await formwerkReady;
    if (!lodLevels.length) throw new Error('build the levels first');
    const coverage = lodLevels.map((_, i) => 0.4 / 3 ** i);
    const bytes = fw.lodChainGLB(lodLevels, coverage);
    return { value: { bytes }, transfer: [bytes.buffer] };
  },
  async gestalt({ visibility, direction, view }, progress) {
    const fw = await formwerkReady;
    if (!current) throw new Error('there is no model to group');
    progress('finding Gestalt groups in ' + currentName);
    clearSession();
    session = fw.gestaltSession(current, { visibility, direction, view });
    const g = session.grouping(true);
    const triangleGroups = Int32Array.from(g.triangle_groups);
    delete g.triangle_groups;
    return { value: { ...g, triangleGroups }, transfer: [triangleGroups.buffer] };
  },
  // The cut and join tools: edit the grouping (kept for later sketches) and return it anew.
  async editGroups({ kind, sketch }) {
    if (!session) throw new Error('find the groups first');
    const changed = kind === 'cut' ? session.cut(sketch) : session.join(sketch);
    if (kind === 'cut' && !changed) throw new Error('the cut passes through no group');
    const g = session.grouping(true);
    const triangleGroups = Int32Array.from(g.triangle_groups);
    delete g.triangle_groups;
    return { value: { ...g, triangleGroups, changed }, transfer: [triangleGroups.buffer] };
  },
  // Sketch interpretation: the alternatives (gallery), best first, each as display geometry.
  async sketch({ sketch, options }, progress) {
    if (!session) throw new Error('find the groups first');
    progress('interpreting the sketch');
    const { report, meshes } = session.abstractSketch(sketch, options || {});
    clearGallery();
    gallery = meshes;
    sourceSession = session;
    const alternatives = [], transfer = [];
    for (const [i, m] of meshes.entries()) {
      const msg = geometryMessage(m, `${currentName} (alternative ${i + 1})`);
      alternatives.push(msg.value);
      transfer.push(...msg.transfer);
    }
    return { value: { report, alternatives }, transfer };
  },
  // Makes alternative `index` of the last sketch the current model. Choosing another alternative
  // of the same gallery replaces the first choice instead of stacking up.
  async applyAlternative({ index }) {
    const m = gallery[index];
    if (!m) throw new Error('there is no such alternative; sketch again');
    if (m === current) return editMessage({});
    if (!gallery.includes(current)) {
      undoStack.push(current);
      for (const r of redoStack) if (!gallery.includes(r)) r.delete();
      redoStack.length = 0;
    }
    editCurrent(m);
    return editMessage({});
  },
  // Automatic abstraction of what a lasso encloses; the result becomes the current model.
  async autoAbstract({ lasso, degree }, progress) {
    if (!session) throw new Error('find the groups first');
    progress('abstracting automatically');
    const { report, mesh } = session.autoAbstract({ lasso, degree });
    if (!report.steps.length) {
      mesh.delete();
      throw new Error('nothing inside the lasso could be abstracted');
    }
    clearGallery();
    undoStack.push(current);
    for (const r of redoStack) r.delete();
    redoStack.length = 0;
    editCurrent(mesh);
    return editMessage({ report });
  },
  // The chosen alternative of the last sketch, repeated on every copy of its group: replaces the
  // choice (one undo step for both).
  async transfer() {
    const index = gallery.indexOf(current);
    if (!sourceSession || index < 0) throw new Error('choose an abstraction from the gallery first');
    const { report, mesh } = sourceSession.transfer(index);
    if (!report.copies) {
      mesh.delete();
      throw new Error('no copies of that group were found');
    }
    gallery.push(mesh);  // owned like an alternative, so undo and later sketches treat it alike
    editCurrent(mesh);
    return editMessage({ report });
  },
  // Stylization: the segments' analyses (suggestions, fits) and each triangle's segment.
  async stylizeAnalyze({ lobes = 0, sdfClusters = 0 } = {}, progress) {
    const fw = await formwerkReady;
    if (!current) throw new Error('there is no model to stylize');
    progress('analysing the segments of ' + currentName);
    clearStyles();
    styleSession = fw.stylizeSession(current, { lobes, sdfClusters });
    const segments = styleSession.analysis();
    const triangleSegments = styleSession.triangleSegments();
    return { value: { segments, triangleSegments }, transfer: [triangleSegments.buffer] };
  },
  // The analysed model with these styles ([] = none) becomes the current model. The first styles
  // push the model on the undo stack; changing them replaces the styled model instead.
  async stylizeApply({ styles }, progress) {
    if (!styleSession) throw new Error('analyse the segments first');
    progress(`stylizing ${styles.length} segment${styles.length === 1 ? '' : 's'}`);
    const mesh = styleSession.apply(styles);
    if (styled && current === styled) {
      const old = current;
      editCurrent(mesh, { keepStyles: true });
      if (!owned(old)) old.delete();
    } else {
      undoStack.push(current);
      for (const r of redoStack) r.delete();
      redoStack.length = 0;
      editCurrent(mesh, { keepStyles: true });
    }
    styled = mesh;
    return editMessage({});
  },
  // Several segments as one (a user's selection): the new analyses and each triangle's segment.
  async stylizeMerge({ ids }, progress) {
    if (!styleSession) throw new Error('analyse the segments first');
    progress(`merging ${ids.length} segments`);
    const merged = styleSession.merge(ids);
    const segments = styleSession.analysis();
    const triangleSegments = styleSession.triangleSegments();
    return { value: { segments, merged, triangleSegments }, transfer: [triangleSegments.buffer] };
  },
  // The repetition a stroke on the analysed model marks (sharp edge paths, Sec. 4.4.2).
  async stylizeRepetition({ stroke }, progress) {
    if (!styleSession) throw new Error('analyse the segments first');
    progress('finding the repetition of the stroked edge');
    return { value: styleSession.repetition(stroke) };
  },
  // The styled model as one watertight union for 3D printing: an STL and its printability report.
  async stylizePrint({ styles, fileName, printSize, resolution }, progress) {
    if (!styleSession) throw new Error('analyse the segments first');
    progress('uniting the parts for printing');
    const { mesh, report } = styleSession.printable(styles, { printSize, resolution });
    try {
      const bytes = mesh.export(fileName);
      return { value: { bytes, fileName, report }, transfer: [bytes.buffer] };
    } finally {
      mesh.delete();
    }
  },
  // Cambial growth of the current model (thesis chapter 6.3-6.4) against an optional obstacle.
  // The obstacle as it will be embedded, for the preview the user drags before Start.
  async growthObstaclePreview({ obstacle }) {
    const fw = await formwerkReady;
    if (!current) throw new Error('there is no model');
    const m = obstacleMesh(fw, obstacle);
    if (!m) return { value: null };
    try {
      return obstacleGeometry(m);
    } finally {
      m.delete();
    }
  },
  async growthStart({ options, obstacle, animationEvery = 0, cracks = null }, progress) {
    const fw = await formwerkReady;
    if (!current) throw new Error('there is no model to grow');
    if (!(Number.isInteger(animationEvery) && animationEvery >= 0 && animationEvery <= 100000))
      throw new Error('the animation frame interval must be a whole number of steps >= 0');
    progress('building the deformable simplicial complex');
    clearGrowth();
    const obstacles = [];
    const om = obstacleMesh(fw, obstacle);
    if (om) obstacles.push(om);
    try {
      growth = fw.growthSession(current, obstacles, options);
    } finally {
      for (const o of obstacles) o.delete();
    }
    applyCracks(cracks, true);
    refreshGrowthSurface();
    const stats = growth.stats();
    animation.every = animationEvery;
    recordFrame(stats);
    const msg = growthMessage(stats);
    if (om) {
      const embedded = growth.obstacles();
      try {
        const g = embedded.geometry();
        msg.value.obstacle = { positions: g.positions, indices: g.indices };
        msg.transfer.push(g.positions.buffer, g.indices.buffer);
      } finally {
        embedded.delete();
      }
    }
    return msg;
  },
  async growthStep({ count = 1 }, progress) {
    if (!growth) throw new Error('start the growth first');
    progress(`growing ${count} step${count === 1 ? '' : 's'}`);
    if (!(Number.isInteger(count) && count >= 1 && count <= 10000)) throw new Error('steps must be a whole number in [1, 10000]');
    // Step to each animation frame in turn, so that frames fall exactly every N steps.
    let stats = null, left = count;
    while (left > 0) {
      const n = animation.every ? Math.min(left, animation.every - (animation.step % animation.every)) : left;
      stats = growth.step(n);
      animation.step = stats.step;
      left -= n;
      if (animation.every && stats.step % animation.every === 0) recordFrame(stats);
    }
    refreshGrowthSurface();
    return growthMessage(stats);
  },
  // Cracking on or off and its parameters, during a growth (Sec. 6.5).
  async growthCracks({ cracks }) {
    if (!growth) throw new Error('start the growth first');
    applyCracks(cracks, false);
    refreshGrowthSurface();
    return growthMessage(growth.stats());
  },
  // A stress stroke painted on the surface (Fig. 6.12), then `iterations` crack iterations without growth.
  async growthCrackStroke({ stroke, iterations = 20 }) {
    if (!growth) throw new Error('start the growth first');
    if (!crackGeometry) throw new Error('turn bark cracking on first');
    if (stroke) growth.crackStrokes([stroke]);  // {points, radius, stress}
    const st = growth.crack(iterations);
    refreshGrowthSurface();
    return growthMessage({ ...growth.stats(), ...st });
  },
  // The recorded frames as a zip: one GLB per frame and animation.json (steps, counts, magnification).
  async growthExportAnimation({ fileName }) {
    const fw = await formwerkReady;
    if (!animation.frames.length) throw new Error('no animation frames were recorded (set "Animation frame every" before Start)');
    const manifest = {
      every: animation.every, truncated: animation.full,
      frames: animation.frames.map((f) => ({ step: f.step, file: f.name, vertices: f.vertices, triangles: f.triangles,
        ...(f.magnification ? { texture_magnification_mean: f.magnification.mean, texture_magnification_max: f.magnification.max } : {}) })),
    };
    const bytes = fw.zip([{ name: 'animation.json', data: new TextEncoder().encode(JSON.stringify(manifest, null, 2)) },
      ...animation.frames.map((f) => ({ name: f.name, data: f.glb }))]);
    return { value: { bytes, fileName, frames: animation.frames.length }, transfer: [bytes.buffer] };
  },
  async growthPaint({ brush }) {
    if (!growth) throw new Error('start the growth first');
    growth.paint(brush);
    const vectors = growth.fieldVectors();
    return { value: { vectors }, transfer: [vectors.buffer] };
  },
  async growthClearField() {
    if (!growth) throw new Error('start the growth first');
    growth.clearField();
    const vectors = growth.fieldVectors();
    return { value: { vectors }, transfer: [vectors.buffer] };
  },
  async growthVectors() {
    if (!growth) throw new Error('start the growth first');
    const vectors = growth.fieldVectors();
    return { value: { vectors }, transfer: [vectors.buffer] };
  },
  async growthExport({ fileName }) {
    if (!growthSurface) throw new Error('nothing has grown yet');
    if (crackGeometry) refreshGrowthSurface(true);  // the displaced surface, free of self-intersections
    const bytes = growthSurface.export(fileName);
    return { value: { bytes, fileName }, transfer: [bytes.buffer] };
  },
  async growthCheck() {
    if (!growth) throw new Error('start the growth first');
    return { value: growth.check() };
  },
  async undo() {
    if (!undoStack.length) throw new Error('nothing to undo');
    redoStack.push(current);
    editCurrent(undoStack.pop());
    return editMessage({});
  },
  async redo() {
    if (!redoStack.length) throw new Error('nothing to redo');
    undoStack.push(current);
    editCurrent(redoStack.pop());
    return editMessage({});
  },
  async tetrahedralize({ quality, maxVolume }, progress) {
    const fw = await formwerkReady;
    if (!current) throw new Error('there is no model to tetrahedralise');
    progress('tetrahedralising ' + currentName);
    const { stats, boundary } = fw.tetrahedralize(current, { quality, maxVolume });
    boundary.delete();
    return { value: stats };
  },
};

self.onmessage = async (event) => {
  const { id, op, args } = event.data;
  const progress = (stage, value) => self.postMessage({ id, type: 'progress', stage, value });
  try {
    const handler = ops[op];
    if (!handler) throw new Error('unknown operation ' + op);
    const { value, transfer } = await handler(args || {}, progress);
    self.postMessage({ id, type: 'result', value }, transfer || []);
  } catch (e) {
    self.postMessage({ id, type: 'error', message: e && e.message ? e.message : String(e) });
  }
};
