// Formwerk JS API: a small wrapper over the Embind module (formwerk.mjs). It adds defaults,
// copies every result out of the wasm heap (views detach when memory grows) and turns the module's
// errors into JS `Error`s. Handles returned by loadMesh/sample/tetrahedralize own wasm memory:
// call `delete()` when done.
import createFormwerkModule from './formwerk.mjs';
import { encode, toBytes } from './js/common.js';
import { FormwerkMesh } from './js/mesh.js';
import { lodMethods } from './js/lod.js';
import { gestaltMethods, GestaltSession } from './js/gestalt.js';
import { stylizeMethods, StylizeSession } from './js/stylize.js';
import { growthMethods, GrowthSession } from './js/growth.js';

// The API is one class, Formwerk, with a part per module in js/ (mesh, lod, gestalt, stylize,
// growth); the session classes are exported from here too.
export { FormwerkMesh, GestaltSession, StylizeSession, GrowthSession };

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
  /**
   * Checks an options object against one of the schemas (by name, as optionsSchema lists them)
   * without doing any work; throws the Error the call taking them would throw.
   */
  checkOptions(schemaName, options) { this.module.checkOptions(String(schemaName), encode(options)); }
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
   * A zip archive of stored entries (names: relative paths, unique).
   * @param {{name: string, data: Uint8Array|ArrayBuffer}[]} entries
   */
  zip(entries) {
    return this.module.zipStored(entries.map((e) => ({ name: String(e.name), data: toBytes(e.data) }))).slice();
  }
}
Object.assign(Formwerk.prototype, lodMethods, gestaltMethods, stylizeMethods, growthMethods);
