// Formwerk JS API: a small wrapper over the Embind module (formwerk.mjs). It adds defaults,
// copies every result out of the wasm heap (views detach when memory grows) and turns the module's
// errors into JS `Error`s. Handles returned by loadMesh/sample/tetrahedralize own wasm memory:
// call `delete()` when done.
import createFormwerkModule from './formwerk.mjs';

/**
 * @param {{wasmBinary?: ArrayBuffer|Uint8Array, locateFile?: (path: string, prefix: string) => string}} [options]
 * @returns {Promise<Formwerk>}
 */
export async function createFormwerk(options = {}) {
  // The threaded build (build/wasm-threads) starts its workers from formwerk.worker.cjs: CommonJS,
  // named so that it loads under a package.json that declares ES modules.
  const locate = options.locateFile ?? ((path, prefix) => prefix + path);
  const locateFile = (path, prefix) => locate(path.endsWith('.worker.js') ? path.replace(/\.js$/, '.cjs') : path, prefix);
  const module = await createFormwerkModule({ ...options, locateFile });
  // Under Node, the threaded build's idle workers must not keep the process alive.
  for (const w of module.PThread?.unusedWorkers ?? []) w.unref?.();
  return new Formwerk(module);
}

// Options and other arguments as JSON for the module. NaN and +-Infinity, which JSON cannot carry
// (JSON.stringify would make them null, read as "not given"), travel as their names, so that the
// core's option codec refuses them by the option's name, as the CLI does.
function encode(value) {
  return JSON.stringify(value ?? {}, (key, v) => (typeof v === 'number' && !Number.isFinite(v) ? String(v) : v));
}

function toBytes(data) {
  if (data instanceof Uint8Array) return data;
  if (data instanceof ArrayBuffer) return new Uint8Array(data);
  if (ArrayBuffer.isView(data)) return new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  throw new TypeError('expected a Uint8Array or ArrayBuffer');
}

export class FormwerkMesh {
  /** @param {any} handle Embind Mesh handle (owned) */
  constructor(handle) {
    this._h = handle;
  }
  _handle() {
    if (!this._h) throw new Error('this mesh has been deleted');
    return this._h;
  }
  get vertexCount() { return this._handle().vertexCount(); }
  get triangleCount() { return this._handle().triangleCount(); }
  /** Summary as parsed JSON (same fields as `formwerk info`). */
  info() { return JSON.parse(this._handle().info()); }
  /** Element names, indexed by element id. */
  elementNames() {
    const h = this._handle();
    const n = h.elementCount();
    const names = [];
    for (let i = 0; i < n; ++i) names.push(h.elementName(i));
    return names;
  }
  /** Flat arrays for rendering; every array is a copy owned by JS. */
  geometry() {
    const h = this._handle();
    const uvs = h.uvs().slice();
    return {
      positions: h.positions().slice(),
      normals: h.normals().slice(),
      uvs: uvs.length ? uvs : null,
      indices: h.triangles().slice(),
      elementIds: h.elementIds().slice(),
      materialIds: h.materialIds().slice(),
      elementNames: this.elementNames(),
      materials: JSON.parse(h.materialsJson()),
      textures: Array.from({ length: h.textureCount() }, (_, i) => ({
        width: h.textureWidth(i),
        height: h.textureHeight(i),
        rgba: h.textureRgba(i).slice(),
      })),
    };
  }
  /**
   * A new mesh over this mesh's vertices with another index buffer (3 indices per triangle), e.g.
   * what an index-buffer simplifier returned; triangles keep the element and material found at
   * their first vertex. The caller owns (and deletes) the new mesh.
   */
  withTriangles(indices) {
    return new FormwerkMesh(this._handle().withTriangles(Uint32Array.from(indices)));
  }
  /** GLB bytes (binary glTF 2.0), one node per element. */
  toGLB() { return this._handle().toGLB().slice(); }
  /** Bytes in the format given by the file name's extension (.glb .gltf .obj .stl). */
  export(fileName) { return this._handle().toFormat(String(fileName)).slice(); }
  delete() {
    if (this._h) {
      this._h.delete();
      this._h = null;
    }
  }
}

