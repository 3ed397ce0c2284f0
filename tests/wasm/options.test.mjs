// The JS API's options through the core's option codec: one schema per module (names, defaults,
// ranges), and the same refusals as the CLI: unknown keys, NaN and infinities, values out of range,
// each by the option's name.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { cpSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { loadFormwerk, root } from './module.mjs';

let fw;

before(async () => {
  fw = await loadFormwerk();
});

test('optionsSchema: every module declares its options once, with defaults inside their ranges', () => {
  const schema = fw.optionsSchema();
  for (const name of ['read', 'tetrahedralize', 'lod', 'lodChain', 'lodEvaluate', 'gestalt', 'gestaltSketch', 'gestaltAuto', 'stylize',
    'stylizePattern', 'stylizePrint', 'stylizeFeatures', 'growth', 'growthRun', 'cracks', 'crackGeometry'])
    assert.ok(schema[name]?.options.length > 0, `schema ${name}`);
  const lod = Object.fromEntries(schema.lod.options.map((o) => [o.key, o]));
  assert.equal(lod.epsilon.default, 0.01);
  assert.equal(lod.epsilon.min, 0);
  assert.equal(lod.epsilon.minOpen, true);
  assert.deepEqual(schema.lodChain.options[0].default, [0.01, 0.025, 0.035]);
  assert.equal(schema.growthRun.options.find((o) => o.key === 'steps').max, 100000);
  for (const [name, s] of Object.entries(schema))
    for (const o of s.options) {
      assert.ok(o.help.length > 5, `${name}.${o.key} has help`);
      if (typeof o.default !== 'number') continue;
      if (o.min !== undefined) assert.ok(o.minOpen ? o.default > o.min || o.default === 0 : o.default >= o.min, `${name}.${o.key} default >= min`);
      if (o.max !== undefined) assert.ok(o.default <= o.max, `${name}.${o.key} default <= max`);
    }
  assert.deepEqual(fw.lodScreenCoverage(3).map((x) => +x.toFixed(4)), [0.4, 0.1333, 0.0444]);
  assert.throws(() => fw.lodScreenCoverage(9), /1 to 8 levels/);
  // checkOptions: the same refusals without doing any work.
  fw.checkOptions('lodChain', { levels: [0.01, 0.2] });
  assert.throws(() => fw.checkOptions('lodChain', { levels: [0.01, 5] }), /levels must be 1 to 8 numbers in \(0, 1\) unit-cube units, got 0.01,5 \(5 is out of range\)/);
  assert.throws(() => fw.checkOptions('growth', { speed: NaN }), /speed must be a finite number, got NaN/);
  assert.throws(() => fw.checkOptions('nosuch', {}), /there is no option schema 'nosuch'/);
});

test('NaN, infinities, unknown keys and negative budgets are refused by name, as the CLI refuses them', () => {
  const tree = fw.sample('tree');
  const facade = fw.sample('facade');
  try {
    assert.throws(() => fw.buildLod(tree, { epsilon: NaN }), /^Error: epsilon must be a finite number, got NaN$/);
    assert.throws(() => fw.buildLod(tree, { epsilon: Infinity }), /epsilon must be a finite number, got Infinity/);
    assert.throws(() => fw.buildLod(tree, { budget: -5 }), /budget must be a whole number in \[0, 1000000000\] triangles, got -5/);
    assert.throws(() => fw.buildLod(tree, { budget: 2.5 }), /budget must be a whole number/);
    assert.throws(() => fw.buildLod(tree, { epsillon: 0.02 }), /unknown lod option 'epsillon' \(epsilon, budget,/);
    assert.throws(() => fw.buildLod(tree, { occlusion: 'no' }), /occlusion must be true or false/);
    assert.throws(() => fw.buildLod(tree, 5), /lod options must be an object/);
    assert.throws(() => fw.stylizeSession(facade, { threshold: -1 }), /threshold must be in \(0, 1\)/);
    assert.throws(() => fw.groupElements(facade, { direction: [0, 1] }), /direction must be 3 numbers/);
    assert.throws(() => fw.groupElements(facade, { direction: [0, 0, 0] }), /direction must not be 0,0,0/);
    assert.throws(() => fw.evaluateLod(tree, tree, { views: -Infinity }), /views must be a finite number/);
    assert.throws(() => fw.tetrahedralize(fw.sample('torus'), { maxVolume: -1 }), /maxVolume must be a number >= 0/);
    assert.throws(() => fw.loadMesh(new Uint8Array(4), 'x.obj', { elements: 'nodes' }), /elements must be one of node, primitive, component/);
    const st = fw.stylizeSession(facade);
    try {
      assert.throws(() => st.apply([{ segment: 0, pattern: 'tubes', count: NaN }]), /count must be a finite number/);
      assert.throws(() => st.apply([{ segment: 0, pattern: 'tubes', radius: 1 }]), /unknown stylizePattern option 'radius'/);
      assert.throws(() => st.printable([{ segment: 0, pattern: 'tubes' }], { printSize: 0 }), /printSize must be in \(0, 1000000\] mm/);
    } finally {
      st.delete();
    }
    // undefined and null mean "not given": the default.
    const r = fw.buildLod(tree, { epsilon: undefined, budget: null, threshold: 0.7 });
    assert.ok(r.stats.triangles > 0);
    r.mesh.delete();
  } finally {
    tree.delete();
    facade.delete();
  }
});

test('growth: the step count has the CLI range; speeds outside [-1, 1] are refused by name', () => {
  const trunk = fw.sample('trunk');
  try {
    assert.throws(() => fw.growthSession(trunk, [], { speed: 2 }), /speed must be in \[-1, 1\] tenths of the diagonal per step, got 2/);
    assert.throws(() => fw.growthSession(trunk, [], { speed: NaN }), /speed must be a finite number/);
    const g = fw.growthSession(trunk, [], {});
    try {
      assert.throws(() => g.step(0), /steps must be a whole number in \[1, 100000\]/);
      assert.throws(() => g.enableCracks({ snapAngle: 4 }), /snapAngle must be in \[0, 3.14159/);
      assert.throws(() => g.enableCracks({ mapping: 'shear' }), /mapping must be one of normal, strain, tension/);
    } finally {
      g.delete();
    }
  } finally {
    trunk.delete();
  }
});

test('the .d.ts option members are the schemas: names, types, defaults and ranges (scripts/dts-options --check)', () => {
  const script = join(root, 'scripts', 'dts-options');
  const ok = spawnSync(script, ['--check'], { encoding: 'utf8' });
  assert.equal(ok.status, 0, ok.stderr);
  const lod = readFileSync(join(root, 'wasm_bindings', 'js', 'lod.d.ts'), 'utf8');
  assert.match(lod, /epsilon\?: number;/);
  assert.match(lod, /in \(0, 1\) unit-cube units; default 0\.01\./);
  // A default edited by hand in a declaration is found.
  const dir = mkdtempSync(join(tmpdir(), 'fw-dts-'));
  cpSync(join(root, 'wasm_bindings', 'js'), dir, { recursive: true });
  writeFileSync(join(dir, 'lod.d.ts'), lod.replace('default 0.01.', 'default 0.02.'));
  const bad = spawnSync(script, ['--check'], { encoding: 'utf8', env: { ...process.env, FORMWERK_DTS_DIR: dir } });
  assert.equal(bad.status, 1);
  assert.match(bad.stderr, /lod\.d\.ts differs from the option schemas/);
});
