// Level-of-detail benchmark (issue 3): adaptive billboard clouds against what a web developer uses
// today, at the same triangle budget, on generated trees of about 100k triangles.
//   node tests/bench/lod_bench.mjs [--quick] [--no-extra] [--no-wasm] [--views N] [--out FILE]
// Prints JSON (and a Markdown table on stderr). Needs build/native and build/wasm (scripts/build).
// Baselines, all with the same evaluation: meshoptimizer's simplify and simplifySloppy (npm package,
// welded input, largest result within the budget), 2 crossed quads, 3 crossed quads + a top card,
// and a k-means billboard cloud after Behrendt et al. (formwerk lod-baseline).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, writeFileSync, renameSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { cpus } from 'node:os';
import { MeshoptSimplifier } from 'meshoptimizer';

const root = resolve(fileURLToPath(new URL('../..', import.meta.url)));
const cli = join(root, 'build', 'native', 'bin', 'formwerk');
const args = process.argv.slice(2);
const flag = (name) => args.includes(name);
const value = (name, fallback) => (args.includes(name) ? args[args.indexOf(name) + 1] : fallback);
const quick = flag('--quick');
const views = Number(value('--views', quick ? 12 : 40));
const outFile = value('--out', join(root, 'build', 'bench', 'lod.json'));
const work = join(root, 'build', 'bench', 'lod');
mkdirSync(work, { recursive: true });

// Trees of about 100k triangles: broadleaf (4 branch levels, 45k leaf quads) and conifer (46k).
const trees = [];
for (const seed of quick ? [1] : [1, 2, 3]) {
  trees.push({ name: `broadleaf-${seed}`, sample: 'tree', args: ['--seed', `${seed}`, '--depth', '4', '--leaves', '45000'] });
  trees.push({ name: `conifer-${seed}`, sample: 'conifer', args: ['--seed', `${seed}`, '--leaves', '46000'] });
}
// Besides the target trees, and not in their summary: a broadleaf with leaves of a botanical size
// (0.012 of the height instead of cards of 0.05), as a check away from the generator's defaults.
if (!flag('--no-extra'))
  trees.push({ name: 'broadleaf-fine-leaves-1', extra: true, sample: 'tree', args: ['--seed', '1', '--depth', '4', '--leaves', '45000', '--leaf-size', '0.012'] });
const budgets = [
  { triangles: 1600, resolution: 512 },
  { triangles: 80, resolution: 128 },
];

function run(cmdArgs, env = process.env) {
  return execFileSync(cli, cmdArgs, { encoding: 'utf8', maxBuffer: 1 << 30, stdio: ['ignore', 'pipe', 'inherit'], env });
}
const levelSeconds = (report) => report.analysis_seconds + report.levels.reduce((s, l) => s + l.stats.seconds, 0);
function log(s) { process.stderr.write(`lod_bench: ${s}\n`); }

// meshoptimizer on the welded input; the largest result within the budget (target searched, since
// simplifySloppy can overshoot or return nothing for small targets).
globalThis.require = createRequire(import.meta.url);
async function loadWasm(dir) {
  globalThis.__dirname = dir;  // read when the module is created
  const { createFormwerk } = await import(pathToFileURL(join(dir, 'formwerk.js')).href);
  return createFormwerk({ wasmBinary: readFileSync(join(dir, 'formwerk.wasm')) });
}
const fw = await loadWasm(join(root, 'build', 'wasm'));
// The threaded build (pthreads; what a cross-origin isolated page runs), where it was built.
const threadsDir = join(root, 'build', 'wasm-threads');
const fwThreads = existsSync(join(threadsDir, 'formwerk.worker.cjs')) ? await loadWasm(threadsDir) : null;
await MeshoptSimplifier.ready;

