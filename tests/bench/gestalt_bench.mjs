#!/usr/bin/env node
// Gestalt grouping benchmark: accuracy against each built-in scene's ground truth (volume-weighted
// F1 of Eq. 5.14, also member-weighted), clean and disturbed (repeated elements jittered by 5% of
// their pitch and 10% dropped, three seeds), the grouping time natively (the CLI) and in wasm
// under Node, and one sketch interaction in wasm (the columns of the thesis's Table 5.2: reading
// the sketch, regrouping with the intent, the operator, the transfer to copies). Prints JSON.
//   node tests/bench/gestalt_bench.mjs [--out FILE]
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync, renameSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const root = resolve(fileURLToPath(new URL('../..', import.meta.url)));
const cli = join(root, 'build', 'native', 'bin', 'formwerk');
const work = mkdtempSync(join(tmpdir(), 'formwerk-gestalt-bench-'));
const args = process.argv.slice(2);
const outIndex = args.indexOf('--out');
const run = (a) => JSON.parse(execFileSync(cli, a, { encoding: 'utf8', maxBuffer: 1 << 28 }));

globalThis.require = createRequire(import.meta.url);
globalThis.__dirname = join(root, 'build', 'wasm');
const { createFormwerk } = await import(pathToFileURL(join(root, 'build', 'wasm', 'formwerk.js')).href);
const fw = await createFormwerk({ wasmBinary: readFileSync(join(root, 'build', 'wasm', 'formwerk.wasm')) });

// A closed stroke around the largest regularity candidate (else the largest candidate), drawn in
// an orthographic front view of the scene on an 800 x 600 canvas; best of three runs per column.
function interaction(mesh) {
  const session = fw.gestaltSession(mesh);
  const g = session.grouping();
  const geo = mesh.geometry();
  const boxes = new Map();
  for (let t = 0; t < geo.elementIds.length; ++t) {
    const e = geo.elementIds[t];
    const b = boxes.get(e) || [Infinity, Infinity, -Infinity, -Infinity];
    for (let k = 0; k < 3; ++k) {
      const v = geo.indices[3 * t + k];
      b[0] = Math.min(b[0], geo.positions[3 * v]), b[1] = Math.min(b[1], geo.positions[3 * v + 1]);
      b[2] = Math.max(b[2], geo.positions[3 * v]), b[3] = Math.max(b[3], geo.positions[3 * v + 1]);
    }
    boxes.set(e, b);
  }
  const all = [...boxes.values()].reduce((a, b) => [Math.min(a[0], b[0]), Math.min(a[1], b[1]), Math.max(a[2], b[2]), Math.max(a[3], b[3])]);
  const pick = [...g.candidates].sort((a, b) => (b.type === 'regularity') - (a.type === 'regularity') || b.members.length - a.members.length)[0];
  const box = pick.members.map((m) => boxes.get(m)).reduce((a, b) => [Math.min(a[0], b[0]), Math.min(a[1], b[1]), Math.max(a[2], b[2]), Math.max(a[3], b[3])]);
  const cx = (all[0] + all[2]) / 2, cy = (all[1] + all[3]) / 2, h = Math.max(all[3] - all[1], (all[2] - all[0]) * 0.75) * 1.1;
  const px = (x, y, t) => [(x - cx) / (h * 4 / 3) * 800 + 400, 300 - (y - cy) / h * 600, t];
  const m = 0.05 * Math.max(box[2] - box[0], box[3] - box[1]);
  const c = [[box[0] - m, box[1] - m], [box[2] + m, box[1] - m], [box[2] + m, box[3] + m], [box[0] - m, box[3] + m], [box[0] - m, box[1] - m]];
  const points = [];
  for (let i = 0; i < 4; ++i) for (let k = 0; k < 10; ++k) points.push(px(c[i][0] + k / 10 * (c[i + 1][0] - c[i][0]), c[i][1] + k / 10 * (c[i + 1][1] - c[i][1]), 0.02 * (10 * i + k)));
  const sketch = { width: 800, height: 600, camera: { eye: [cx, cy, 1e3], target: [cx, cy, 0], height_world: h, near: 1, far: 1e4 }, strokes: [{ points }] };
  const best = { read_s: Infinity, regroup_s: Infinity, operator_s: Infinity, transfer_s: Infinity, total_s: Infinity };
  let copies = 0;
  for (let i = 0; i < 3; ++i) {
    const t0 = performance.now();
    const { report, meshes } = session.abstractSketch(sketch, { gallery: 1 });
    const t1 = performance.now();
    const moved = session.transfer(0);
    const t2 = performance.now();
    copies = moved.report.copies;
    moved.mesh.delete();
    for (const x of meshes) x.delete();
    best.read_s = Math.min(best.read_s, report.read_seconds);
    best.regroup_s = Math.min(best.regroup_s, report.gallery[0].regroup_seconds);
    best.operator_s = Math.min(best.operator_s, report.gallery[0].operator_seconds);
    best.transfer_s = Math.min(best.transfer_s, (t2 - t1) / 1000);
    best.total_s = Math.min(best.total_s, (t1 - t0) / 1000);
  }
  session.delete();
  return { target: `${pick.type} of ${pick.members.length}`, copies, ...best };
}

