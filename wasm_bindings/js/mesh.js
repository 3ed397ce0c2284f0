// A mesh handle of the JS API: counts, info, geometry copied out of the wasm heap, exports.
import { OwnedHandle } from './common.js';

export class FormwerkMesh extends OwnedHandle {
  /** @param {any} handle Embind Mesh handle (owned) */
  constructor(handle) {
    super(handle, 'mesh');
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
}
