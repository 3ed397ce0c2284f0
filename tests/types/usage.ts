// Compile-only check of the hand-written declarations (tsc --noEmit --strict): every API call a web
// page makes must type-check, and misuse must not (see the @ts-expect-error lines).
import { createFormwerk, Formwerk, FormwerkMesh, Grouping, LodStats, MeshInfo, MeshGeometry, SegmentAnalysis, TetStats } from '../../wasm_bindings/formwerk.js';

async function main(): Promise<void> {
  const fw: Formwerk = await createFormwerk({ wasmBinary: new Uint8Array(0) });
  const names: string[] = fw.sampleNames();
  const mesh: FormwerkMesh = fw.loadMesh(new Uint8Array([1, 2, 3]), 'a.obj');
  const info: MeshInfo = mesh.info();
  const closed: boolean = info.closed;
  const firstName: string = info.elements[0].name;
  const firstPath: string = info.elements[0].path;
  const firstMaterials: string[] = info.elements[0].materials;
  const warnings: string[] | undefined = info.warnings;
  const house: FormwerkMesh = fw.loadMesh(new Uint8Array(0), 'house.gltf', { elements: 'primitive', files: { 'house.bin': new Uint8Array(0) } });
  house.delete();
  // @ts-expect-error elements are node, primitive or component
  fw.loadMesh(new Uint8Array(0), 'a.glb', { elements: 'object' });
  const g: MeshGeometry = mesh.geometry();
  const positions: Float32Array = g.positions;
  const uvs: Float32Array | null = g.uvs;
  const glb: Uint8Array = mesh.toGLB();
  const part: FormwerkMesh = mesh.withTriangles(g.indices.subarray(0, 3));
  part.delete();
  // @ts-expect-error indices are numbers
  mesh.withTriangles(["0", "1", "2"]);
  const obj: Uint8Array = fw.sample(names[0]).export('x.obj');
  const { stats, boundary } = fw.tetrahedralize(mesh, { quality: 1.5, maxVolume: 0.01 });
  const tets: number = (stats as TetStats).tets;
  boundary.delete();
  const lod: { stats: LodStats; mesh: FormwerkMesh } = fw.buildLod(mesh, { epsilon: 0.025, occlusion: false, woodError: 0.5 });
  const f1: number = fw.evaluateLod(mesh, lod.mesh, { mode: 'alpha', views: 10 }).f1.mean;
  const chain: Uint8Array = fw.lodChainGLB([mesh, lod.mesh], [0.4, 0.1]);
  const overlay: Uint8Array = fw.lodOverlay(mesh, lod.mesh, [0, 0, 1], 128);
  void overlay;
  // @ts-expect-error mode is 'alpha' or 'poly'
  fw.evaluateLod(mesh, lod.mesh, { mode: 'opaque' });
  const grouping: Grouping = fw.groupElements(mesh, { neighbours: 4, visibility: false });
  const firstGroup: number[] = grouping.groups[0].members;
  const gridRows: number | undefined = grouping.groups[0].grid?.rows;
  const latticeRows: number[][] | undefined = grouping.candidates[0]?.rows;
  // @ts-expect-error visibility is a boolean
  fw.groupElements(mesh, { visibility: 'yes' });
  const session = fw.gestaltSession(mesh, { restarts: 1 });
  const sketched = session.abstractSketch({ width: 800, height: 600, camera: { eye: [0, 0, 5], target: [0, 0, 0], fov: 45 },
    strokes: [{ points: [[10, 10, 0], [20, 20, 0.1]] }] }, { gallery: 2, embrace: 'alpha' });
  const operator: 'embrace' | 'summarize' | 'base_shape' = sketched.report.operator;
  for (const m of sketched.meshes) m.delete();
  // @ts-expect-error embrace is 'box', 'hull' or 'alpha'
  session.abstractSketch({ width: 1, height: 1, camera: { view: [], projection: [] }, strokes: [] }, { embrace: 'blob' });
  session.delete();
  void operator;
  lod.mesh.delete();
  mesh.delete();
  const styling = fw.stylizeSession(mesh, { components: false, lobes: 0 });
  const first: SegmentAnalysis = styling.analysis([0])[0];
  const styled = styling.apply([{ segment: 0, pattern: first.suggestions[0], count: 4 }]);
  styled.delete();
  styling.apply('auto').delete();
  styling.apply([{ segment: 0, pattern: 'space_colonization', count: 300, growth_step: 0.02, influence_radius: 0.2, kill_distance: 0.03, band: 0.02 }]).delete();
  const printed = styling.printable([{ segment: 0, pattern: 'voronoi', thickness: 0.02 }], { printSize: 120, resolution: 0.4 });
  const printable: boolean = printed.report.printable && printed.report.voids >= 0;
  printed.mesh.delete();
  void printable;
  // @ts-expect-error patterns are named
  styling.apply([{ segment: 0, pattern: 'zigzag' }]);
  styling.delete();
  void [f1, chain, firstGroup, gridRows, latticeRows];
  // @ts-expect-error the file name is required
  fw.loadMesh(new Uint8Array(0));
  // @ts-expect-error quality is a number
  fw.tetrahedralize(mesh, { quality: 'high' });
  // @ts-expect-error handles cannot be constructed directly
  new FormwerkMesh();
  void [closed, firstName, firstPath, firstMaterials, warnings, positions, uvs, glb, obj, tets];
}
void main;