function meshopt(treeFile, budget, sloppy, outPath) {
  const mesh = fw.loadMesh(readFileSync(treeFile), treeFile);
  try {
    const g = mesh.geometry();
    const remap = MeshoptSimplifier.generatePositionRemap(g.positions, 3);  // vertex -> first at its position
    const reps = [];
    const compact = new Int32Array(remap.length).fill(-1);
    for (let v = 0; v < remap.length; ++v) if (remap[v] === v) { compact[v] = reps.length; reps.push(v); }
    const pos = new Float32Array(reps.length * 3);
    reps.forEach((v, i) => pos.set(g.positions.subarray(3 * v, 3 * v + 3), 3 * i));
    const idx = Uint32Array.from(g.indices, (v) => compact[remap[v]]);
    let best = null;
    let target = budget * 3;
    for (let attempt = 0; attempt < 40; ++attempt) {
      const [res] = sloppy
        ? MeshoptSimplifier.simplifySloppy(idx, pos, 3, null, target, 1.0)
        : MeshoptSimplifier.simplify(idx, pos, 3, target, 1.0, []);
      const tris = res.length / 3;
      if (tris <= budget && tris > 0 && (!best || tris > best.length / 3)) best = res;
      if (tris > budget) target = Math.max(3, Math.floor(target * 0.85 / 3) * 3);
      else if (tris === 0 || tris < 0.9 * budget) target = Math.floor(target * 1.25 / 3) * 3 + 3;
      else break;
    }
    if (!best) return null;
    const simplified = mesh.withTriangles(Uint32Array.from(best, (i) => reps[i]));
    try {
      writeAtomically(outPath, simplified.toGLB());
      return best.length / 3;
    } finally {
      simplified.delete();
    }
  } finally {
    mesh.delete();
  }
}

function writeAtomically(path, data) {
  writeFileSync(`${path}.tmp`, data);
  renameSync(`${path}.tmp`, path);
}

function evaluate(treeFile, files, resolution, mode, hemisphere) {
  const a = [treeFile, ...files, '--json', '--resolution', `${resolution}`, '--views', `${views}`, '--mode', mode];
  if (hemisphere) a.push('--hemisphere', '--no-close-up');
  const r = JSON.parse(run(['lod-eval', ...a]));
  return Array.isArray(r) ? r : [r];
}

function wasmBuild(treeFile, module = fw) {
  const mesh = module.loadMesh(readFileSync(treeFile), treeFile);
  try {
    const t0 = performance.now();
    for (const epsilon of [0.01, 0.025, 0.035]) module.buildLod(mesh, { epsilon }).mesh.delete();
    return (performance.now() - t0) / 1000;
  } finally {
    mesh.delete();
  }
}

