// The threaded wasm build (build/wasm-threads: pthreads on workers, for cross-origin isolated
// pages) against the single-threaded one under Node: as many threads as the machine has (at most
// 16), and the same results, byte for byte, from the parallel loops (LoD building and evaluation).
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { cpus } from 'node:os';
import { join } from 'node:path';
import { loadFormwerk, root } from './module.mjs';
const skip = process.env.FORMWERK_WASM_THREADS === 'OFF' ? 'FORMWERK_WASM_THREADS=OFF: the threaded build was skipped' : false;
let single, threaded;


before(async () => {
  if (skip) return;
  const dir = join(root, 'build', 'wasm-threads');
  assert.ok(existsSync(join(dir, 'formwerk.worker.cjs')), 'build/wasm-threads is missing: run scripts/build');
  single = await loadFormwerk(join(root, 'build', 'wasm'));
  threaded = await loadFormwerk(dir);
});

test('the threaded build runs on every hardware thread (at most 16), the other on one', { skip }, () => {
  assert.equal(single.threads, 1);
  assert.equal(threaded.threads, Math.min(16, cpus().length));
});

test('LoD levels, their chain and their evaluation are identical with threads and without', { skip }, () => {
  const out = [];
  for (const fw of [single, threaded]) {
    const tree = fw.sample('tree');
    const levels = [];
    try {
      const stats = [];
      for (const epsilon of [0.01, 0.035]) {
        const r = fw.buildLod(tree, { epsilon });
        levels.push(r.mesh);
        delete r.stats.seconds;
        delete r.stats.bake_seconds;
        stats.push(r.stats);
      }
      const evaluation = fw.evaluateLod(tree, levels[1], { views: 8, resolution: 96 });
      out.push({ stats, evaluation, chain: fw.lodChainGLB(levels, [0.4, 0.1]) });
    } finally {
      for (const l of levels) l.delete();
      tree.delete();
    }
  }
  assert.ok(out[0].stats[1].billboards > 0);
  assert.deepEqual(out[1].stats, out[0].stats);
  assert.deepEqual(out[1].evaluation, out[0].evaluation);
  assert.ok(Buffer.from(out[1].chain).equals(Buffer.from(out[0].chain)), 'the GLB chains differ');
});

test('bad options give readable Errors in the threaded build', { skip }, () => {
  const tree = threaded.sample('tree');
  try {
    assert.throws(() => threaded.buildLod(tree, { epsilon: -1 }), (e) => e instanceof Error && /epsilon/i.test(e.message));
  } finally {
    tree.delete();
  }
});
