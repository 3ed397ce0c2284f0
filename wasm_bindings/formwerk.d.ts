// Type declarations for the Formwerk JS API (formwerk.js). Hand-written; checked with
// `tsc --noEmit --strict` by the test suite.
import type { FormwerkMesh, FormwerkModuleOptions, LoadOptions, TetrahedralizeOptions, TetStats } from './js/mesh.js';
import type { LodMethods } from './js/lod.js';
import type { GestaltMethods } from './js/gestalt.js';
import type { StylizeMethods } from './js/stylize.js';
import type { GrowthMethods } from './js/growth.js';

// One declaration file per part of the API, as the JS files are split (js/*.d.ts).
export * from './js/mesh.js';
export * from './js/lod.js';
export * from './js/gestalt.js';
export * from './js/stylize.js';
export * from './js/growth.js';

export interface OptionSpec {
  key: string;
  /** The CLI flag, where the CLI offers it. */
  flag?: string;
  type: 'number' | 'integer' | 'boolean' | 'choice' | 'numbers' | 'text' | 'object';
  default?: number | boolean | string | number[];
  min?: number;
  max?: number;
  minOpen?: boolean;
  maxOpen?: boolean;
  minCount?: number;
  maxCount?: number;
  choices?: string[];
  unit?: string;
  help: string;
  /** What a value must be, as the error messages say it ("in (0, 1) unit-cube units"). */
  constraint: string;
}
export interface OptionSchema {
  name: string;
  options: OptionSpec[];
}

export declare class Formwerk {
  private constructor();
  /** Threads the parallel loops run on: 1 in build/wasm; in build/wasm-threads (pthreads: the page
   * must be cross-origin isolated) one per hardware thread, at most 16. Results do not depend on it. */
  readonly threads: number;
  /** Throws Error with a readable message for malformed or unsupported files. */
  loadMesh(data: Uint8Array | ArrayBuffer, fileName: string, options?: LoadOptions): FormwerkMesh;
  /**
   * Every option of the JS API as the core declares it, by schema name ("read", "tetrahedralize",
   * "lod", "lodChain", "lodEvaluate", "gestalt", "gestaltSketch", "gestaltAuto", "stylize",
   * "stylizePattern", "stylizePrint", "stylizeFeatures", "growth", "growthRun", "cracks",
   * "crackGeometry"). Calls refuse unknown keys, NaN, infinities and values out of range by name.
   */
  optionsSchema(): Record<string, OptionSchema>;
  /** Checks options against a schema (by name) without doing any work; throws the call's Error. */
  checkOptions(schemaName: string, options: object): void;
  sampleNames(): string[];
  sample(name: string): FormwerkMesh;
  /** Throws Error for open, non-manifold or self-intersecting meshes. */
  tetrahedralize(mesh: FormwerkMesh, options?: TetrahedralizeOptions): { stats: TetStats; boundary: FormwerkMesh };
  /** A zip archive of stored entries. Throws Error for empty, duplicate or unsafe names ('..', absolute). */
  zip(entries: { name: string; data: Uint8Array | ArrayBuffer }[]): Uint8Array;
}
// The modules' methods (js/*.d.ts), merged into the class.
export interface Formwerk extends LodMethods, GestaltMethods, StylizeMethods, GrowthMethods {}

export declare function createFormwerk(options?: FormwerkModuleOptions): Promise<Formwerk>;
