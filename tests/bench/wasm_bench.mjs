// The same operations as core_bench, through the wasm build under Node (prints JSON).
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const root = resolve(fileURLToPath(new URL('../..', import.meta.url)));
const wasmDir = join(root, 'build', 'wasm');
globalThis.require = createRequire(import.meta.url);
globalThis.__dirname = wasmDir;
const { createFormwerk } = await import(pathToFileURL(join(wasmDir, 'formwerk.js')).href);
const t0 = performance.now();
const fw = await createFormwerk({ wasmBinary: readFileSync(join(wasmDir, 'formwerk.wasm')) });
const startupMs = performance.now() - t0;

function bench(name, fn, minMs = 500) {
  fn(); // warm-up
  let n = 0;
  const start = performance.now();
  while (performance.now() - start < minMs || n < 3) { fn(); ++n; }
  return { name, iterations: n, ms_per_iteration: (performance.now() - start) / n };
}

const tree = fw.sample('tree');
const treeGlb = tree.toGLB();
const enc = new TextEncoder();
let cube = 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n';
const cubeMesh = fw.loadMesh(enc.encode(cube), 'cube.obj');
const results = [
  bench('ReadGlbTree', () => fw.loadMesh(treeGlb, 'tree.glb').delete()),
  bench('GeometryCopyTree', () => tree.geometry()),
  bench('TetrahedralizeCube', () => fw.tetrahedralize(cubeMesh, { quality: 1.414, maxVolume: 0.001 }).boundary.delete()),
];
const torus = fw.sample('torus');
results.push(bench('TetrahedralizeTorus4k', () => fw.tetrahedralize(torus).boundary.delete()));
console.log(JSON.stringify({ context: { runtime: `node ${process.version}`, wasm_bytes: readFileSync(join(wasmDir, 'formwerk.wasm')).length,
  startup_ms: startupMs }, benchmarks: results }, null, 2));
