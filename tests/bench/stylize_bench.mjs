#!/usr/bin/env node
// Stylization benchmark (thesis chapter 4; the issue's targets): every fill pattern on
// two segments of about 20k triangles (an ellipsoid and a subdivided box), timed natively (the
// CLI's --evaluate: the pattern alone) and in wasm under Node (best of two applications), with
// each result's silhouette F1 against the segment (24 views, 256^2) and the largest distance of a
// vertex outside it (fraction of the diagonal; the goal is within 0.5%). With --print also the
// printable STL natively (`--stl`: pattern, exact union, rounding and report, timed together) and
// its report: closed, manifold, self-intersecting, printable at 100 mm / 0.4 mm. Prints JSON.
//   node tests/bench/stylize_bench.mjs [--out FILE] [--patterns a,b,...] [--print]
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync, renameSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const root = resolve(fileURLToPath(new URL('../..', import.meta.url)));
const cli = join(root, 'build', 'native', 'bin', 'formwerk');
const work = mkdtempSync(join(tmpdir(), 'formwerk-stylize-bench-'));
const args = process.argv.slice(2);
const outIndex = args.indexOf('--out');
globalThis.require = createRequire(import.meta.url);
globalThis.__dirname = join(root, 'build', 'wasm');
const { createFormwerk } = await import(pathToFileURL(join(root, 'build', 'wasm', 'formwerk.js')).href);
const fw = await createFormwerk({ wasmBinary: readFileSync(join(root, 'build', 'wasm', 'formwerk.wasm')) });

// An ellipsoid 3 x 1.5 x 1 (160 x 64 quads) and a box 1 x 4 x 1.5 with 40 x 40 quads per face.
function ellipsoid() {
  const v = [], f = [];
  const S = 160, R = 64;
  v.push([0, 1.5, 0]);
  for (let r = 1; r < R; ++r)
    for (let s = 0; s < S; ++s) {
      const t = Math.PI * r / R, p = 2 * Math.PI * s / S;
      v.push([3 * Math.sin(t) * Math.cos(p), 1.5 * Math.cos(t), Math.sin(t) * Math.sin(p)]);
    }
  v.push([0, -1.5, 0]);
  const at = (r, s) => 2 + (r - 1) * S + (s % S);
  for (let s = 0; s < S; ++s) f.push([1, at(1, s + 1), at(1, s)]);
  for (let r = 1; r < R - 1; ++r)
    for (let s = 0; s < S; ++s) f.push([at(r, s), at(r, s + 1), at(r + 1, s + 1)], [at(r, s), at(r + 1, s + 1), at(r + 1, s)]);
  for (let s = 0; s < S; ++s) f.push([v.length, at(R - 1, s), at(R - 1, s + 1)]);
  return { v, f };
}
function box() {
  const n = 40, size = [1, 4, 1.5], v = [], f = [], index = new Map();
  const vertex = (p) => {
    const key = p.map((x) => x.toFixed(6)).join(',');
    if (!index.has(key)) index.set(key, v.push(p));
    return index.get(key);
  };
  for (let axis = 0; axis < 3; ++axis)
    for (const sign of [1, -1]) {
      const u = (axis + 1) % 3, w = (axis + 2) % 3;
      const point = (i, j) => {
        const p = [0, 0, 0];
        p[axis] = sign > 0 ? size[axis] : 0;
        p[u] = size[u] * i / n;
        p[w] = size[w] * j / n;
        return vertex(p);
      };
      for (let i = 0; i < n; ++i)
        for (let j = 0; j < n; ++j) {
          const a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
          if (sign > 0) f.push([a, b, c], [a, c, d]);
          else f.push([a, c, b], [a, d, c]);
        }
    }
  return { v, f };
}
const obj = ({ v, f }) => `o segment\n${v.map((p) => `v ${p.join(' ')}`).join('\n')}\n${f.map((t) => `f ${t.join(' ')}`).join('\n')}\n`;

const all = ['parallel_planes', 'crossed_planes', 'orthogonal_planes', 'tubes', 'rings', 'spheres', 'spirals', 'random_splines',
  'space_colonization', 'voronoi'];
const patternsIndex = args.indexOf('--patterns');
const patterns = patternsIndex >= 0 ? args[patternsIndex + 1].split(',') : all;
const results = [];
for (const [name, shape] of [['ellipsoid', ellipsoid()], ['box', box()]]) {
  const file = join(work, `${name}.obj`);
  writeFileSync(file, obj(shape));
  const mesh = fw.loadMesh(readFileSync(file), file);
  const session = fw.stylizeSession(mesh);
  const [analysis] = session.analysis([0]);
  for (const pattern of patterns) {
    const native = JSON.parse(execFileSync(cli, ['stylize', file, '-o', join(work, `${name}-${pattern}.glb`), '--segment', '0',
      '--pattern', pattern, '--evaluate'], { encoding: 'utf8' })).segments[0];
    let wasm = Infinity;
    for (let i = 0; i < 2; ++i) {
      const t0 = performance.now();
      // A new seed each time: the session caches a segment's parts for an unchanged style.
      session.apply([{ segment: 0, pattern, seed: 1000 + i }]).delete();
      wasm = Math.min(wasm, (performance.now() - t0) / 1000);
    }
    const row = { segment: name, triangles: native.segment_triangles, primitive: analysis.primitive, pattern, parts: native.parts,
      native_s: native.seconds, wasm_s: wasm, silhouette_f1: native.silhouette_f1, silhouette_f1_min: native.silhouette_f1_min,
      outside: native.outside };
    if (args.includes('--print')) {
      const t0 = performance.now();
      try {
        const out = JSON.parse(execFileSync(cli, ['stylize', file, '-o', join(work, `${name}-${pattern}-print.glb`), '--segment', '0',
          '--pattern', pattern, '--stl', join(work, `${name}-${pattern}.stl`)], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] }));
        const { closed, manifold, self_intersecting, printable, triangles } = out.print;
        row.print = { seconds: (performance.now() - t0) / 1000, closed, manifold, self_intersecting, printable, triangles };
      } catch (e) {
        row.print = { seconds: (performance.now() - t0) / 1000, error: String(e.stderr || e.message).trim().split('\n').pop() };
      }
    }
    results.push(row);
    process.stderr.write(`stylize_bench: ${name} ${pattern}: ${row.parts} parts, native ${row.native_s.toFixed(3)} s, wasm ${wasm.toFixed(3)} s,` +
      ` F1 ${row.silhouette_f1.toFixed(3)} (worst ${row.silhouette_f1_min.toFixed(3)}), outside ${row.outside.toExponential(1)}` +
      (row.print ? `, print ${row.print.seconds.toFixed(2)} s ${row.print.error || JSON.stringify(row.print)}` : '') + '\n');
  }
  session.delete();
  mesh.delete();
}
const text = JSON.stringify({ results }, null, 2);
if (outIndex >= 0) {
  writeFileSync(`${args[outIndex + 1]}.tmp`, text);
  renameSync(`${args[outIndex + 1]}.tmp`, args[outIndex + 1]);
}
console.log(text);
