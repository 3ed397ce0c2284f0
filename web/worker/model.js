// The worker's model: the wasm module, the current mesh and its undo history, and the geometry
// messages the page renders. The module files (lod.js, gestalt.js, stylize.js, growth.js) register
// what they drop when the model changes; none of them is named here.
const modules = [];
// m: {reset(reason, options)}; reason 'model' (the current model is replaced or edited; options
// {keepStyles}) or 'history' (the old model and its history are about to be deleted).
export function registerModule(m) { modules.push(m); }
function resetModules(reason, options = {}) {
  for (const m of modules) m.reset(reason, options);
}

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
export const formwerkReady = loadFormwerk();
export let current = null; // FormwerkMesh
export let currentName = '';

export const undoStack = [], redoStack = []; // earlier / undone models (FormwerkMesh), newest last

export function owned(mesh) {
  return mesh === current || undoStack.includes(mesh) || redoStack.includes(mesh);
}

function clearHistory() {
  for (const m of [...undoStack, ...redoStack]) if (m !== current) m.delete();
  undoStack.length = 0;
  redoStack.length = 0;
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

export function geometryMessage(mesh, name) {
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
export function replaceCurrent(mesh, name) {
  resetModules('model');
  const old = current;
  current = null;
  resetModules('history');  // the gallery: its meshes the history no longer owns
  clearHistory();
  if (old) old.delete();
  current = mesh;
  currentName = name;
}

// The current model becomes `mesh` by an edit (an abstraction, undo, redo): no deletion, the caller
// keeps the old one in the history.
export function editCurrent(mesh, { keepStyles = false } = {}) {
  resetModules('model', { keepStyles });  // another edit, undo or redo: styles start again from an analysis
  current = mesh;
}

export function editMessage(extra) {
  const msg = geometryMessage(current, currentName);
  const glb = current.toGLB(); // the page keeps it: a cancelled (restarted) worker gets the edit back
  Object.assign(msg.value, extra);
  msg.value.glb = glb;
  msg.value.history = { undo: undoStack.length, redo: redoStack.length };
  msg.transfer.push(glb.buffer);
  return msg;
}