/**
 * A Gestalt grouping kept for the interactions that follow it (sketches). Owns wasm memory: call
 * `delete()` when the model changes.
 */
export class GestaltSession {
  constructor(handle) {
    this._h = handle;
  }
  _handle() {
    if (!this._h) throw new Error('this Gestalt session has been deleted');
    return this._h;
  }
  /** The grouping (as groupElements returns it); triangleGroups adds per-triangle group indices. */
  grouping(triangleGroups = false) { return JSON.parse(this._handle().json(!!triangleGroups)); }
  /**
   * Sketch-driven abstraction (thesis Sec. 5.5): strokes in canvas pixels with times in seconds,
   * the camera's view and projection matrices (column-major, as three.js's matrixWorldInverse and
   * projectionMatrix). Returns the report (operator, stroke sets, ranked targets, gallery) and one
   * mesh per alternative, best first; the caller deletes the meshes.
   * @param {{width: number, height: number, camera: object, strokes: {points: number[][]}[]}} sketch
   * @param {{gallery?: number, embrace?: 'box'|'hull'|'alpha', relief?: number, minFeature?: number, intentWeight?: number}} [options]
   */
  abstractSketch(sketch, options = {}) {
    const r = this._handle().abstractSketch(encode(sketch), encode(options));
    try {
      const report = JSON.parse(r.report());
      const meshes = [];
      for (let i = 0; i < r.count(); ++i) meshes.push(new FormwerkMesh(r.takeMesh(i)));
      return { report, meshes };
    } finally {
      r.delete();
    }
  }
  /**
   * The cut tool: splits every group the stroke's line passes through into its two sides and
   * keeps the split in later conjoinings. Returns the number of groups cut.
   * @param {{width: number, height: number, camera: object, strokes: {points: number[][]}[]}} stroke
   */
  cut(stroke) { return this._handle().cut(encode(stroke)); }
  /** The join tool: the elements a lasso encloses become one group (kept). Returns their count. */
  join(lasso) { return this._handle().join(encode(lasso)); }
  /**
   * Alternative `index` of the last abstractSketch repeated on every copy of its group (VF2
   * matching on the proximity graph). Returns {report: {copies, elements}, mesh}; delete the mesh.
   */
  transfer(index = 0) {
    const r = this._handle().transfer(index);
    try {
      return { report: JSON.parse(r.report()), mesh: new FormwerkMesh(r.takeMesh(0)) };
    } finally {
      r.delete();
    }
  }
  /**
   * Automatic abstraction (thesis Sec. 5.7.2) of the elements a lasso encloses (a sketch whose
   * points outline the area; all elements without one), until at most targetElements remain.
   * Returns the report (steps) and the abstracted mesh; the caller deletes the mesh.
   * @param {{targetElements?: number, degree?: number, lasso?: object, keep?: number, minFeature?: number}} options
   *   degree: remove this fraction of the region's elements instead of a target count
   */
  autoAbstract(options) {
    const r = this._handle().autoAbstract(encode(options));
    try {
      return { report: JSON.parse(r.report()), mesh: new FormwerkMesh(r.takeMesh(0)) };
    } finally {
      r.delete();
    }
  }
  delete() {
    if (this._h) {
      this._h.delete();
      this._h = null;
    }
  }
}

