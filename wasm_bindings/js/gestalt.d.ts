// Declarations of the Gestalt module's part of the JS API (thesis chapter 5).
import type { FormwerkMesh } from './mesh.js';

export interface GroupingOptions {
  /** Proximity-graph neighbours per element (default 6, 1..64). */
  neighbours?: number;
  /** Threshold variations tried (default 3, 1..20). */
  restarts?: number;
  /** Shape-distance threshold ts of similarity groups (default 0.06, in (0, 1]). */
  similarity?: number;
  /** Weight data and label costs by element visibility and group dominance (default true). */
  visibility?: boolean;
  /** View directions for visibility (default 48). */
  views?: number;
  /** Also return each triangle's group index (`triangle_groups`). */
  triangleGroups?: boolean;
  /** Favour groups along this direction (Fig. 5.22). */
  direction?: [number, number, number];
  /** View-dependent visibility from this camera (Sec. 5.7.3): matrices, or eye/target/fov (with aspect). */
  view?: { view: number[]; projection: number[] } | { eye: number[]; target: number[]; up?: number[]; fov?: number; height_world?: number; aspect?: number };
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
  /** Column-major 4x4 matrices (three.js matrixWorldInverse / projectionMatrix), or eye/target/up/fov. */
  camera: { view: number[]; projection: number[] } | { eye: number[]; target: number[]; up?: number[]; fov?: number; height_world?: number; near?: number; far?: number };
  strokes: SketchStroke[];
}

export interface SketchOptions {
  /** Alternatives at most (4). */
  gallery?: number;
  embrace?: 'box' | 'hull' | 'alpha';
  /** Base shape: depth the bas-relief keeps (0.3). */
  relief?: number;
  /** Summarization: smallest gap between exemplars, mesh units (0). */
  minFeature?: number;
  /** wc of Eq. 5.13 (0.2). */
  intentWeight?: number;
}

export interface AutoAbstractionOptions {
  /** Stop once at most this many elements remain (>= 1). */
  targetElements?: number;
  /** Or: remove this fraction (0..1) of the region's elements. */
  degree?: number;
  /** A sketch whose points outline the area to abstract (elements whose centroid is inside). */
  lasso?: Sketch;
  /** A visible row keeps this fraction of its elements (0.5), a hidden one half as many. */
  keep?: number;
  minFeature?: number;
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
