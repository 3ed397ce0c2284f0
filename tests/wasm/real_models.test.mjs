// Real models (tests/data/real/manifest.json) through the wasm build under Node: the same elements
// and triangles as natively, the compressed variants (Draco, meshopt, quantized) read to the same
// geometry as their originals, and files that come with a model passed as `files`.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync, statSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { loadFormwerk, root } from './module.mjs';

const manifest = JSON.parse(readFileSync(join(root, 'tests/data/real/manifest.json'), 'utf8'));
let fw;

before(async () => {
  fw = await loadFormwerk();
});

// A model and, as a browser user would drop them, the other files of its folder.
function load(relative, options = {}) {
  const file = join(root, relative);
  const files = {};
  // Only formats that refer to other files need them.
  if (/\.(gltf|obj)$/i.test(file)) for (const name of readdirSync(dirname(file))) {
    const p = join(dirname(file), name);
    if (p !== file && statSync(p).isFile() && statSync(p).size < 64 << 20) files[name] = readFileSync(p);
  }
  return fw.loadMesh(readFileSync(file), relative.split('/').pop(), { files, ...options });
}

// Largest distance from a vertex of `a` to the nearest vertex of `b`, on a hash grid.
function vertexDistance(a, b, cell) {
  const grid = new Map();
  const key = (x, y, z) => `${x},${y},${z}`;
  for (let i = 0; i < b.length; i += 3) {
    const k = key(Math.floor(b[i] / cell), Math.floor(b[i + 1] / cell), Math.floor(b[i + 2] / cell));
    if (!grid.has(k)) grid.set(k, []);
    grid.get(k).push(i);
  }
  let worst = 0;
  for (let i = 0; i < a.length; i += 3) {
    const cx = Math.floor(a[i] / cell), cy = Math.floor(a[i + 1] / cell), cz = Math.floor(a[i + 2] / cell);
    let best = Infinity;
    for (let dx = -1; dx <= 1; ++dx) for (let dy = -1; dy <= 1; ++dy) for (let dz = -1; dz <= 1; ++dz)
      for (const j of grid.get(key(cx + dx, cy + dy, cz + dz)) ?? [])
        best = Math.min(best, Math.hypot(a[i] - b[j], a[i + 1] - b[j + 1], a[i + 2] - b[j + 2]));
    worst = Math.max(worst, best);
  }
  return worst;
}

test('every real model reads in wasm with the elements and triangles a person counts', () => {
  for (const m of manifest.models) {
    const mesh = load(m.file);
    const info = mesh.info();
    assert.equal(info.elements.length, m.elements, m.id);
    assert.equal(info.triangles, m.triangles, m.id);
    if (m.primitives) {
      const p = load(m.file, { elements: 'primitive' });
      assert.equal(p.info().elements.length, m.primitives, m.id);
      p.delete();
    }
    mesh.delete();
  }
});

test('compressed variants read in wasm to the geometry of their originals', () => {
  let variants = 0;
  for (const m of manifest.models) {
    if (!m.variants) continue;
    const original = load(m.file);
    const og = original.geometry();
    const diagonal = original.info().bounds.diagonal;
    for (const v of m.variants) {
      const c = fw.loadMesh(readFileSync(join(root, 'build/corpus', `${m.id}.${v}.glb`)), `${m.id}.${v}.glb`);
      const cg = c.geometry();
      assert.deepEqual([...cg.elementNames].sort(), [...og.elementNames].sort(), `${m.id} ${v}`);
      // Within quantisation, both ways (vertices; Draco drops degenerate triangles and their vertices).
      const cell = 2e-4 * diagonal;
      assert.ok(vertexDistance(cg.positions, og.positions, cell) < cell, `${m.id} ${v}: a vertex moved`);
      if (v !== 'draco') assert.equal(c.triangleCount, original.triangleCount, `${m.id} ${v}`);
      c.delete();
      ++variants;
    }
    original.delete();
  }
  assert.ok(variants >= 15, `${variants} variants`);
});

test('loadMesh options: files, elements, and readable errors for bad ones', () => {
  const truck = '.deps/draco-src/testdata/CesiumMilkTruck/glTF/CesiumMilkTruck.gltf';
  const info = load(truck).info();
  assert.equal(info.elements.length, 3);
  assert.ok(info.textures >= 1, 'the texture came with the files');
  assert.deepEqual(info.warnings, []);
  const alone = readFileSync(join(root, truck));
  assert.throws(() => fw.loadMesh(alone, 'CesiumMilkTruck.gltf'), /CesiumMilkTruck0\.bin' was not given with the model/);
  assert.throws(() => fw.loadMesh(alone, 'x.gltf', { elements: 'object' }), /elements must be one of node, primitive, component, got 'object'/);
  assert.throws(() => fw.loadMesh(alone, 'x.gltf', { element: 'node' }), /unknown loadMesh option 'element'/);
  const house = fw.loadMesh(readFileSync(join(root, 'build/corpus/fzk-haus.glb')), 'fzk-haus.glb');
  const door = house.info().elements.find((e) => e.name.startsWith('IfcDoor_Haustuer'));
  assert.match(door.path, /IfcBuildingStorey_0\.Erdgeschoss/);
  assert.ok(door.materials.length >= 2);
  house.delete();
});
