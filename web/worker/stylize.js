// Worker operations of the Stylize tab: the segments' analyses, fill patterns, the printable union
// (thesis chapter 4).
import { current, currentName, editCurrent, editMessage, formwerkReady, owned, redoStack, undoStack, registerModule } from './model.js';

let styleSession = null; // StylizeSession of the model the styles apply to (it keeps its own copy)
let styled = null; // the model the last styles made (current while they are shown)

export function clearStyles() {
  styleSession?.delete();
  styleSession = null;
  styled = null;
}

registerModule({ reset(reason, { keepStyles } = {}) { if (reason === 'model' && !keepStyles) clearStyles(); } });

export const ops = {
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
};
