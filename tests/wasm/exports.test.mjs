// Exports near the memory limit: a wasm build with a 64 MB heap (build/wasm/formwerk-small-heap.mjs,
// the raw Embind module) writes ever larger meshes as OBJ and GLB until memory runs out. Every
// export that returns must be whole; the one that cannot be made must throw an Error, never return
// a file cut short (as OBJ and GLB exports once did at 32 MB and 16 MB).
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { loadRawModule } from './module.mjs';

let mod;

before(async () => {
  mod = await loadRawModule('formwerk-small-heap');
});

// An n x n grid of quads as OBJ text.
function gridObj(n) {
  const lines = [];
  for (let y = 0; y <= n; ++y) for (let x = 0; x <= n; ++x) lines.push(`v ${x} ${y} ${(x * y) % 7}`);
  for (let y = 0; y < n; ++y)
    for (let x = 0; x < n; ++x) {
      const a = y * (n + 1) + x + 1;
      lines.push(`f ${a} ${a + 1} ${a + n + 2} ${a + n + 1}`);
    }
  return new TextEncoder().encode(lines.join('\n') + '\n');
}

for (const format of ['obj', 'glb']) {
  test(`${format.toUpperCase()} exports near the heap limit are whole or an Error`, () => {
    const grid = mod.loadMesh(gridObj(150), 'grid.obj', JSON.stringify({ elements: 'node' }), undefined);
    const base = grid.triangles().slice();
    let failed = null, largest = 0;
    for (let copies = 1; copies <= 64 && !failed; copies *= 2) {
      const indices = new Uint32Array(base.length * copies);
      for (let k = 0; k < copies; ++k) indices.set(base, k * base.length);
      let big;
      try {
        big = grid.withTriangles(indices);
      } catch (e) {
        failed = e;  // no room for the mesh itself: also an Error, not a crash
        break;
      }
      const triangles = big.triangleCount();
      try {
        const bytes = big.toFormat(`big.${format}`).slice();
        if (format === 'obj') {
          const text = new TextDecoder().decode(bytes);
          assert.ok(text.endsWith('\n'), `${triangles} triangles: the OBJ ends mid-line`);
          assert.equal(text.split('\nf ').length - 1, triangles, `${triangles} triangles: faces missing`);
        } else {
          const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
          assert.equal(view.getUint32(8, true), bytes.length, `${triangles} triangles: the GLB is not whole`);
        }
        largest = triangles;
      } catch (e) {
        assert.ok(e instanceof Error, `${triangles} triangles: ${e}`);
        failed = e;
      } finally {
        big.delete();
      }
    }
    grid.delete();
    assert.ok(failed, `no export ran out of memory up to ${largest} triangles: the test does not reach the limit`);
    assert.match(failed.message, /out of memory|too large/);
    assert.ok(largest > 0, 'the smallest export should fit in 64 MB');
  });
}
