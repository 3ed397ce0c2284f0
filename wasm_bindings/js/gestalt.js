// The Gestalt module's part of the JS API (thesis chapter 5): grouping and the session kept for
// sketches. Installed on Formwerk by formwerk.js.
import { FormwerkMesh } from './mesh.js';
import { encode, OwnedHandle } from './common.js';

/**
 * A Gestalt grouping kept for the interactions that follow it (sketches). Owns wasm memory: call
 * `delete()` when the model changes.
 */
export class GestaltSession extends OwnedHandle {
  constructor(handle) {
    super(handle, 'Gestalt session');
  }
  /** The grouping (as groupElements returns it); triangleGroups adds per-triangle group indices. */
  grouping(triangleGroups = false) { return JSON.parse(this._handle().json(!!triangleGroups)); }
  /**
   * Sketch-driven abstraction (thesis Sec. 5.5): strokes in canvas pixels with times in seconds,
   * the camera's view and projection matrices (column-major, as three.js's matrixWorldInverse and
   * projectionMatrix). Returns the report (operator, stroke sets, ranked targets, gallery) and one
   * mesh per alternative, best first; the caller deletes the meshes.
   * @param {{width: number, height: number, camera: object, strokes: {points: number[][]}[]}} sketch
   * @param {{gallery?: number, embrace?: 'box'|'hull'|'alpha', relief?: number, minFeature?: number, intentWeight?: number}} [options]
   */
  abstractSketch(sketch, options = {}) {
    const r = this._handle().abstractSketch(encode(sketch), encode(options));
    try {
      const report = JSON.parse(r.report());
      const meshes = [];
      for (let i = 0; i < r.count(); ++i) meshes.push(new FormwerkMesh(r.takeMesh(i)));
      return { report, meshes };
    } finally {
      r.delete();
    }
  }
  /**
   * The cut tool: splits every group the stroke's line passes through into its two sides and
   * keeps the split in later conjoinings. Returns the number of groups cut.
   * @param {{width: number, height: number, camera: object, strokes: {points: number[][]}[]}} stroke
   */
  cut(stroke) { return this._handle().cut(encode(stroke)); }
  /** The join tool: the elements a lasso encloses become one group (kept). Returns their count. */
  join(lasso) { return this._handle().join(encode(lasso)); }
  /**
   * Alternative `index` of the last abstractSketch repeated on every copy of its group (VF2
   * matching on the proximity graph). Returns {report: {copies, elements}, mesh}; delete the mesh.
   */
  transfer(index = 0) {
    const r = this._handle().transfer(index);
    try {
      return { report: JSON.parse(r.report()), mesh: new FormwerkMesh(r.takeMesh(0)) };
    } finally {
      r.delete();
    }
  }
  /**
   * Automatic abstraction (thesis Sec. 5.7.2) of the elements a lasso encloses (a sketch whose
   * points outline the area; all elements without one), until at most targetElements remain.
   * Returns the report (steps) and the abstracted mesh; the caller deletes the mesh.
   * @param {{targetElements?: number, degree?: number, lasso?: object, keep?: number, minFeature?: number}} options
   *   degree: remove this fraction of the region's elements instead of a target count
   */
  autoAbstract(options) {
    const r = this._handle().autoAbstract(encode(options));
    try {
      return { report: JSON.parse(r.report()), mesh: new FormwerkMesh(r.takeMesh(0)) };
    } finally {
      r.delete();
    }
  }
}

// Methods of Formwerk (this.module is the Embind module).
export const gestaltMethods = {
  /**
   * Gestalt grouping (thesis chapter 5) of the mesh's elements (its named elements, else connected
   * components): elements, candidate groups, the conjoined groups (every element in exactly one)
   * and the energy, as `formwerk gestalt` writes them.
   * With `triangleGroups: true` the result also holds `triangle_groups`: each triangle's group index.
   * @param {{neighbours?: number, restarts?: number, similarity?: number, visibility?: boolean, views?: number, triangleGroups?: boolean}} options
   */
  groupElements(mesh, options = {}) {
    return JSON.parse(this.module.groupElements(mesh._handle(), encode(options)));
  },
  /** The same grouping kept as a session for sketches (same options); delete it when done. */
  gestaltSession(mesh, options = {}) {
    return new GestaltSession(this.module.gestaltSession(mesh._handle(), encode(options)));
  },
};
