// Worker operations of the Gestalt and sketch tabs: the grouping session, sketches, the gallery and
// automatic abstraction (thesis chapter 5).
import { current, currentName, editCurrent, editMessage, formwerkReady, geometryMessage, owned, redoStack, undoStack, registerModule } from './model.js';

let session = null; // GestaltSession of the current model (after 'gestalt')
let sourceSession = null; // the session the current gallery came from (for transfer)
let gallery = []; // FormwerkMesh per alternative of the last sketch (one of them may be current)

export function clearGallery() {
  for (const m of gallery) if (!owned(m)) m.delete();
  gallery = [];
  if (sourceSession && sourceSession !== session) sourceSession.delete();
  sourceSession = null;
}
export function clearSession() {
  if (session !== sourceSession) session?.delete();
  session = null;
}

registerModule({
  reset(reason) {
    if (reason === 'model') clearSession();
    else clearGallery();
  },
});

export const ops = {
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
};
