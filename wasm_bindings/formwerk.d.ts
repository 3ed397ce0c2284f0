// Type declarations for the Formwerk JS API (formwerk.js). Hand-written; checked with
// `tsc --noEmit --strict` by the test suite.

export interface FormwerkModuleOptions {
  /** The .wasm bytes (needed under Node, where the loader cannot fetch a file path). */
  wasmBinary?: ArrayBuffer | Uint8Array;
  /** Maps "formwerk.wasm" to its URL when it is not beside formwerk.mjs. */
  locateFile?: (path: string, prefix: string) => string;
}

export interface ElementInfo {
  id: number;
  name: string;
  triangles: number;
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

export declare class FormwerkMesh {
  private constructor();
  readonly vertexCount: number;
  readonly triangleCount: number;
  info(): MeshInfo;
  elementNames(): string[];
  geometry(): MeshGeometry;
  toGLB(): Uint8Array;
  /** Format from the extension: .glb .gltf .obj .stl. Throws Error for others. */
  export(fileName: string): Uint8Array;
  /** Frees the wasm memory; the mesh cannot be used afterwards. */
  delete(): void;
}

export declare class Formwerk {
  private constructor();
  /** Throws Error with a readable message for malformed or unsupported files. */
  loadMesh(data: Uint8Array | ArrayBuffer, fileName: string): FormwerkMesh;
  sampleNames(): string[];
  sample(name: string): FormwerkMesh;
  /** Throws Error for open, non-manifold or self-intersecting meshes. */
  tetrahedralize(mesh: FormwerkMesh, options?: TetrahedralizeOptions): { stats: TetStats; boundary: FormwerkMesh };
}

export declare function createFormwerk(options?: FormwerkModuleOptions): Promise<Formwerk>;
