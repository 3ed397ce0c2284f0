// Worker operations of the LoD tab: the billboard-cloud levels of the current model (thesis chapter 3).
import { current, formwerkReady, geometryMessage, registerModule } from './model.js';

let lodLevels = []; // FormwerkMesh per level of the current model, finest first

export function clearLevels() {
  for (const l of lodLevels) l.delete();
  lodLevels = [];
}

registerModule({ reset(reason) { if (reason === 'model') clearLevels(); } });

export const ops = {
  async lod({ levels, budget, occlusion, atlasTexels }, progress) {
    const fw = await formwerkReady;
    if (!current) throw new Error('there is no model to simplify');
    // The budget and the chain's levels are checked by the core's schemas before any level is built.
    fw.checkOptions('lod', { budget, occlusion, atlasTexels });
    if (!(budget > 0)) fw.checkOptions('lodChain', { levels });
    const specs = budget > 0 ? [{ budget }] : levels.map((epsilon) => ({ epsilon }));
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
    const coverage = fw.lodScreenCoverage(built.length);  // the chain's MSFT_screencoverage hints
    for (const [i, b] of built.entries()) {
      const msg = geometryMessage(b.mesh, `lod${i + 1}`);
      out.push({ stats: b.stats, screenCoverage: coverage[i], ...msg.value });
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
    const coverage = fw.lodScreenCoverage(lodLevels.length);
    const bytes = fw.lodChainGLB(lodLevels, coverage);
    return { value: { bytes }, transfer: [bytes.buffer] };
  },
};