const results = [];
for (const tree of trees) {
  const dir = join(work, tree.name);
  mkdirSync(dir, { recursive: true });
  const treeFile = join(dir, 'tree.glb');
  run(['sample', tree.sample, ...tree.args, '-o', treeFile]);
  const info = JSON.parse(run(['info', treeFile]));
  log(`${tree.name}: ${info.triangles} triangles`);
  const entry = { tree: tree.name, extra: !!tree.extra, triangles: info.triangles, build: {}, budgets: [], occlusion: [] };

  // Build time of the three default levels, native (the CLI's own timing) and wasm under Node.
  const levels = JSON.parse(run(['lod', treeFile, '-o', join(dir, 'levels')]));
  entry.build.native_s = levelSeconds(levels);
  entry.build.threads = cpus().length;
  entry.build.levels = levels.levels.map((l) => l.stats.triangles);
  // The same natively on one thread, which is what the wasm build runs on.
  entry.build.native_1thread_s = levelSeconds(JSON.parse(run(['lod', treeFile, '-o', join(dir, 'levels-1thread')], { ...process.env, FORMWERK_THREADS: '1' })));
  if (!flag('--no-wasm')) {
    entry.build.wasm_s = wasmBuild(treeFile);
    if (fwThreads) {
      entry.build.wasm_threads = fwThreads.threads;
      entry.build.wasm_threads_s = wasmBuild(treeFile, fwThreads);
    }
  }

  // Occlusion weighting: the same levels without it; triangles and F1 per level.
  const plain = JSON.parse(run(['lod', treeFile, '-o', join(dir, 'levels-no-occlusion'), '--no-occlusion']));
  const occFiles = levels.levels.map((l) => join(dir, 'levels', l.file));
  const plainFiles = plain.levels.map((l) => join(dir, 'levels-no-occlusion', l.file));
  const occEval = evaluate(treeFile, [...occFiles, ...plainFiles], 256, 'alpha', false);
  for (let i = 0; i < occFiles.length; ++i) {
    entry.occlusion.push({
      level: i + 1,
      with: { triangles: levels.levels[i].stats.triangles, wood: levels.levels[i].stats.wood_triangles, f1: occEval[i].views.f1.mean },
      without: { triangles: plain.levels[i].stats.triangles, wood: plain.levels[i].stats.wood_triangles, f1: occEval[i + occFiles.length].views.f1.mean },
    });
  }

  for (const b of budgets) {
    const methods = [];
    const add = (name, file, triangles, seconds) => methods.push({ name, file, triangles, seconds });
    const t = b.triangles;
    const ours = JSON.parse(run(['lod', treeFile, '-o', join(dir, `ours-${t}`), '--budget', `${t}`]));
    add('billboard cloud (ours)', join(dir, `ours-${t}`, 'lod1.glb'), ours.levels[0].stats.triangles, ours.levels[0].stats.seconds);
    for (const sloppy of [false, true]) {
      const file = join(dir, `meshopt-${sloppy ? 'sloppy' : 'simplify'}-${t}.glb`);
      const t0 = performance.now();
      const n = meshopt(treeFile, t, sloppy, file);
      if (n !== null) add(`meshoptimizer ${sloppy ? 'simplifySloppy' : 'simplify'}`, file, n, (performance.now() - t0) / 1000);
    }
    for (const [method, name] of [['cross2', '2 crossed quads'], ['cross3-top', '3 crossed quads + top card'], ['kmeans', 'k-means billboard cloud']]) {
      const file = join(dir, `${method}-${t}.glb`);
      const r = JSON.parse(run(['lod-baseline', treeFile, '-o', file, '--method', method, '--budget', `${t}`]));
      add(name, file, r.triangles, r.seconds);
    }
    const files = methods.map((m) => m.file);
    const sphere = evaluate(treeFile, files, b.resolution, 'alpha', false);
    const hemi = evaluate(treeFile, files, b.resolution, 'alpha', true);
    const poly = evaluate(treeFile, files, b.resolution, 'poly', false);
    entry.budgets.push({
      budget: t, resolution: b.resolution,
      methods: methods.map((m, i) => ({
        name: m.name, triangles: m.triangles, seconds: m.seconds,
        alpha: { f1: sphere[i].views.f1, coverage_error: sphere[i].views.coverage_error.mean, close_up_f1: sphere[i].close_up.f1.mean },
        hemisphere: { f1: hemi[i].views.f1, coverage_error: hemi[i].views.coverage_error.mean },
        poly: { f1: poly[i].views.f1, coverage_error: poly[i].views.coverage_error.mean },
      })),
    });
    log(`  budget ${t}: ` + entry.budgets.at(-1).methods.map((m) => `${m.name} ${m.triangles} F1 ${m.alpha.f1.mean.toFixed(3)} cov ${m.alpha.coverage_error.toFixed(3)}`).join('; '));
  }
  results.push(entry);
}

