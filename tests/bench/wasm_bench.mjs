// The same operations as core_bench, through the wasm build under Node (prints JSON).
import { readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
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
// Growth (thesis chapter 6): 200 default steps on a 3,962-vertex UV sphere, in wasm and, on the same
// file, natively through the CLI (ms per step, median).
function uvSphereObj(segments, rings) {
  const lines = ['v 0 1 0'];
  for (let r = 1; r < rings; ++r) {
    const th = (Math.PI * r) / rings;
    for (let s = 0; s < segments; ++s) {
      const ph = (2 * Math.PI * s) / segments;
      lines.push(`v ${Math.sin(th) * Math.cos(ph)} ${Math.cos(th)} ${Math.sin(th) * Math.sin(ph)}`);
    }
  }
  lines.push('v 0 -1 0');
  const v = (r, s) => 2 + (r - 1) * segments + (s % segments);
  const bottom = 2 + (rings - 1) * segments;
  for (let s = 0; s < segments; ++s) lines.push(`f 1 ${v(1, s + 1)} ${v(1, s)}`);
  for (let r = 1; r < rings - 1; ++r)
    for (let s = 0; s < segments; ++s) lines.push(`f ${v(r, s)} ${v(r, s + 1)} ${v(r + 1, s + 1)} ${v(r + 1, s)}`);
  for (let s = 0; s < segments; ++s) lines.push(`f ${bottom} ${v(rings - 1, s)} ${v(rings - 1, s + 1)}`);
  return lines.join('\n') + '\n';
}
const growthSteps = Number(process.env.FORMWERK_GROWTH_STEPS || 200);
const sphereObj = uvSphereObj(90, 45);
mkdirSync(join(root, 'build', 'bench'), { recursive: true });
const spherePath = join(root, 'build', 'bench', 'sphere4k.obj');
writeFileSync(spherePath, sphereObj);
const growthMesh = fw.loadMesh(enc.encode(sphereObj), 'sphere4k.obj');
const session = fw.growthSession(growthMesh, [], {});
const stepMs = [];
let last;
for (let k = 0; k < growthSteps; ++k) {
  last = session.step(1);
  stepMs.push(last.ms);  // the step's own time (motion and quality passes), as the CLI reports it
}
stepMs.sort((a, b) => a - b);
const growthWasm = { ms_per_step_median: stepMs[stepMs.length >> 1], ms_per_step_max: stepMs[stepMs.length - 1],
  interface_vertices: last.interface_vertices, inverted_tets: last.inverted_tets, check: session.check().ok };
session.delete();
growthMesh.delete();
const cli = spawnSync(join(root, 'build', 'native', 'bin', 'formwerk'),
  ['grow', spherePath, '-o', join(root, 'build', 'bench', 'sphere4k-grown.glb'), '--steps', String(growthSteps)], { encoding: 'utf8' });
const growthNative = cli.status === 0 ? JSON.parse(cli.stdout) : { error: cli.stderr };
results.push({ name: 'Growth4kSphereStep', iterations: growthSteps, ms_per_iteration: growthWasm.ms_per_step_median,
  wasm: growthWasm, native_cli: { ms_per_step_median: growthNative.ms_per_step_median, ms_per_step_max: growthNative.ms_per_step_max },
  wasm_over_native: growthWasm.ms_per_step_median / growthNative.ms_per_step_median });
// Bark cracks (Sec. 6.5): 100 steps of the torus sample (4,096 triangles) with cracking at the default
// options, in wasm and natively through the CLI: the crack model's ms per step (median).
const crackSteps = Number(process.env.FORMWERK_CRACK_STEPS || 100);
const torusPath = join(root, 'build', 'bench', 'torus.glb');
spawnSync(join(root, 'build', 'native', 'bin', 'formwerk'), ['sample', 'torus', '-o', torusPath]);
const crackSession = fw.growthSession(torus, [], {});
crackSession.enableCracks({});
const crackMs = [], crackGrowMs = [];
let crackLast;
for (let k = 0; k < crackSteps; ++k) {
  crackLast = crackSession.step(1);
  crackMs.push(crackLast.crack_ms);
  crackGrowMs.push(crackLast.ms);
}
crackSession.delete();
const median = (a) => [...a].sort((x, y) => x - y)[a.length >> 1];
const crackCli = spawnSync(join(root, 'build', 'native', 'bin', 'formwerk'),
  ['grow', torusPath, '-o', join(root, 'build', 'bench', 'torus-cracked.glb'), '--steps', String(crackSteps), '--cracks'], { encoding: 'utf8' });
const crackNative = crackCli.status === 0 ? JSON.parse(crackCli.stdout) : { error: crackCli.stderr };
const crackNativeMs = crackNative.cracks ? crackNative.cracks.crack_ms_per_step_median : NaN;
results.push({ name: 'Cracks4kTorusStep', iterations: crackSteps, ms_per_iteration: median(crackMs),
  wasm: { crack_ms_per_step_median: median(crackMs), growth_ms_per_step_median: median(crackGrowMs), crack_edges: crackLast.crack_edges },
  native_cli: { crack_ms_per_step_median: crackNativeMs, growth_ms_per_step_median: crackNative.ms_per_step_median,
    crack_edges: crackNative.cracks ? crackNative.cracks.crack_edges : undefined },
  wasm_over_native: median(crackMs) / crackNativeMs });
console.log(JSON.stringify({ context: { runtime: `node ${process.version}`, wasm_bytes: readFileSync(join(wasmDir, 'formwerk.wasm')).length,
  startup_ms: startupMs }, benchmarks: results }, null, 2));
