// Declarations of the LoD module's part of the JS API (thesis chapter 3).
import type { FormwerkMesh } from './mesh.js';

export interface LodOptions {
  /** Validity distance epsilon, unit-cube units (default 0.01; thesis levels 0.01, 0.025, 0.035). */
  epsilon?: number;
  /** At most this many triangles, a quad counting 2 (default 0 = no budget). */
  budget?: number;
  /** Quality threshold in (0, 1] (default 0.7). */
  threshold?: number;
  /** Metaball occlusion weighting (default true). */
  occlusion?: boolean;
  /** The kept wood is simplified within this fraction of epsilon, in [0, 1] (default 0.5; 0 = as is). */
  woodError?: number;
  /** Metaball influence radius, unit-cube units in (0, 1) (default 0.01; at least twice the median
   * leaf size is used). */
  influenceRadius?: number;
  /** Billboard atlas texel budget (default 1048576). */
  atlasTexels?: number;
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
  /** 'alpha' (default): leaf textures alpha-tested; 'poly': every polygon opaque. */
  mode?: 'alpha' | 'poly';
  /** Pixels per side (default 256). */
  resolution?: number;
  /** Number of view directions (default 40). */
  views?: number;
  hemisphere?: boolean;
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