// Summary over the target trees: mean per method and budget.
const mean = (a) => a.reduce((s, x) => s + x, 0) / a.length;
const targets = results.filter((r) => !r.extra);
const summary = [];
for (const b of budgets) {
  const names = targets[0].budgets.find((x) => x.budget === b.triangles).methods.map((m) => m.name);
  for (const name of names) {
    const rows = targets.map((r) => r.budgets.find((x) => x.budget === b.triangles).methods.find((m) => m.name === name)).filter(Boolean);
    summary.push({
      budget: b.triangles, method: name, trees: rows.length,
      triangles_max: Math.max(...rows.map((m) => m.triangles)),
      f1_mean: mean(rows.map((m) => m.alpha.f1.mean)),
      f1_worst_view: Math.min(...rows.map((m) => m.alpha.f1.min)),
      f1_mean_min_tree: Math.min(...rows.map((m) => m.alpha.f1.mean)),
      coverage_error: mean(rows.map((m) => m.alpha.coverage_error)),
      coverage_error_max_tree: Math.max(...rows.map((m) => m.alpha.coverage_error)),
      hemisphere_f1: mean(rows.map((m) => m.hemisphere.f1.mean)),
      poly_f1: mean(rows.map((m) => m.poly.f1.mean)),
      close_up_f1: mean(rows.map((m) => m.alpha.close_up_f1)),
    });
  }
}
const occ = targets.flatMap((r) => r.occlusion.map((o) => ({ ...o, tree: r.tree })));
const saving = (o) => ({
  tree: o.tree, level: o.level, saving: 1 - o.with.triangles / o.without.triangles,
  foliage_saving: 1 - (o.with.triangles - o.with.wood) / (o.without.triangles - o.without.wood),
  f1_delta: o.with.f1 - o.without.f1,
});
// The extra trees, each on its own: every method per budget, and the occlusion saving.
const extra = results.filter((r) => r.extra).map((r) => ({
  tree: r.tree, triangles: r.triangles, levels: r.build.levels,
  budgets: r.budgets.map((b) => ({
    budget: b.budget,
    methods: b.methods.map((m) => ({ name: m.name, triangles: m.triangles, f1_mean: m.alpha.f1.mean, f1_worst_view: m.alpha.f1.min, coverage_error: m.alpha.coverage_error })),
  })),
  occlusion_saving: r.occlusion.map((o) => saving({ ...o, tree: r.tree })),
}));
const report = {
  machine: { cpus: cpus().length, model: cpus()[0]?.model, node: process.version },
  views, quick, trees: results, summary,
  // Saving of all triangles, and of the foliage's (billboards and polygonal leaves: the kept wood,
  // the same with and without, is what occlusion cannot change).
  occlusion_saving: occ.map(saving),
  build_seconds: {
    native_max: Math.max(...targets.map((r) => r.build.native_s)),
    wasm_max: Math.max(...targets.map((r) => r.build.wasm_s ?? 0)),
    native_1thread_max: Math.max(...targets.map((r) => r.build.native_1thread_s)),
    // wasm (one thread) against native on every hardware thread, and against native on one
    wasm_ratio_max: Math.max(...targets.map((r) => (r.build.wasm_s ?? 0) / r.build.native_s)),
    wasm_ratio_1thread_max: Math.max(...targets.map((r) => (r.build.wasm_s ?? 0) / r.build.native_1thread_s)),
    // the threaded wasm build against native, both on every hardware thread
    wasm_threads_max: Math.max(...targets.map((r) => r.build.wasm_threads_s ?? 0)),
    wasm_threads_ratio_max: Math.max(...targets.map((r) => (r.build.wasm_threads_s ?? 0) / r.build.native_s)),
  },
  extra,
};
mkdirSync(join(root, 'build', 'bench'), { recursive: true });
writeAtomically(outFile, JSON.stringify(report, null, 2));
console.log(JSON.stringify(report, null, 2));
const f = (x) => x.toFixed(3);
process.stderr.write('\n| budget | method | triangles (max) | F1 mean | F1 worst view | coverage error | hemisphere F1 | poly F1 | close-up F1 |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n');
for (const s of summary)
  process.stderr.write(`| ${s.budget} | ${s.method} | ${s.triangles_max} | ${f(s.f1_mean)} | ${f(s.f1_worst_view)} | ${f(s.coverage_error)} | ${f(s.hemisphere_f1)} | ${f(s.poly_f1)} | ${f(s.close_up_f1)} |\n`);
for (const e of extra) {
  process.stderr.write(`\n${e.tree} (${e.triangles} triangles; not in the targets' summary)\n| budget | method | triangles | F1 mean | F1 worst view | coverage error |\n|---|---|---:|---:|---:|---:|\n`);
  for (const b of e.budgets)
    for (const m of b.methods) process.stderr.write(`| ${b.budget} | ${m.name} | ${m.triangles} | ${f(m.f1_mean)} | ${f(m.f1_worst_view)} | ${f(m.coverage_error)} |\n`);
}