export class StylizeSession {
  constructor(handle) {
    this._h = handle;
  }
  _handle() {
    if (!this._h) throw new Error('this stylize session has been deleted');
    return this._h;
  }
  /** Number of segments (the model's elements, else connected components). */
  segmentCount() { return this._handle().segmentCount(); }
  /**
   * Analyses (thesis Sec. 4.4) of the listed segments (all when none are given): primitive fits,
   * PCA, proposed counts and three ranked suggestions.
   */
  analysis(ids = []) { return JSON.parse(this._handle().analysis(encode(ids))).segments; }
  /**
   * A user's selection of segments as one segment (named "a+b+..."), in the place of the first;
   * the segments after the others move up. Returns the merged segment's id.
   * @param {number[]} ids
   */
  merge(ids) { return this._handle().merge(encode(ids)); }
  /** Per triangle of the model its segment (-1 for triangles without area). */
  triangleSegments() { return this._handle().triangleSegments().slice(); }
  /**
   * The model with the styled segments replaced by their fill patterns and the others kept; the
   * caller deletes the mesh. 'auto' styles every segment with its first suggestion.
   * @param {'auto' | {segment: number, pattern: string, count?: number, spacing?: number, thickness?: number, orientation?: number, seed?: number, band?: number, growth_step?: number, influence_radius?: number, kill_distance?: number, families?: {normal: number[], origin: number, spacing: number}[]}[]} styles
   */
  apply(styles) { return new FormwerkMesh(this._handle().apply(encode(styles))); }
  /**
   * The assembly for 3D printing: styled parts and unstyled segments as one watertight union,
   * with its printability report (closed, manifold, self-intersections, wall thickness in mm at
   * `printSize` mm for the longest side against the printer's `resolution` in mm).
   */
  printable(styles, options = {}) {
    const mesh = new FormwerkMesh(this._handle().printable(encode(styles), encode(options)));
    return { mesh, report: JSON.parse(this._handle().printReport()) };
  }
  /**
   * The repetition a stroke on the surface marks (thesis Sec. 4.4.2): the regularly spaced copies
   * of the sharp edge path it follows. Its axis, origin and spacing align a plane family
   * (a style's `families`).
   * @param {number[][]} stroke points [x, y, z] on the surface, in drawing order
   * @param {{sharpAngle?: number, minCopies?: number}} options
   */
  repetition(stroke, options = {}) { return JSON.parse(this._handle().repetition(encode(stroke), encode(options))); }
  delete() {
    if (this._h) {
      this._h.delete();
      this._h = null;
    }
  }
}

export class GrowthSession {
  constructor(handle) {
    this._h = handle;
  }
  _handle() {
    if (!this._h) throw new Error('this growth session has been deleted');
    return this._h;
  }
  /** Runs `count` growth steps (thesis Sec. 6.3-6.4); returns the last step's stats. */
  step(count = 1) { return JSON.parse(this._handle().step(count)); }
  /** The current wood surface (normals, UVs if the model had them); the caller deletes it. */
  surface() { return new FormwerkMesh(this._handle().surface()); }
  /**
   * Texture magnification per vertex of the last surface() (Sec. 6.4.6): how much larger a texture
   * cell appears than on the input (1 = as on the input); empty when the model has no UVs. A bark
   * texture samples mip level log2(magnification) to keep its cell size constant.
   */
  magnification() { return this._handle().magnification().slice(); }
  /** The embedded obstacles' surfaces as one mesh; the caller deletes it. */
  obstacles() { return new FormwerkMesh(this._handle().obstacles()); }
  /**
   * Paints the growth field with a Gaussian brush (Sec. 6.4.4).
   * @param {{center: number[], radius: number, magnitude?: number, direction?: number[]}} brush
   */
  paint(brush) { this._handle().paint(encode(brush)); }
  clearField() { this._handle().clearField(); }
  /** Per surface vertex: position and growth vector (6 floats), for drawing the field. */
  fieldVectors() { return this._handle().fieldVectors().slice(); }
  /** Counts, minimum tet quality, volume, components of the complex now. */
  stats() { return JSON.parse(this._handle().stats()); }
  /** The full invariant check (orientation, adjacency, closed manifold interface). */
  check() { return JSON.parse(this._handle().check()); }
  /**
   * Bark cracking coupled to the growth (thesis Sec. 6.5); again to change its options (the pattern is
   * added to the stress each time).
   * @param {{threshold?: number, cpi?: number, rpi?: number, tipStress?: number, snapAngle?: number,
   *   pattern?: 'none'|'vertical'|'horizontal'|'mixed', patternStress?: number, patternSeed?: number,
   *   gain?: number, mapping?: 'normal'|'strain'|'tension', curvature?: number, iterations?: number}} [options]
   */
  enableCracks(options = {}) { this._handle().enableCracks(encode(options)); }
  /** Drops the crack model: its cracks and stress. */
  disableCracks() { this._handle().disableCracks(); }
  cracksEnabled() { return this._handle().cracksEnabled(); }
  /** Stress strokes painted on the surface: the cracks follow them (Fig. 6.12). */
  crackStrokes(strokes) { this._handle().crackStrokes(encode(strokes)); }
  /** Crack iterations without growth; returns {crack_edges, crack_components, crack_length, max_stress, new_crack_edges}. */
  crack(count = 1) { return JSON.parse(this._handle().crack(count)); }
  /** The crack model's stats now, without iterating. */
  crackStats() { return JSON.parse(this._handle().crackStats()); }
  /** The surface with the cracks displaced into it; magnification() and crackDepth() then refer to it. */
  crackedSurface(options = {}) { return new FormwerkMesh(this._handle().crackedSurface(encode(options))); }
  /** Displacement depth per vertex of the last crackedSurface() (0 away from cracks). */
  crackDepth() { return this._handle().crackDepth().slice(); }
  /** The cracks as line segments (6 floats each) on the undisplaced surface. */
  crackLines() { return this._handle().crackLines().slice(); }
  delete() {
    if (this._h) {
      this._h.delete();
      this._h = null;
    }
  }
}

