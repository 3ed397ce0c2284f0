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
  /** Primitives per family; 0 = the analysis's proposal. Splines: strands; spirals: turns; space colonization: attractors; voronoi: seeds (up to 4096). */
  count?: number;
  /** Mesh units; > 0 overrides count (spirals: between turns; voronoi: cell size). */
  spacing?: number;
  /** Fraction of the segment's bounding-box diagonal (default 0.03); growth patterns: strand diameter. */
  thickness?: number;
  /** Radians about the main axis. */
  orientation?: number;
  seed?: number;
  /** Growth patterns: depth band of the seeds below the strands, fraction of the largest side (0.01). */
  band?: number;
  /** Space colonization, fractions of the diagonal: node length (0.015), attraction radius (0.2), kill distance (0.03). */
  growth_step?: number;
  influence_radius?: number;
  kill_distance?: number;
  /** Plane patterns: families aligned to stroked repetitions (a Repetition's axis as normal, origin, spacing), replacing the first families. */
  families?: { normal: [number, number, number]; origin: number; spacing: number }[];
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
  printable(styles: 'auto' | SegmentStyle[], options?: { printSize?: number; resolution?: number }): { mesh: FormwerkMesh; report: PrintReport };
  /** Throws Error for a stroke along no sharp edge, or one without regularly spaced copies. */
  repetition(stroke: [number, number, number][], options?: { sharpAngle?: number; minCopies?: number }): Repetition;
  delete(): void;
}

/** Formwerk's methods of this module (formwerk.d.ts merges them into Formwerk). */
export interface StylizeMethods {
  /**
   * Stylization of the mesh's segments (thesis chapter 4); delete() it when done. lobes: a tree
   * crown's leaves as this many wrapped lobe segments (0 = off); sdfClusters: automatic
   * segmentation, each element split into parts by shape diameter (0 = off, up to 16).
   */
  stylizeSession(mesh: FormwerkMesh, options?: { components?: boolean; lobes?: number; sdfClusters?: number; sdfSmoothing?: number; threshold?: number; seed?: number }): StylizeSession;
}
