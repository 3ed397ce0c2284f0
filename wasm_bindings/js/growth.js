// The growth module's part of the JS API (thesis chapter 6): the growth session with bark cracks.
// Installed on Formwerk by formwerk.js.
import { FormwerkMesh } from './mesh.js';
import { encode, OwnedHandle } from './common.js';

export class GrowthSession extends OwnedHandle {
  constructor(handle) {
    super(handle, 'growth session');
  }
  /** Runs `count` growth steps (thesis Sec. 6.3-6.4); returns the last step's stats. */
  step(count = 1) { return JSON.parse(this._handle().step(count)); }
  /** The current wood surface (normals, UVs if the model had them); the caller deletes it. */
  surface() { return new FormwerkMesh(this._handle().surface()); }
  /**
   * Texture magnification per vertex of the last surface() (Sec. 6.4.6): how much larger a texture
   * cell appears than on the input (1 = as on the input); empty when the model has no UVs. A bark
   * texture samples mip level log2(magnification) to keep its cell size constant.
   */
  magnification() { return this._handle().magnification().slice(); }
  /** The embedded obstacles' surfaces as one mesh; the caller deletes it. */
  obstacles() { return new FormwerkMesh(this._handle().obstacles()); }
  /**
   * Paints the growth field with a Gaussian brush (Sec. 6.4.4).
   * @param {{center: number[], radius: number, magnitude?: number, direction?: number[]}} brush
   */
  paint(brush) { this._handle().paint(encode(brush)); }
  clearField() { this._handle().clearField(); }
  /** Per surface vertex: position and growth vector (6 floats), for drawing the field. */
  fieldVectors() { return this._handle().fieldVectors().slice(); }
  /** Counts, minimum tet quality, volume, components of the complex now. */
  stats() { return JSON.parse(this._handle().stats()); }
  /** The full invariant check (orientation, adjacency, closed manifold interface). */
  check() { return JSON.parse(this._handle().check()); }
  /**
   * Bark cracking coupled to the growth (thesis Sec. 6.5); again to change its options (the pattern is
   * added to the stress each time).
   * @param {{threshold?: number, cpi?: number, rpi?: number, tipStress?: number, snapAngle?: number,
   *   pattern?: 'none'|'vertical'|'horizontal'|'mixed', patternStress?: number, patternSeed?: number,
   *   gain?: number, mapping?: 'normal'|'strain'|'tension', curvature?: number, iterations?: number}} [options]
   */
  enableCracks(options = {}) { this._handle().enableCracks(encode(options)); }
  /** Drops the crack model: its cracks and stress. */
  disableCracks() { this._handle().disableCracks(); }
  cracksEnabled() { return this._handle().cracksEnabled(); }
  /** Stress strokes painted on the surface: the cracks follow them (Fig. 6.12). */
  crackStrokes(strokes) { this._handle().crackStrokes(encode(strokes)); }
  /** Crack iterations without growth; returns {crack_edges, crack_components, crack_length, max_stress, new_crack_edges}. */
  crack(count = 1) { return JSON.parse(this._handle().crack(count)); }
  /** The crack model's stats now, without iterating. */
  crackStats() { return JSON.parse(this._handle().crackStats()); }
  /** The surface with the cracks displaced into it; magnification() and crackDepth() then refer to it. */
  crackedSurface(options = {}) { return new FormwerkMesh(this._handle().crackedSurface(encode(options))); }
  /** Displacement depth per vertex of the last crackedSurface() (0 away from cracks). */
  crackDepth() { return this._handle().crackDepth().slice(); }
  /** The cracks as line segments (6 floats each) on the undisplaced surface. */
  crackLines() { return this._handle().crackLines().slice(); }
}

// Methods of Formwerk (this.module is the Embind module).
export const growthMethods = {
  /**
   * Cambial growth on a deformable simplicial complex (thesis chapter 6.3-6.4); delete() when done.
   * @param {FormwerkMesh} model closed, manifold
   * @param {FormwerkMesh[]} obstacles closed meshes outside the model
   * @param {{speed?: number, subdivision?: number, c?: number, allometric?: boolean, ageStart?: number, ageStep?: number, eccentricity?: number, reverse?: boolean, curvature?: number, tangentialSmoothing?: number, edgeLength?: number, padding?: number}} [options]
   */
  growthSession(model, obstacles = [], options = {}) {
    return new GrowthSession(this.module.growthSession(model._handle(), obstacles.map((o) => o._handle()), encode(options)));
  },
};
