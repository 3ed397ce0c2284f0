// Declarations of the Gestalt module's part of the JS API (thesis chapter 5).
import type { FormwerkMesh } from './mesh.js';

/** A camera: column-major 4x4 matrices (three.js matrixWorldInverse / projectionMatrix), or eye/target/up/fov. */
export type Camera = { view: number[]; projection: number[] } | { eye: number[]; target: number[]; up?: number[]; fov?: number; height_world?: number; near?: number; far?: number; aspect?: number };

export interface GroupingOptions {
  // <options gestalt> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** Proximity graph neighbours per element; a whole number in [1, 64]; default 6. */
  neighbours?: number;
  /** Threshold variations tried; a whole number in [1, 20]; default 3. */
  restarts?: number;
  /** Shape-distance threshold ts of similar elements; in (0, 1]; default 0.06. */
  similarity?: number;
  /** False: no element visibility / group dominance weighting (Eq. 5.12); default true. */
  visibility?: boolean;
  /** Visibility: view directions on the sphere; a whole number in [1, 2000]; default 48. */
  views?: number;
  /** Favour groups along this direction (Fig. 5.22); 3 numbers. */
  direction?: [number, number, number];
  /** View-dependent visibility from this camera {eye, target, up, fov} or {view, projection}, optional aspect (Sec. 5.7.3). */
  view?: Camera;
  /** Also return each triangle's group index; default false. */
  triangleGroups?: boolean;
  // </options>
}

export type GroupType = 'proximity' | 'similarity' | 'regularity';

export interface Grouping {
  elements: { id: number; name: string; triangles: number }[];
  /** A grid (a regularity group of two row families) lists its `rows`, element ids in lattice order. */
  candidates: { id: number; type: GroupType; members: number[]; label_cost: number; dominance: number; rows?: number[][] }[];
  /** Every element in exactly one group; singletons are 'ungrouped'. A grid says its rows and longest row. */
  groups: { id: number; type: GroupType | 'ungrouped'; members: number[]; candidate?: number; grid?: { rows: number; columns: number } }[];
  energy: number;
  seconds: number;
  /** With `triangleGroups`: per triangle the index into `groups`, -1 for triangles of no element. */
  triangle_groups?: number[];
}

export interface SketchStroke {
  /** [x, y, t]: canvas pixels (y down) and seconds; without t a stroke starts 1 s after the previous. */
  points: ([number, number, number] | [number, number])[];
}

export interface Sketch {
  width: number;
  height: number;
  camera: Camera;
  strokes: SketchStroke[];
}

export interface SketchOptions {
  // <options gestaltSketch> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** Alternatives at most (the CLI writes them as OUT.alt2.glb ...); a whole number in [1, 64]; default 4. */
  gallery?: number;
  /** Weight wc of the stroke intent (Eq. 5.13); in [0, 1]; default 0.2. */
  intentWeight?: number;
  /** Embracing shape: a box along the group's axes, its convex hull or alpha shape; one of box, hull, alpha; default 'hull'. */
  embrace?: 'box' | 'hull' | 'alpha';
  /** Summarize: smallest gap between exemplars; a number >= 0 mesh units; default 0. */
  minFeature?: number;
  /** Base shape: the depth the bas-relief keeps; in (0, 1]; default 0.3. */
  relief?: number;
  // </options>
}

export interface AutoAbstractionOptions {
  // <options gestaltAuto> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** Abstract until at most N elements remain; a whole number in [1, 1000000000]. */
  targetElements?: number;
  /** Remove this fraction of the region's elements (instead of targetElements); in (0, 1). */
  degree?: number;
  /** A sketch outlining the elements that may be abstracted (all without one). */
  lasso?: Sketch;
  /** A visible row keeps F of its elements, a hidden one F/2; in (0, 1); default 0.5. */
  keep?: number;
  /** Embracing shape: a box along the group's axes, its convex hull or alpha shape; one of box, hull, alpha; default 'hull'. */
  embrace?: 'box' | 'hull' | 'alpha';
  /** Summarize: smallest gap between exemplars; a number >= 0 mesh units; default 0. */
  minFeature?: number;
  /** Base shape: the depth the bas-relief keeps; in (0, 1]; default 0.3. */
  relief?: number;
  // </options>
}

export interface AutoAbstractionReport {
  elements_before: number;
  elements_after: number;
  reached: boolean;
  region: number;
  steps: { operator: SketchOperator; type: GroupType; members: string[]; visibility: number; elements_after: number; seconds: number; exemplars?: number }[];
  seconds: number;
}

export type SketchOperator = 'embrace' | 'summarize' | 'base_shape';

export interface SketchReport {
  operator: SketchOperator;
  stroke_sets: { strokes: number[]; shape: 'line' | 'closed' | 'zigzag'; bounds: [number, number, number, number] }[];
  targets: { candidate: number; type: GroupType; members: number; precision: number; recall: number; f1: number; visible: number; score: number; exemplar_sets: number }[];
  gallery: { candidate: number; type: GroupType; operator: SketchOperator; score: number; members: number[]; elements: number; triangles: number;
             intent: 'reweighted' | 'label_cost_waived' | 'pinned'; exemplars?: number; exemplar_scale?: number }[];
  seconds: number;
}

export declare class GestaltSession {
  private constructor();
  grouping(triangleGroups?: boolean): Grouping;
  /** Throws Error for a malformed sketch or one that covers no visible group. The meshes must be deleted. */
  abstractSketch(sketch: Sketch, options?: SketchOptions): { report: SketchReport; meshes: FormwerkMesh[] };
  /** Splits the groups a stroke's line passes through; the split is kept. Returns the groups cut. */
  cut(stroke: Sketch): number;
  /** Joins the elements a lasso encloses into one group (kept); throws Error for fewer than 2. Returns their count. */
  join(lasso: Sketch): number;
  /** The last sketch's alternative repeated on every copy of its group; throws Error before a sketch. The mesh must be deleted. */
  transfer(index?: number): { report: { copies: number; elements: number }; mesh: FormwerkMesh };
  /** Throws Error for a target below 1 or a lasso that encloses nothing. The mesh must be deleted. */
  autoAbstract(options: AutoAbstractionOptions): { report: AutoAbstractionReport; mesh: FormwerkMesh };
  delete(): void;
}

/** Formwerk's methods of this module (formwerk.d.ts merges them into Formwerk). */
export interface GestaltMethods {
  /** Gestalt grouping of the mesh's elements (thesis chapter 5). Throws Error for an empty mesh or absurd options. */
  groupElements(mesh: FormwerkMesh, options?: GroupingOptions): Grouping;
  /** The grouping kept for sketches; delete() it when done. */
  gestaltSession(mesh: FormwerkMesh, options?: GroupingOptions): GestaltSession;
}
