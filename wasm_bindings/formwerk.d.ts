// Type declarations for the Formwerk JS API (formwerk.js). Hand-written; checked with
// `tsc --noEmit --strict` by the test suite.

export interface FormwerkModuleOptions {
  /** The .wasm bytes (needed under Node, where the loader cannot fetch a file path). */
  wasmBinary?: ArrayBuffer | Uint8Array;
  /** Maps "formwerk.wasm" (and, in the threaded build, "formwerk.worker.cjs") to its URL when it is
   * not beside formwerk.mjs. */
  locateFile?: (path: string, prefix: string) => string;
}

export interface ElementInfo {
  id: number;
  name: string;
  /** Where the element is in the file: a glTF node path ("Site/Storey/Window"), an OBJ "o NAME" or "g NAME"; "" if the format has none. */
  path: string;
  triangles: number;
  /** Names of the materials its triangles use. */
  materials: string[];
}

export interface MeshInfo {
  vertices: number;
  triangles: number;
  elements: ElementInfo[];
  materials: string[];
  textures: number;
  has_normals: boolean;
  has_uvs: boolean;
  closed: boolean;
  manifold: boolean;
  oriented: boolean;
  boundary_edges: number;
  boundary_loops: number;
  non_manifold_edges: number;
  non_manifold_vertices: number;
  degenerate_triangles: number;
  bounds: { min: [number, number, number]; max: [number, number, number]; diagonal: number };
  /** What the reader read differently from what the file asks (e.g. a WebP texture dropped); only for loaded files. */
  warnings?: string[];
}

export interface LoadOptions {
  /** What an element is (default 'node'): a glTF node with all its primitives, an OBJ object (else group); 'primitive': each glTF primitive, each OBJ object and material; 'component': connected components. */
  elements?: 'node' | 'primitive' | 'component';
  /** The files that came with the model (a .gltf's buffers and images, an OBJ's .mtl and textures), by the name the model refers to them with. */
  files?: Record<string, Uint8Array | ArrayBuffer>;
}

export interface MaterialInfo {
  name: string;
  base_color: [number, number, number, number];
  /** Index into MeshGeometry.textures, -1 for none. */
  texture: number;
  alpha_mask: boolean;
  alpha_cutoff: number;
  double_sided: boolean;
}

export interface TextureData {
  width: number;
  height: number;
  /** RGBA8, first row at the top. */
  rgba: Uint8Array;
}

export interface MeshGeometry {
  /** 3 floats per vertex. */
  positions: Float32Array;
  /** 3 floats per vertex (computed when the file has none). */
  normals: Float32Array;
  /** 2 floats per vertex (v = 0 at the image top), or null. */
  uvs: Float32Array | null;
  /** 3 indices per triangle. */
  indices: Uint32Array;
  /** 1 element id per triangle. */
  elementIds: Uint32Array;
  /** 1 material id per triangle (0 when the file has no materials). */
  materialIds: Uint32Array;
  elementNames: string[];
  materials: MaterialInfo[];
  textures: TextureData[];
}

export interface TetStats {
  points: number;
  tets: number;
  boundary_faces: number;
  min_dihedral_deg: number;
  max_dihedral_deg: number;
  volume: number;
}

export interface TetrahedralizeOptions {
  /** Radius-edge ratio bound (TetGen -q), default 2.0; 0 = off; otherwise >= 1.0. */
  quality?: number;
  /** Largest tet volume in mesh units cubed (TetGen -a), default 0 = unbounded. */
  maxVolume?: number;
}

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

export declare class FormwerkMesh {
  private constructor();
  readonly vertexCount: number;
  readonly triangleCount: number;
  info(): MeshInfo;
  elementNames(): string[];
  geometry(): MeshGeometry;
  /** This mesh's vertices with a new index buffer (3 per triangle); the caller deletes the result. Throws for an index out of range. */
  withTriangles(indices: Uint32Array | ArrayLike<number>): FormwerkMesh;
  toGLB(): Uint8Array;
  /** Format from the extension: .glb .gltf .obj .stl. Throws Error for others. */
  export(fileName: string): Uint8Array;
  /** Frees the wasm memory; the mesh cannot be used afterwards. */
  delete(): void;
}

/** One option of a schema (Formwerk.optionsSchema). */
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
  /** The MSFT_screencoverage hints of a chain of `levels` (1 to 8) levels, finest first: 0.4 / 3^i. */
  lodScreenCoverage(levels: number): number[];
  sampleNames(): string[];
  sample(name: string): FormwerkMesh;
  /** Throws Error for open, non-manifold or self-intersecting meshes. */
  tetrahedralize(mesh: FormwerkMesh, options?: TetrahedralizeOptions): { stats: TetStats; boundary: FormwerkMesh };
  /** Throws Error for a model without foliage or absurd options. The returned mesh must be deleted. */
  buildLod(tree: FormwerkMesh, options?: LodOptions): { stats: LodStats; mesh: FormwerkMesh };
  evaluateLod(reference: FormwerkMesh, simplified: FormwerkMesh, options?: LodEvaluationOptions): LodEvaluation;
  /** RGBA8 resolution x resolution: light grey true positives, grey false negatives, black false positives. */
  lodOverlay(reference: FormwerkMesh, simplified: FormwerkMesh, towardEye: [number, number, number],
             resolution?: number, mode?: 'alpha' | 'poly'): Uint8Array;
  /** Gestalt grouping of the mesh's elements (thesis chapter 5). Throws Error for an empty mesh or absurd options. */
  groupElements(mesh: FormwerkMesh, options?: GroupingOptions): Grouping;
  /** The grouping kept for sketches; delete() it when done. */
  gestaltSession(mesh: FormwerkMesh, options?: GroupingOptions): GestaltSession;
  /** Stylization of the mesh's segments (thesis chapter 4); delete() it when done. */
  /** lobes: a tree crown's leaves as this many wrapped lobe segments (0 = off). */
  /** sdfClusters: automatic segmentation, each element split into parts by shape diameter (0 = off, up to 16). */
  growthSession(model: FormwerkMesh, obstacles?: FormwerkMesh[], options?: GrowthOptions): GrowthSession;
  stylizeSession(mesh: FormwerkMesh, options?: { components?: boolean; lobes?: number; sdfClusters?: number; sdfSmoothing?: number; threshold?: number; seed?: number }): StylizeSession;
  /** Screen-coverage hints: one per level, finest first, decreasing in [0, 1]. */
  lodChainGLB(levels: FormwerkMesh[], screenCoverage: number[]): Uint8Array;
  /** A zip archive of stored entries. Throws Error for empty, duplicate or unsafe names ('..', absolute). */
  zip(entries: { name: string; data: Uint8Array | ArrayBuffer }[]): Uint8Array;
}

export declare function createFormwerk(options?: FormwerkModuleOptions): Promise<Formwerk>;
