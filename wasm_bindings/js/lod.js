// The LoD module's part of the JS API (thesis chapter 3): billboard clouds, their evaluation, the
// MSFT_lod chain. Installed on Formwerk by formwerk.js.
import { FormwerkMesh } from './mesh.js';
import { encode } from './common.js';

// Methods of Formwerk (this.module is the Embind module).
export const lodMethods = {
  /** The MSFT_screencoverage hints of a chain of `levels` levels, finest first (0.4 / 3^i). */
  lodScreenCoverage(levels) { return JSON.parse(this.module.lodScreenCoverage(levels)); },
  /**
   * Adaptive billboard cloud of a tree (thesis chapter 3).
   * @param {FormwerkMesh} tree
   * @param {{epsilon?: number, budget?: number, threshold?: number, occlusion?: boolean, atlasTexels?: number}} [options]
   *   epsilon in unit-cube units (0.01); budget in triangles (0 = none); atlasTexels (1048576)
   */
  buildLod(tree, options = {}) {
    const r = this.module.buildLod(tree._handle(), encode(options));
    try {
      return { stats: JSON.parse(r.report()), mesh: new FormwerkMesh(r.takeMesh(0)) };
    } finally {
      r.delete();
    }
  },
  /**
   * Precision/recall/F1 of `simplified` against `reference` over Poisson-disk view directions.
   * @param {{mode?: 'alpha'|'poly', resolution?: number, views?: number, hemisphere?: boolean}} [options]
   */
  evaluateLod(reference, simplified, options = {}) {
    return JSON.parse(this.module.evaluateLod(reference._handle(), simplified._handle(), encode(options)));
  },
  /**
   * Precision/recall picture of one orthographic view (thesis Fig. 3.3): RGBA8, light grey true
   * positives, grey false negatives, black false positives, transparent elsewhere.
   * @param {number[]} towardEye unit vector from the model's centre to the eye
   */
  lodOverlay(reference, simplified, towardEye, resolution = 256, mode = 'alpha') {
    if (mode !== 'alpha' && mode !== 'poly') throw new Error("mode must be 'alpha' or 'poly'");
    const [x, y, z] = towardEye;
    return this.module.lodOverlay(reference._handle(), simplified._handle(), x, y, z, resolution, mode === 'alpha').slice();
  },
  /** One GLB with the levels (finest first) under MSFT_lod, with screen-coverage hints. */
  lodChainGLB(levels, screenCoverage) {
    return this.module.lodChainGlb(levels.map((l) => l._handle()), encode(screenCoverage)).slice();
  },
};
