// Declarations of the growth module's part of the JS API (thesis chapter 6).
import type { FormwerkMesh } from './mesh.js';

export interface GrowthStepStats {
  step: number;
  interface_vertices: number;
  interface_triangles: number;
  tets: number;
  min_tet_quality: number;
  min_interface_angle_deg: number;
  inverted_tets: number;
  volume: number;
  frozen_vertices: number;
  components: number;
  speed: number;
  ms: number;
  ms_total: number;
  age: number;
  [key: string]: number;
}
export interface GrowthOptions {
  // <options growth> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** Displacement per step at s(t) = 1 (Table 6.1); in [-1, 1] tenths of the diagonal per step; default 0.01. */
  speed?: number;
  /** Adaptive resolution: interface edges split above 6 SL and collapsed below 1.5 SL edge lengths; in [0.1, 2]; default 0.3. */
  subdivision?: number;
  /** Weibull species parameter of s(t) = c t^(c-1) exp(-t^c) (Eq. 6.2); in (0, 20]; default 2. */
  c?: number;
  /** False: s(t) = 1 instead of the allometric Weibull speed; default true. */
  allometric?: boolean;
  /** The age t at step 0; in [0, 1000000]; default 0.2. */
  ageStart?: number;
  /** The age added per step; in [0, 1]; default 0.005. */
  ageStep?: number;
  /** Reaction wood: speed x (1 + E n.y) (E < 0 softwood compression wood, E > 0 hardwood tension wood); in [-1, 1]; default 0. */
  eccentricity?: number;
  /** Reversed growth (negated speed plus a curvature term) to infer the inner rings of an adult trunk; default false. */
  reverse?: boolean;
  /** Reversed growth: share of the mean-curvature vector added per step; in [0, 1]; default 0.2. */
  curvature?: number;
  /** Share of the tangential umbrella vector added per step (keeps triangles well shaped); in [0, 1]; default 0.2. */
  tangentialSmoothing?: number;
  /** The edge length the subdivision is relative to (0 = the input's mean); a number >= 0 mesh units; default 0. */
  edgeLength?: number;
  /** Box margin, a fraction of the diagonal (0 = enough for 400 default steps); in [0, 10]; default 0. */
  padding?: number;
  // </options>
}
export declare class GrowthSession {
  step(count?: number): GrowthStepStats;
  surface(): FormwerkMesh;
  /** Texture magnification per vertex of the last surface() (1 = as on the input); empty without UVs. */
  magnification(): Float32Array;
  obstacles(): FormwerkMesh;
  paint(brush: { center: number[]; radius: number; magnitude?: number; direction?: number[] }): void;
  clearField(): void;
  fieldVectors(): Float32Array;
  stats(): { [key: string]: number };
  check(): { ok: boolean; message: string; inverted_tets: number };
  /** Throws Error for absurd options (negative threshold, tip stress outside [0, 1], ...). */
  enableCracks(options?: CrackOptions): void;
  disableCracks(): void;
  cracksEnabled(): boolean;
  /** Throws Error for a stroke with fewer than two points or before enableCracks(). */
  crackStrokes(strokes: { points: [number, number, number][]; radius?: number; stress?: number }[]): void;
  crack(count?: number): CrackStats;
  crackStats(): CrackStats;
  crackedSurface(options?: CrackGeometryOptions): FormwerkMesh;
  crackDepth(): Float32Array;
  crackLines(): Float32Array;
  delete(): void;
}
export interface CrackOptions {
  // <options cracks> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** Material toughness: the separation stress that cracks; in (0, 1000000]; default 0.2. */
  threshold?: number;
  /** Crack edges per iteration (CPI, Table 6.2); a whole number in [1, 100000]; default 10. */
  cpi?: number;
  /** Relaxation steps per iteration (RPI); a whole number in [0, 100]; default 1. */
  rpi?: number;
  /** Share of the stress added at new crack tips (alpha); in [0, 1]; default 0.4. */
  tipStress?: number;
  /** Edge snap angle ESA (radians, or e.g. 0.4pi on the CLI); in [0, 3.141592653589793] radians; default 1.2566370614359172. */
  snapAngle?: number;
  /** Initial stress pattern of the species; one of none, vertical, horizontal, mixed; default 'none'. */
  pattern?: 'none' | 'vertical' | 'horizontal' | 'mixed';
  /** Its magnitude (0 = 1.5 x the threshold); in [0, 1000000]; default 0. */
  patternStress?: number;
  /** Of the pattern's noise; a whole number in [0, 9007199254740991]; default 1. */
  patternSeed?: number;
  /** Growth: stress per unit of normal growth x curvature; in [0, 1000]; default 1. */
  gain?: number;
  /** Growth: how the motion becomes stress; one of normal, strain, tension; default 'normal'. */
  mapping?: 'normal' | 'strain' | 'tension';
  /** Curvature tensor x W added (growth: per step; crack: once); in [0, 1000]; default 0. */
  curvature?: number;
  /** Growth: crack iterations per growth step; a whole number in [0, 100]; default 1. */
  iterations?: number;
  // </options>
}
export interface CrackGeometryOptions {
  // <options crackGeometry> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** Widest opening of a crack (0 = 1.2 edge lengths); a number >= 0 mesh units; default 0. */
  width?: number;
  /** Depth over width of the displaced cracks; in [0, 10]; default 0.6. */
  depth?: number;
  /** Seeded variation of width and depth along a crack; in [0, 1]; default 0.35. */
  noise?: number;
  /** 1-to-4 refinements near the cracks; a whole number in [0, 3]; default 2. */
  refineLevels?: number;
  /** Of the width and depth noise; a whole number in [0, 9007199254740991]; default 1. */
  seed?: number;
  /** False: skip the self-intersection check (CGAL) that makes cracks shallower where they would cross; default true. */
  checkIntersections?: boolean;
  // </options>
}
export interface CrackStats {
  crack_edges: number;
  crack_components: number;
  crack_length: number;
  max_stress: number;
  new_crack_edges: number;
}

/** Formwerk's methods of this module (formwerk.d.ts merges them into Formwerk). */
export interface GrowthMethods {
  /** Cambial growth of a closed model around closed obstacles (thesis chapter 6); delete() it when done. */
  growthSession(model: FormwerkMesh, obstacles?: FormwerkMesh[], options?: GrowthOptions): GrowthSession;
}
