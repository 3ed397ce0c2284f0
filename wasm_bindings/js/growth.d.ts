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
  speed?: number;
  subdivision?: number;
  c?: number;
  allometric?: boolean;
  ageStart?: number;
  ageStep?: number;
  eccentricity?: number;
  reverse?: boolean;
  curvature?: number;
  tangentialSmoothing?: number;
  edgeLength?: number;
  padding?: number;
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
  threshold?: number;
  cpi?: number;
  rpi?: number;
  tipStress?: number;
  snapAngle?: number;
  pattern?: 'none' | 'vertical' | 'horizontal' | 'mixed';
  patternStress?: number;
  patternSeed?: number;
  gain?: number;
  mapping?: 'normal' | 'strain' | 'tension';
  curvature?: number;
  iterations?: number;
}
export interface CrackGeometryOptions {
  width?: number;
  depth?: number;
  noise?: number;
  refineLevels?: number;
  seed?: number;
  checkIntersections?: boolean;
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
