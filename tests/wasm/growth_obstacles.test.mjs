// The Growth tab's obstacles (web/worker/obstacles.js: box, cylinder, sign plate on a post, fence) beside
// the trunk sample, in both wasm builds: the single-threaded one that pages without COOP/COEP get
// (where the sign once ended in "memory access out of bounds") and the threaded one. TetGen's boundary
// recovery failed an internal assertion on the sign; the complex now remeshes the obstacle at another
// length and tetrahedralizes again.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { loadFormwerk, root } from './module.mjs';
import { obstacleObj } from '../../web/worker/obstacles.js';

const builds = { single: join(root, 'build', 'wasm') };
if (process.env.FORMWERK_WASM_THREADS !== 'OFF') builds.threaded = join(root, 'build', 'wasm-threads');
const fws = {};

before(async () => {
  for (const [name, dir] of Object.entries(builds)) {
    assert.ok(existsSync(join(dir, 'formwerk.wasm')), `${dir} is missing: run scripts/build`);
    fws[name] = await loadFormwerk(dir);
  }
});

for (const name of Object.keys(builds))
  test(`${name}-threaded build: the trunk grows against each of the tab's obstacles`, () => {
    const fw = fws[name];
    const trunk = fw.sample('trunk');
    try {
      for (const kind of ['sign', 'fence', 'box', 'cylinder']) {
        const obstacle = fw.loadMesh(obstacleObj(trunk, { kind }), 'obstacle.obj');
        try {
          const g = fw.growthSession(trunk, [obstacle], {});
          try {
            const first = g.step(1);
            const st = g.step(4);
            assert.equal(st.step, 5, kind);
            assert.equal(st.inverted_tets, 0, kind);
            assert.ok(st.volume > first.volume, `${kind}: the wood grows`);
            const check = g.check();
            assert.ok(check.ok, `${kind}: ${check.message}`);
            const embedded = g.obstacles();
            assert.ok(embedded.triangleCount >= obstacle.triangleCount, `${kind}: the obstacle is in the complex`);
            embedded.delete();
          } finally {
            g.delete();
          }
        } finally {
          obstacle.delete();
        }
      }
    } finally {
      trunk.delete();
    }
  });
