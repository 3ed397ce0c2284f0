// Declarations of the JS API's mesh handle and what reading and tetrahedralising return.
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
  // <options read> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** What an element is: a glTF node that carries a mesh (all its primitives), an OBJ object (else its groups) | one per glTF primitive, or per OBJ object or group and material | connected components (PLY, STL, OFF: always); one of node, primitive, component; default 'node'. */
  elements?: 'node' | 'primitive' | 'component';
  // </options>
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
  // <options tetrahedralize> written by scripts/dts-options from the schema; edit the module's options.cpp
  /** Radius-edge ratio bound (0 = off, else at least 1.0); in [0, 100]; default 2. */
  quality?: number;
  /** Largest tet volume (0 = unbounded); a number >= 0 mesh units^3; default 0. */
  maxVolume?: number;
  // </options>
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