const scenes = ['facade', 'temple', 'spiral_stair', 'city', 'truss_bridge', 'japanese_house'];
const results = [];
for (const scene of scenes) {
  const entry = { scene };
  for (const [label, extra] of [['clean', [['--seed', '1']]], ['disturbed', [1, 2, 3].map((s) => ['--jitter', '0.05', '--drop', '0.1', '--seed', `${s}`])]]) {
    const scores = [];
    for (const e of label === 'clean' ? [[]] : extra) {
      const glb = join(work, `${scene}.glb`), truth = join(work, `${scene}.json`);
      const made = run(['gestalt-scene', scene, '-o', glb, '--truth', truth, ...e]);
      const r = run(['gestalt', glb, '--truth', truth, '--groups-json', join(work, `${scene}-groups.json`)]);
      scores.push({ elements: made.elements, truth_f1: r.accuracy.truth_f1, predicted_f1: r.accuracy.predicted_f1,
        member_f1: r.accuracy.truth_f1_members, native_s: r.seconds });
      if (label === 'clean') {
        const mesh = fw.loadMesh(readFileSync(glb), glb);
        const times = [];
        for (let i = 0; i < 2; ++i) times.push(fw.groupElements(mesh).seconds);
        entry.wasm_s = Math.min(...times);
        entry.interaction = interaction(mesh);
        mesh.delete();
      }
    }
    const mean = (k) => scores.reduce((s, x) => s + x[k], 0) / scores.length;
    entry[label] = { elements: scores[0].elements, truth_f1: mean('truth_f1'), worst_truth_f1: Math.min(...scores.map((x) => x.truth_f1)),
      predicted_f1: mean('predicted_f1'), member_f1: mean('member_f1'), native_s: mean('native_s') };
  }
  results.push(entry);
  process.stderr.write(`gestalt_bench: ${scene} clean F1 ${entry.clean.truth_f1.toFixed(3)} disturbed ${entry.disturbed.truth_f1.toFixed(3)}` +
    ` native ${entry.clean.native_s.toFixed(3)} s wasm ${entry.wasm_s.toFixed(3)} s;` +
    ` sketch (wasm) ${(entry.interaction.total_s * 1000).toFixed(0)} ms, transfer ${(entry.interaction.transfer_s * 1000).toFixed(0)} ms\n`);
}
// A large case: a 35 x 40 facade of boxes (windows, a door every seventh column), 1,400 elements,
// one OBJ object per box; timed natively and in wasm, with the wasm heap size afterwards.
function bigFacade() {
  const lines = [];
  let v = 0;
  const faces = [[1, 3, 2], [1, 4, 3], [5, 6, 7], [5, 7, 8], [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 4, 8], [3, 8, 7], [4, 1, 5], [4, 5, 8]];
  const box = (x0, y0, z0, x1, y1, z1, name) => {
    lines.push(`o ${name}`);
    for (const [x, y, z] of [[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0], [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]])
      lines.push(`v ${x} ${y} ${z}`);
    for (const f of faces) lines.push(`f ${f[0] + v} ${f[1] + v} ${f[2] + v}`);
    v += 8;
  };
  for (let r = 0; r < 35; ++r)
    for (let c = 0; c < 40; ++c) {
      if (c % 7 === 3) box(2 * c, 3 * r, 0, 2 * c + 1.2, 3 * r + 2.4, 0.3, `door_${r}_${c}`);
      else box(2 * c, 3 * r, 0, 2 * c + 1, 3 * r + 1.6, 0.2, `window_${r}_${c}`);
    }
  return `${lines.join('\n')}\n`;
}
const bigFile = join(work, 'big-facade.obj');
writeFileSync(bigFile, bigFacade());
const bigNative = run(['gestalt', bigFile, '--groups-json', join(work, 'big-groups.json')]);
const bigMesh = fw.loadMesh(readFileSync(bigFile), bigFile);
const bigWasm = fw.groupElements(bigMesh);
const bigWasmPlain = fw.groupElements(bigMesh, { visibility: false });
const bigInteraction = interaction(bigMesh);
bigMesh.delete();
const large = { elements: bigNative.elements, groups: bigNative.groups, native_s: bigNative.seconds, wasm_s: bigWasm.seconds,
  wasm_without_visibility_s: bigWasmPlain.seconds, interaction: bigInteraction, wasm_heap_mb: fw.module.HEAP8.length / (1 << 20) };
process.stderr.write(`gestalt_bench: 1,400-element facade: ${large.groups} groups, native ${large.native_s.toFixed(2)} s, wasm ${large.wasm_s.toFixed(2)} s, heap ${large.wasm_heap_mb} MB;` +
  ` sketch (wasm) ${(bigInteraction.total_s * 1000).toFixed(0)} ms, transfer ${(bigInteraction.transfer_s * 1000).toFixed(0)} ms\n`);
const text = JSON.stringify({ scenes: results, large }, null, 2);
if (outIndex >= 0) {
  writeFileSync(`${args[outIndex + 1]}.tmp`, text);
  renameSync(`${args[outIndex + 1]}.tmp`, args[outIndex + 1]);
}
console.log(text);
