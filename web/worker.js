// Module worker that owns the Formwerk wasm module and the current model. All heavy work happens
// here; the page only renders. Messages:
//   page -> worker: {id, op, args}
//   worker -> page: {id, type: 'progress', stage, value?} | {id, type: 'result', value} |
//                   {id, type: 'error', message}
// A model that fails to load never replaces the current one.
import { createFormwerk } from '/build/wasm/formwerk.js';

const formwerkReady = createFormwerk();
let current = null; // FormwerkMesh
let currentName = '';

function geometryMessage(mesh, name) {
  const geometry = mesh.geometry();
  const info = mesh.info();
  const transfer = [geometry.positions.buffer, geometry.normals.buffer, geometry.indices.buffer,
    geometry.elementIds.buffer, geometry.materialIds.buffer];
  if (geometry.uvs) transfer.push(geometry.uvs.buffer);
  for (const t of geometry.textures) transfer.push(t.rgba.buffer);
  return { value: { name, info, geometry }, transfer };
}

function replaceCurrent(mesh, name) {
  if (current) current.delete();
  current = mesh;
  currentName = name;
}

const ops = {
  async init() {
    const fw = await formwerkReady;
    return { value: { samples: fw.sampleNames() } };
  },
  async load({ bytes, name }, progress) {
    const fw = await formwerkReady;
    progress('reading ' + name);
    const mesh = fw.loadMesh(new Uint8Array(bytes), name);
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
