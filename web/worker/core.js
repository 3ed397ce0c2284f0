// Worker operations on the model itself: start, load, samples, export, undo and redo, tetrahedra.
import { current, currentName, editCurrent, editMessage, formwerkReady, geometryMessage, redoStack, replaceCurrent, undoStack } from './model.js';



export const ops = {
  async init() {
    const fw = await formwerkReady;
    return { value: { samples: fw.sampleNames(), threads: fw.threads, schema: fw.optionsSchema() } };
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
