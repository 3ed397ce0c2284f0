// The stylization module's part of the JS API (thesis chapter 4). Installed on Formwerk by formwerk.js.
import { FormwerkMesh } from './mesh.js';
import { encode, OwnedHandle } from './common.js';

export class StylizeSession extends OwnedHandle {
  constructor(handle) {
    super(handle, 'stylize session');
  }
  /** Number of segments (the model's elements, else connected components). */
  segmentCount() { return this._handle().segmentCount(); }
  /**
   * Analyses (thesis Sec. 4.4) of the listed segments (all when none are given): primitive fits,
   * PCA, proposed counts and three ranked suggestions.
   */
  analysis(ids = []) { return JSON.parse(this._handle().analysis(encode(ids))).segments; }
  /**
   * A user's selection of segments as one segment (named "a+b+..."), in the place of the first;
   * the segments after the others move up. Returns the merged segment's id.
   * @param {number[]} ids
   */
  merge(ids) { return this._handle().merge(encode(ids)); }
  /** Per triangle of the model its segment (-1 for triangles without area). */
  triangleSegments() { return this._handle().triangleSegments().slice(); }
  /**
   * The model with the styled segments replaced by their fill patterns and the others kept; the
   * caller deletes the mesh. 'auto' styles every segment with its first suggestion.
   * @param {'auto' | {segment: number, pattern: string, count?: number, spacing?: number, thickness?: number, orientation?: number, seed?: number, band?: number, growth_step?: number, influence_radius?: number, kill_distance?: number, families?: {normal: number[], origin: number, spacing: number}[]}[]} styles
   */
  apply(styles) { return new FormwerkMesh(this._handle().apply(encode(styles))); }
  /**
   * The assembly for 3D printing: styled parts and unstyled segments as one watertight union,
   * with its printability report (closed, manifold, self-intersections, wall thickness in mm at
   * `printSize` mm for the longest side against the printer's `resolution` in mm).
   */
  printable(styles, options = {}) {
    const mesh = new FormwerkMesh(this._handle().printable(encode(styles), encode(options)));
    return { mesh, report: JSON.parse(this._handle().printReport()) };
  }
  /**
   * The repetition a stroke on the surface marks (thesis Sec. 4.4.2): the regularly spaced copies
   * of the sharp edge path it follows. Its axis, origin and spacing align a plane family
   * (a style's `families`).
   * @param {number[][]} stroke points [x, y, z] on the surface, in drawing order
   * @param {{sharpAngle?: number, minCopies?: number}} options
   */
  repetition(stroke, options = {}) { return JSON.parse(this._handle().repetition(encode(stroke), encode(options))); }
}

// Methods of Formwerk (this.module is the Embind module).
export const stylizeMethods = {
  /**
   * Stylization (thesis chapter 4) of a model's segments; delete() the session when done.
   * @param {{components?: boolean, threshold?: number, seed?: number}} [options]
   */
  stylizeSession(mesh, options = {}) {
    return new StylizeSession(this.module.stylizeSession(mesh._handle(), encode(options)));
  },
};