export class Formwerk {
  constructor(module) {
    this.module = module;
  }
  /** Threads the parallel loops run on: 1 in the default build; in build/wasm-threads (which needs
   * a cross-origin isolated page) one per hardware thread, at most 16. */
  get threads() { return this.module.threads(); }
  /**
   * Reads OBJ, PLY, STL, OFF, glTF or GLB (Draco, meshopt, quantized); the format comes from the name.
   * @param {{elements?: 'node'|'primitive'|'component', files?: Record<string, Uint8Array|ArrayBuffer>}} [options]
   *   elements: what an element is (default 'node': a glTF node, an OBJ object, else its groups);
   *   files: the files that came with the model (a .gltf's .bin and images, an OBJ's .mtl), by the
   *   name the model refers to them with.
   */
  loadMesh(data, fileName, options = {}) {
    if (options === null || typeof options !== 'object') throw new TypeError('loadMesh options must be an object');
    for (const key of Object.keys(options))
      if (key !== 'elements' && key !== 'files') throw new Error(`unknown loadMesh option '${key}' (elements, files)`);
    let files;
    if (options.files !== undefined) {
      files = {};
      for (const [name, bytes] of Object.entries(options.files)) files[name] = toBytes(bytes);
    }
    return new FormwerkMesh(this.module.loadMesh(toBytes(data), String(fileName), encode({ elements: options.elements }), files));
  }
  /**
   * Every option of the JS API, declared once in the core: by schema name ("lod", "gestalt",
   * "growth", ...) the options' key, type, default, range (min, max, minOpen, maxOpen), choices,
   * unit and help. Calls refuse unknown keys, NaN, infinities and values out of range by name.
   */
  optionsSchema() {
    this._schema ??= JSON.parse(this.module.optionsSchema());
    return this._schema;
  }
  /** The MSFT_screencoverage hints of a chain of `levels` levels, finest first (0.4 / 3^i). */
  lodScreenCoverage(levels) { return JSON.parse(this.module.lodScreenCoverage(levels)); }
  /** Built-in sample models. */
  sampleNames() { return this.module.sampleNames().split(','); }
  sample(name) { return new FormwerkMesh(this.module.makeSample(String(name))); }
  /**
   * Tetrahedralises a closed mesh with TetGen.
   * @param {FormwerkMesh} mesh
   * @param {{quality?: number, maxVolume?: number}} [options] quality: radius-edge bound (2, 0 = off);
   *   maxVolume: largest tet volume in mesh units^3 (0 = unbounded)
   */
  tetrahedralize(mesh, options = {}) {
    const r = this.module.tetrahedralize(mesh._handle(), encode(options));
    try {
      return { stats: JSON.parse(r.report()), boundary: new FormwerkMesh(r.takeMesh(0)) };
    } finally {
      r.delete();
    }
  }
  /**
   * Adaptive billboard cloud of a tree (thesis chapter 3).
   * @param {FormwerkMesh} tree
   * @param {{epsilon?: number, budget?: number, threshold?: number, occlusion?: boolean, atlasTexels?: number}} [options]
   *   epsilon in unit-cube units (0.01); budget in triangles (0 = none); atlasTexels (1048576)
   */
  buildLod(tree, options = {}) {
    const r = this.module.buildLod(tree._handle(), encode(options));
    try {
      return { stats: JSON.parse(r.report()), mesh: new FormwerkMesh(r.takeMesh(0)) };
    } finally {
      r.delete();
    }
  }
  /**
   * Precision/recall/F1 of `simplified` against `reference` over Poisson-disk view directions.
   * @param {{mode?: 'alpha'|'poly', resolution?: number, views?: number, hemisphere?: boolean}} [options]
   */
  evaluateLod(reference, simplified, options = {}) {
    return JSON.parse(this.module.evaluateLod(reference._handle(), simplified._handle(), encode(options)));
  }
  /**
   * Gestalt grouping (thesis chapter 5) of the mesh's elements (its named elements, else connected
   * components): elements, candidate groups, the conjoined groups (every element in exactly one)
   * and the energy, as `formwerk gestalt` writes them.
   * With `triangleGroups: true` the result also holds `triangle_groups`: each triangle's group index.
   * @param {{neighbours?: number, restarts?: number, similarity?: number, visibility?: boolean, views?: number, triangleGroups?: boolean}} options
   */
  groupElements(mesh, options = {}) {
    return JSON.parse(this.module.groupElements(mesh._handle(), encode(options)));
  }
  /** The same grouping kept as a session for sketches (same options); delete it when done. */
  gestaltSession(mesh, options = {}) {
    return new GestaltSession(this.module.gestaltSession(mesh._handle(), encode(options)));
  }
  /**
   * Stylization (thesis chapter 4) of a model's segments; delete() the session when done.
   * @param {{components?: boolean, threshold?: number, seed?: number}} [options]
   */
  stylizeSession(mesh, options = {}) {
    return new StylizeSession(this.module.stylizeSession(mesh._handle(), encode(options)));
  }
  /**
   * Cambial growth on a deformable simplicial complex (thesis chapter 6.3-6.4); delete() when done.
   * @param {FormwerkMesh} model closed, manifold
   * @param {FormwerkMesh[]} obstacles closed meshes outside the model
   * @param {{speed?: number, subdivision?: number, c?: number, allometric?: boolean, ageStart?: number, ageStep?: number, eccentricity?: number, reverse?: boolean, curvature?: number, tangentialSmoothing?: number, edgeLength?: number, padding?: number}} [options]
   */
  growthSession(model, obstacles = [], options = {}) {
    return new GrowthSession(this.module.growthSession(model._handle(), obstacles.map((o) => o._handle()), encode(options)));
  }
  /**
   * Precision/recall picture of one orthographic view (thesis Fig. 3.3): RGBA8, light grey true
   * positives, grey false negatives, black false positives, transparent elsewhere.
   * @param {number[]} towardEye unit vector from the model's centre to the eye
   */
  lodOverlay(reference, simplified, towardEye, resolution = 256, mode = 'alpha') {
    if (mode !== 'alpha' && mode !== 'poly') throw new Error("mode must be 'alpha' or 'poly'");
    const [x, y, z] = towardEye;
    return this.module.lodOverlay(reference._handle(), simplified._handle(), x, y, z, resolution, mode === 'alpha').slice();
  }
  /**
   * A zip archive of stored entries (names: relative paths, unique).
   * @param {{name: string, data: Uint8Array|ArrayBuffer}[]} entries
   */
  zip(entries) {
    return this.module.zipStored(entries.map((e) => ({ name: String(e.name), data: toBytes(e.data) }))).slice();
  }
  /** One GLB with the levels (finest first) under MSFT_lod, with screen-coverage hints. */
  lodChainGLB(levels, screenCoverage) {
    return this.module.lodChainGlb(levels.map((l) => l._handle()), encode(screenCoverage)).slice();
  }
}
