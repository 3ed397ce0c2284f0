// Declarations of the LoD module's part of the JS API (thesis chapter 3).
import type { FormwerkMesh } from './mesh.js';

export interface LodOptions {
  // <options lod> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** A single level with this epsilon: faces within it of a billboard are valid; in (0, 1) unit-cube units; default 0.01. */
  epsilon?: number;
  /** A single level within this many triangles, a quad counting 2 (0 = no budget); a whole number in [0, 1000000000] triangles; default 0. */
  budget?: number;
  /** Quality threshold a sub-graph needs to become billboards (Eq. 3.4); in (0, 1]; default 0.7. */
  threshold?: number;
  /** False: quality by coverage alone (no metaball occlusion weighting); default true. */
  occlusion?: boolean;
  /** The kept wood is simplified within F x epsilon (0 = as it is); in [0, 1]; default 0.5. */
  woodError?: number;
  /** Metaball influence radius (at least twice the median leaf size is used); in (0, 1) unit-cube units; default 0.01. */
  influenceRadius?: number;
  /** Billboard texture budget per level; a whole number in [1024, 67108864] texels; default 1048576. */
  atlasTexels?: number;
  // </options>
}

export interface LodStats {
  triangles: number;
  triangle_rule: string;
  billboards: number;
  subgraphs_by_generator: { basic_cross: number; plane_fit: number; plane_fit_strip: number };
  wood_triangles: number;
  polygonal_leaf_triangles: number;
  atlas: { width: number; height: number };
  epsilon: number;
  quality_threshold: number;
  mean_quality: number;
  seconds: number;
}

export interface Distribution { mean: number; min: number; q1: number; median: number; q3: number; max: number }

export interface LodEvaluation {
  views: number;
  f1: Distribution;
  precision: Distribution;
  recall: Distribution;
  coverage_error: Distribution;
  per_view: { direction: [number, number, number]; precision: number; recall: number; f1: number; coverage_error: number }[];
}

export interface LodEvaluationOptions {
  // <options lodEvaluate> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** Leaves alpha-tested, or every polygon opaque; one of alpha, poly; default 'alpha'. */
  mode?: 'alpha' | 'poly';
  /** Pixels per image side; a whole number in [8, 4096] pixels; default 256. */
  resolution?: number;
  /** Evaluate the first N of the Poisson-disk view directions (min. distance 0.1 rad, about 800 on the sphere; 0 = all); a whole number in [0, 1000000]; default 40. */
  views?: number;
  /** Views from the upper hemisphere only; default false. */
  hemisphere?: boolean;
  /** Pixels per side for the coverage error; a whole number in [8, 4096] pixels; default 64. */
  coverageResolution?: number;
  // </options>
}

/** Formwerk's methods of this module (formwerk.d.ts merges them into Formwerk). */
export interface LodMethods {
  /** The MSFT_screencoverage hints of a chain of `levels` (1 to 8) levels, finest first: 0.4 / 3^i. */
  lodScreenCoverage(levels: number): number[];
  /** Throws Error for a model without foliage or absurd options. The returned mesh must be deleted. */
  buildLod(tree: FormwerkMesh, options?: LodOptions): { stats: LodStats; mesh: FormwerkMesh };
  evaluateLod(reference: FormwerkMesh, simplified: FormwerkMesh, options?: LodEvaluationOptions): LodEvaluation;
  /** RGBA8 resolution x resolution: light grey true positives, grey false negatives, black false positives. */
  lodOverlay(reference: FormwerkMesh, simplified: FormwerkMesh, towardEye: [number, number, number],
             resolution?: number, mode?: 'alpha' | 'poly'): Uint8Array;
  /** Screen-coverage hints: one per level, finest first, decreasing in [0, 1]. */
  lodChainGLB(levels: FormwerkMesh[], screenCoverage: number[]): Uint8Array;
}
