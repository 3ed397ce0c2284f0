// Declarations of the stylization module's part of the JS API (thesis chapter 4).
import type { FormwerkMesh } from './mesh.js';

export type FillPattern = 'parallel_planes' | 'crossed_planes' | 'orthogonal_planes' | 'tubes' | 'rings' | 'spheres' | 'spirals' |
  'random_splines' | 'space_colonization' | 'voronoi';

export interface PrimitiveFit {
  found: boolean;
  /** Share of the samples within the consensus threshold. */
  inliers: number;
  /** RMS distance of all samples to the primitive, fraction of the bounding-box diagonal. */
  rms: number;
  center?: number[]; apex?: number[]; axes?: number[][];
  half_extents?: number[]; radii?: number[]; half_angle?: number; base_height?: number;
}

export interface SegmentAnalysis {
  id: number;
  name: string;
  triangles: number;
  /** The segment was open and its solid is an alpha wrap. */
  wrapped: boolean;
  primitive: 'box' | 'ellipsoid' | 'cone' | 'none';
  fits: { box: PrimitiveFit; ellipsoid: PrimitiveFit; cone: PrimitiveFit };
  pca: { mean: number[]; axes: number[][]; eigenvalues: number[] };
  extent: number[];
  diagonal: number;
  counts: number[];
  /** Three ranked fill patterns, best first. */
  suggestions: FillPattern[];
}

export interface SegmentStyle {
  segment: number;
  pattern: FillPattern;
  // <options stylizePattern> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** Primitives per family or axis (0 = proposed; splines: strands, spirals: turns, space colonization: attractors, voronoi: seeds); a whole number in [0, 4096]; default 0. */
  count?: number;
  /** Distance between primitives (> 0 overrides count); a number >= 0 mesh units; default 0. */
  spacing?: number;
  /** Of the diagonal: slab thickness, tube radius, strand diameter; in (0, 1); default 0.03. */
  thickness?: number;
  /** Rotation about the main axis; in [-1000000, 1000000] radians; default 0. */
  orientation?: number;
  /** Of the random patterns; a whole number in [0, 9007199254740991]; default 1. */
  seed?: number;
  /** Growth seeds' depth band, of the largest side; in [0, 1); default 0.01. */
  band?: number;
  /** Space colonization: branch node length, of the diagonal; in (0, 1]; default 0.015. */
  growth_step?: number;
  /** Space colonization: attractors farther from every node do not pull, of the diagonal; in (0, 10]; default 0.2. */
  influence_radius?: number;
  /** Space colonization: attractors this close are reached, of the diagonal; in (0, 10]; default 0.03. */
  kill_distance?: number;
  // </options>
  /** Plane patterns: families aligned to stroked repetitions (a Repetition's axis as normal, origin, spacing), replacing the first families. */
  families?: { normal: [number, number, number]; origin: number; spacing: number }[];
}

/** Segmentation of a stylization session. */
export interface StylizeOptions {
  // <options stylize> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** One segment per connected component; default false. */
  components?: boolean;
  /** A tree crown's leaves as N lobes, each wrapped into a segment (0 = off); a whole number in [0, 64]; default 0. */
  lobes?: number;
  /** Automatic segmentation: each element split into parts of similar shape diameter (CGAL SDF, K levels, graph cut; 0 = off); a whole number in [0, 16]; default 0. */
  sdfClusters?: number;
  /** The SDF graph cut's smoothing: higher, fewer parts; in [0, 1]; default 0.26. */
  sdfSmoothing?: number;
  /** RANSAC consensus distance, a fraction of the diagonal; in (0, 1); default 0.01. */
  threshold?: number;
  /** Of the RANSAC fits and the lobes; a whole number in [0, 9007199254740991]; default 1. */
  seed?: number;
  // </options>
}

/** The printable union (Sec. 4.5). */
export interface PrintOptions {
  // <options stylizePrint> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** The model's longest side when printed; in (0, 1000000] mm; default 100. */
  printSize?: number;
  /** The thinnest wall the printer makes; in (0, 1000] mm; default 0.4. */
  resolution?: number;
  // </options>
}

/** Finding the repetition a stroke follows (Sec. 4.4.2). */
export interface RepetitionOptions {
  // <options stylizeFeatures> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** An edge is sharp when its faces' normals are further apart; in (0, 180) degrees; default 80. */
  sharpAngle?: number;
  /** The copies a repetition needs; a whole number in [2, 1000]; default 3. */
  minCopies?: number;
  // </options>
}

/** A repetition of the sharp edge path a stroke follows (thesis Sec. 4.4.2). Mesh units. */
export interface Repetition {
  direction: [number, number, number];
  normal: [number, number, number];
  axis: [number, number, number];
  spacing: number;
  origin: number;
  positions: number[];
  count: number;
  /** The copies' sharp edges, [x0, y0, z0, x1, y1, z1] each. */
  edges: number[][];
}

export interface PrintReport {
  printable: boolean;
  closed: boolean;
  manifold: boolean;
  self_intersecting: boolean;
  triangles: number;
  /** Connected shells, voids included. */
  components: number;
  voids: number;
  volume: number;
  mm_per_unit: number;
  min_thickness_mm: number;
  thickness_p01_mm: number;
  thin_fraction: number;
}


export declare class StylizeSession {
  private constructor();
  segmentCount(): number;
  /** All segments when no ids are given. Throws Error for an id out of range or a flat segment. */
  analysis(ids?: number[]): SegmentAnalysis[];
  triangleSegments(): Int32Array;
  /** Merges the segments into one (in the place of the first; later ids move up) and returns its id. Throws Error for fewer than two distinct ids or one out of range. */
  merge(ids: number[]): number;
  /** Throws Error for a segment styled twice, absurd options or a segment too thin for the pattern. The mesh must be deleted. */
  apply(styles: 'auto' | SegmentStyle[]): FormwerkMesh;
  /** Throws Error for parts that cannot be united (open, self-intersecting). The mesh must be deleted. */
  printable(styles: 'auto' | SegmentStyle[], options?: PrintOptions): { mesh: FormwerkMesh; report: PrintReport };
  /** Throws Error for a stroke along no sharp edge, or one without regularly spaced copies. */
  repetition(stroke: [number, number, number][], options?: RepetitionOptions): Repetition;
  delete(): void;
}

/** Formwerk's methods of this module (formwerk.d.ts merges them into Formwerk). */
export interface StylizeMethods {
  /**
   * Stylization of the mesh's segments (thesis chapter 4); delete() it when done. lobes: a tree
   * crown's leaves as this many wrapped lobe segments (0 = off); sdfClusters: automatic
   * segmentation, each element split into parts by shape diameter (0 = off, up to 16).
   */
  stylizeSession(mesh: FormwerkMesh, options?: StylizeOptions): StylizeSession;
}
