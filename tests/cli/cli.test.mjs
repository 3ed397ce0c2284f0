// CLI tests: run build/native/bin/formwerk as a user would and check JSON, files and exit codes.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, readFileSync, existsSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(fileURLToPath(new URL('../..', import.meta.url)));
const bin = join(root, 'build', 'native', 'bin', 'formwerk');
const dir = mkdtempSync(join(tmpdir(), 'formwerk-cli-'));

function run(...args) {
  const r = spawnSync(bin, args, { encoding: 'utf8', timeout: 120000 });
  return { code: r.status, out: r.stdout, err: r.stderr, signal: r.signal };
}
function json(...args) {
  const r = run(...args);
  assert.equal(r.code, 0, `formwerk ${args.join(' ')} failed: ${r.err}`);
  return JSON.parse(r.out);
}
// A JSON Lines file as an array (every line must parse).
function jsonLines(path) {
  const text = readFileSync(path, 'utf8');
  assert.ok(text.endsWith('\n'), 'the last line is whole');
  return text.trimEnd().split('\n').map((l) => JSON.parse(l));
}
function file(name, content) {
  const p = join(dir, name);
  writeFileSync(p, content);
  return p;
}

const OBJ_GROUPS = 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\ng base\nf 1 2 3\nf 1 3 4\ng apex\nf 1 2 5\n';

test('--help lists the subcommands and exits 0', () => {
  const r = run('--help');
  assert.equal(r.code, 0);
  for (const c of ['info', 'convert', 'tetra', 'sample']) assert.match(r.out, new RegExp(`formwerk ${c}`));
});

test('info reports an OBJ with groups by element name', () => {
  const j = json('info', file('groups.obj', OBJ_GROUPS));
  assert.equal(j.vertices, 5);
  assert.equal(j.triangles, 3);
  assert.deepEqual(j.elements.map((e) => [e.name, e.triangles]), [['base', 2], ['apex', 1]]);
  assert.equal(j.closed, false);
  assert.equal(j.manifold, true);
  assert.deepEqual(j.bounds.min, [0, 0, 0]);
  assert.deepEqual(j.bounds.max, [1, 1, 1]);
});

test('info reads every format; a multi-node GLB reports its nodes as elements', () => {
  const temple = join(dir, 'temple.glb');
  assert.equal(run('sample', 'temple', '-o', temple).code, 0);
  const t = json('info', temple);
  assert.equal(t.elements.length, 20);
  assert.ok(t.elements.some((e) => e.name === 'column_7'));
  assert.ok(t.elements.some((e) => e.name === 'roof'));
  for (const ext of ['obj', 'stl', 'gltf']) {
    const out = join(dir, `temple.${ext}`);
    assert.equal(run('convert', temple, out).code, 0, ext);
    const j = json('info', out);
    assert.equal(j.triangles, t.triangles, ext);
    if (ext !== 'stl') assert.deepEqual(j.elements.map((e) => e.name), t.elements.map((e) => e.name), ext);
  }
  const ply = file('tri.ply', 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n' +
    'element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n');
  assert.equal(json('info', ply).triangles, 1);
  const off = file('tri.off', 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n');
  assert.equal(json('info', off).triangles, 1);
});

test('a .gltf with an external buffer file is read from disk', () => {
  const bin = Buffer.alloc(48);
  [0, 0, 0, 2, 0, 0, 0, 2, 0].forEach((v, i) => bin.writeFloatLE(v, 4 * i));
  [0, 1, 2].forEach((v, i) => bin.writeUInt32LE(v, 36 + 4 * i));
  writeFileSync(join(dir, 'external.bin'), bin);
  const gltf = file('external.gltf', JSON.stringify({
    asset: { version: '2.0' }, scene: 0, scenes: [{ nodes: [0] }], nodes: [{ name: 'tri', mesh: 0 }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 }, indices: 1 }] }],
    buffers: [{ byteLength: 48, uri: 'external.bin' }],
    bufferViews: [{ buffer: 0, byteOffset: 0, byteLength: 36 }, { buffer: 0, byteOffset: 36, byteLength: 12 }],
    accessors: [{ bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [2, 2, 0] },
      { bufferView: 1, componentType: 5125, count: 3, type: 'SCALAR' }],
  }));
  const j = json('info', gltf);
  assert.deepEqual(j.elements.map((e) => e.name), ['tri']);
  assert.deepEqual(j.bounds.max, [2, 2, 0]);
});

test('convert can repair, segment and normalise', () => {
  // Two disjoint triangles and a duplicate of the first.
  const src = file('soup.obj', 'v 0 0 0\nv 4 0 0\nv 0 2 0\nv 10 0 0\nv 11 0 0\nv 10 1 0\nf 1 2 3\nf 4 5 6\nf 3 2 1\n');
  const out = join(dir, 'soup.glb');
  assert.equal(run('convert', src, out, '--repair', '--segment', '--normalize').code, 0);
  const j = json('info', out);
  assert.equal(j.triangles, 2);
  assert.deepEqual(j.elements.map((e) => e.name), ['component_0', 'component_1']);
  assert.ok(Math.abs(j.bounds.max[0] - 1) < 1e-6 && Math.abs(j.bounds.min[0]) < 1e-6);
});

test('tetra reports points, tets and the minimum dihedral angle, and writes outputs', () => {
  const torus = join(dir, 'torus.obj');
  assert.equal(run('sample', 'torus', '-o', torus).code, 0);
  const j = json('tetra', torus, '--quality', '1.5', '-o', join(dir, 'torus.vtk'));
  assert.ok(j.tets > 1000);
  assert.ok(j.points >= 2048);
  assert.ok(j.min_dihedral_deg > 0 && j.min_dihedral_deg < 70.6);
  assert.ok(Math.abs(j.volume - 2.4) < 0.05, `volume ${j.volume}`);
  const vtk = readFileSync(join(dir, 'torus.vtk'), 'utf8');
  assert.match(vtk, new RegExp(`CELLS ${j.tets} ${5 * j.tets}`));
  const s = json('tetra', torus, '--max-volume', '0.01', '-o', join(dir, 'torus-boundary.glb'));
  assert.ok(s.tets >= 240, 'max volume 0.01 needs at least volume / 0.01 tets');
  assert.equal(json('info', join(dir, 'torus-boundary.glb')).closed, true);
});

test('lod-eval scores a model against itself perfectly and opaque leaf cards lower', () => {
  const tree = join(dir, 'tree.glb');
  assert.equal(run('sample', 'tree', '-o', tree).code, 0);
  const same = json('lod-eval', tree, tree, '--resolution', '64', '--views', '12', '--json');
  assert.equal(same.views.views, 12);
  assert.equal(same.views.f1.min, 1);
  assert.equal(same.views.per_view.length, 12);
  assert.equal(same.close_up.f1.mean, 1);
  // The same tree without leaf textures (STL keeps no materials): opaque leaf cards cover too much.
  const opaque = join(dir, 'tree.stl');
  assert.equal(run('convert', tree, opaque).code, 0);
  const j = json('lod-eval', tree, opaque, '--resolution', '96', '--views', '10', '--json');
  assert.ok(j.views.recall.mean > 0.99);
  assert.ok(j.views.precision.mean < 0.97);
  assert.ok(j.views.coverage_error.mean > 0.02);
  const poly = json('lod-eval', tree, opaque, '--resolution', '96', '--views', '10', '--mode', 'poly', '--json');
  assert.ok(poly.views.f1.min > 0.999, 'in polygon mode both are the same opaque geometry');
  const text = run('lod-eval', tree, tree, '--resolution', '32', '--views', '4');
  assert.equal(text.code, 0);
  assert.match(text.out, /F1: mean 1\.0000/);
});

test('FORMWERK_THREADS: one thread gives the same LoD bytes as all; a bad value is refused; --influence-radius', () => {
  const tree = join(dir, 'threads-tree.glb');
  assert.equal(run('sample', 'tree', '--leaves', '3000', '-o', tree).code, 0);
  const withEnv = (value, ...args) => {
    const r = spawnSync(bin, args, { encoding: 'utf8', timeout: 120000, env: { ...process.env, FORMWERK_THREADS: value } });
    return { code: r.status, out: r.stdout, err: r.stderr };
  };
  const outs = {};
  for (const n of ['1', '3']) {
    const out = join(dir, `threads-${n}`);
    const r = withEnv(n, 'lod', tree, '-o', out, '--levels', '0.01,0.035');
    assert.equal(r.code, 0, r.err);
    outs[n] = out;
  }
  for (const f of ['lod1.glb', 'lod2.glb', 'chain.glb'])
    assert.ok(readFileSync(join(outs['1'], f)).equals(readFileSync(join(outs['3'], f))), `${f} differs between 1 and 3 threads`);
  // The metaball influence radius (a user parameter in the thesis): a crown-sized one changes the
  // occlusion and so the level; 0 is refused.
  const level = (r) => json('lod', tree, '-o', join(dir, `radius-${r}`), '--levels', '0.025', '--influence-radius', r).levels[0].stats;
  assert.notDeepEqual(level('0.3').triangles, level('0.01').triangles);
  const zero = run('lod', tree, '-o', join(dir, 'radius-0'), '--influence-radius', '0');
  assert.equal(zero.code, 2);
  assert.match(zero.err, /--influence-radius must be in \(0, 1\)/);
  for (const bad of ['0', 'many', '-1', '5000']) {
    const r = withEnv(bad, 'info', tree);
    assert.equal(r.code, 2, `FORMWERK_THREADS=${bad}`);
    assert.match(r.err, /FORMWERK_THREADS must be a whole number from 1 to 1024/);
  }
});

test('lod writes one GLB per level and a report; a budget gives one level within it', () => {
  const tree = join(dir, 'tree.glb');
  assert.equal(run('sample', 'tree', '-o', tree).code, 0);
  const out = join(dir, 'lods');
  const report = json('lod', tree, '-o', out);
  assert.equal(report.levels.length, 3);
  const tris = report.levels.map((l) => l.stats.triangles);
  assert.ok(tris[0] > tris[1] && tris[1] > tris[2], `triangles ${tris}`);
  assert.ok(tris[2] < report.input.triangles / 2);
  for (const [i, l] of report.levels.entries()) {
    assert.equal(l.file, `lod${i + 1}.glb`);
    const info = json('info', join(out, l.file));
    assert.equal(info.triangles, l.stats.triangles);
    assert.ok(l.stats.billboards > 0);
    // The sample's leaves are copies of a few leaf cards, each shape treated once.
    assert.ok(l.stats.leaves > 100 && l.stats.leaf_prototypes >= 1 && l.stats.leaf_prototypes < l.stats.leaves / 5,
      `${l.stats.leaf_prototypes} prototypes of ${l.stats.leaves} leaves`);
    assert.ok(l.stats.atlas.width * l.stats.atlas.height <= 1 << 20);
  }
  assert.deepEqual(JSON.parse(readFileSync(join(out, 'report.json'), 'utf8')), report);
  assert.equal(report.chain, 'chain.glb');
  const chain = readFileSync(join(out, 'chain.glb'));
  assert.ok(chain.includes('"MSFT_lod"') && chain.includes('"MSFT_screencoverage"'));
  assert.equal(json('info', join(out, 'chain.glb')).triangles, tris[0]);
  const scored = json('lod-eval', tree, join(out, 'lod3.glb'), '--resolution', '128', '--views', '12', '--json');
  assert.ok(scored.views.f1.mean > 0.85, `F1 ${scored.views.f1.mean}`);
  const evaluated = json('lod', tree, '-o', join(dir, 'evaluated'), '--levels', '0.03,0.05', '--evaluate');
  const [e1, e2] = evaluated.levels.map((l) => l.evaluation);
  assert.equal(e1.views, 40);
  assert.ok(e1.f1_mean > 0.85 && e1.f1_worst <= e1.f1_median && e1.f1_q1 <= e1.f1_q3);
  assert.ok(e1.coverage_error >= 0 && e1.close_up_f1 > 0.5);
  assert.equal(e1.popping_f1, undefined);
  assert.ok(e2.popping_f1 > 0.8, 'consecutive levels look alike');
  const budget = json('lod', tree, '-o', join(dir, 'budget'), '--budget', '600', '--no-occlusion');
  assert.equal(budget.levels.length, 1);
  assert.ok(budget.levels[0].stats.triangles <= 600);
  // The kept wood is simplified within a fraction of epsilon (default half); 0 keeps it as it is.
  const kept = json('lod', tree, '-o', join(dir, 'kept'), '--epsilon', '0.035', '--wood-error', '0');
  const simple = json('lod', tree, '-o', join(dir, 'simple'), '--epsilon', '0.035');
  const [k, s] = [kept.levels[0].stats, simple.levels[0].stats];
  assert.ok(s.wood_triangles < k.wood_triangles / 2, `wood ${s.wood_triangles} of ${k.wood_triangles}`);
  assert.equal(k.triangles - k.wood_triangles, s.triangles - s.wood_triangles);
});

test('tree samples take generator options; baselines and several models in one lod-eval', () => {
  const a = join(dir, 'seeded-a.glb'), b = join(dir, 'seeded-b.glb'), c = join(dir, 'seeded-c.glb');
  run('sample', 'tree', '--seed', '7', '--leaves', '600', '-o', a);
  run('sample', 'tree', '--seed', '7', '--leaves', '600', '-o', b);
  run('sample', 'conifer', '--seed', '8', '--leaves', '600', '--depth', '2', '-o', c);
  assert.deepEqual(readFileSync(a), readFileSync(b));
  const info = json('info', a);
  assert.ok(info.triangles > 1200 && info.triangles < 20000, `${info.triangles}`);
  assert.notDeepEqual(json('info', c).bounds, info.bounds);
  const cross = json('lod-baseline', a, '-o', join(dir, 'cross.glb'), '--method', 'cross3-top');
  assert.equal(cross.triangles, 8);
  const km = json('lod-baseline', a, '-o', join(dir, 'km.glb'), '--method', 'kmeans', '--budget', '40');
  assert.ok(km.triangles <= 40 && km.triangles >= 20, `${km.triangles}`);
  const both = json('lod-eval', a, join(dir, 'cross.glb'), join(dir, 'km.glb'), '--resolution', '64', '--views', '6',
    '--no-close-up', '--json');
  assert.equal(both.length, 2);
  assert.equal(both[1].simplified_triangles, km.triangles);
  assert.equal(both[0].views.per_view.length, 6);
  assert.equal(both[0].close_up, undefined);
  const single = json('lod-eval', a, join(dir, 'km.glb'), '--resolution', '64', '--views', '6', '--no-close-up', '--json');
  assert.equal(single.views.f1.mean, both[1].views.f1.mean);  // the shared reference renders change nothing
  for (const args of [['lod-baseline', a, '-o', join(dir, 'x.glb'), '--method', 'voxels'],
    ['lod-baseline', a, '-o', join(dir, 'x.glb'), '--method', 'kmeans', '--budget', '1'],
    ['sample', 'torus', '--seed', '3', '-o', join(dir, 'x.glb')],
    ['sample', 'tree', '--leaves', '-5', '-o', join(dir, 'x.glb')],
    ['sample', 'tree', '--depth', '9', '-o', join(dir, 'x.glb')]]) {
    const r = run(...args);
    assert.equal(r.code, 2, `formwerk ${args.join(' ')} exited ${r.code}: ${r.err}`);
    assert.match(r.err, /^formwerk: /);
  }
  assert.equal(existsSync(join(dir, 'x.glb')), false);
});

test('gestalt groups the facade sample: the windows together, wall and cornice alone', () => {
  const facade = join(dir, 'facade.glb');
  assert.equal(run('sample', 'facade', '-o', facade).code, 0);
  const out = join(dir, 'facade-groups.json');
  const summary = json('gestalt', facade, '--groups-json', out);
  const g = JSON.parse(readFileSync(out, 'utf8'));
  assert.equal(summary.elements, g.elements.length);
  assert.equal(summary.groups, g.groups.length);
  const names = g.elements.map((e) => e.name);
  // Every element in exactly one group; ids follow the input's element order.
  const count = new Array(names.length).fill(0);
  for (const grp of g.groups) for (const m of grp.members) count[m] += 1;
  assert.deepEqual(count, new Array(names.length).fill(1));
  g.elements.forEach((e, i) => assert.equal(e.id, i));
  const windows = names.flatMap((n, i) => (n.startsWith('window') ? [i] : []));
  assert.ok(windows.length >= 12);
  const groupOf = (id) => g.groups.find((grp) => grp.members.includes(id));
  for (const w of windows) assert.ok(!groupOf(w).members.some((m) => !names[m].startsWith('window')), 'windows only with windows');
  assert.equal(groupOf(names.indexOf('wall')).members.length, 1);
  // (similarity groups of the same members as a grid or row give way to it; other scenes have them)
  for (const type of ['proximity', 'regularity']) assert.ok(g.candidates.some((c) => c.type === type), type);
  assert.ok(Number.isFinite(g.energy));
  // To stdout without --groups-json, and the same result.
  const again = json('gestalt', facade);
  assert.deepEqual(again.groups, g.groups);
  // The 6 x 4 window grid is one group of two row families: a grid candidate with its rows, and
  // summarising it keeps 3 exemplars in each of its 4 rows.
  const grid = g.groups.find((grp) => grp.grid);
  assert.ok(grid, JSON.stringify(g.groups.map((x) => [x.type, x.members.length])));
  assert.equal(grid.type, 'regularity');
  assert.deepEqual(grid.grid, { rows: 4, columns: 6 });
  assert.deepEqual(g.candidates[grid.candidate].rows.map((r) => r.length), [6, 6, 6, 6]);
  const sum = json('abstract', facade, '--group', `${grid.id}`, '--operator', 'summarize', '--count', '3', '-o', join(dir, 'facade-sum.glb'));
  assert.equal(sum.elements_after, names.length - 24 + 12);
});

test('gestalt-scene writes a scene with ground truth that gestalt --truth scores', () => {
  const scene = join(dir, 'stair.glb');
  const truth = join(dir, 'stair-truth.json');
  const made = json('gestalt-scene', 'spiral_stair', '-o', scene, '--truth', truth, '--jitter', '0.05', '--drop', '0.1');
  const t = JSON.parse(readFileSync(truth, 'utf8'));
  assert.equal(t.groups.length, made.truth_groups);
  assert.deepEqual(t.groups.map((g) => g.name), ['post', 'steps', 'balusters']);
  const r = json('gestalt', scene, '--truth', truth, '--groups-json', join(dir, 'stair-groups.json'));
  assert.ok(r.accuracy.truth_f1 >= 0.8, JSON.stringify(r.accuracy));
  assert.equal(r.elements, made.elements);
  const written = JSON.parse(readFileSync(join(dir, 'stair-groups.json'), 'utf8'));
  assert.deepEqual(written.accuracy, r.accuracy);
});

test('abstract embraces or summarises a group that gestalt finds', () => {
  const scene = join(dir, 'stair2.glb');
  assert.equal(run('gestalt-scene', 'spiral_stair', '-o', scene).code, 0);
  const g = json('gestalt', scene);
  const regular = g.groups.find((grp) => grp.type === 'regularity' && grp.members.length === 24);
  assert.ok(regular, JSON.stringify(g.groups.map((x) => [x.type, x.members.length])));
  const summary = json('abstract', scene, '--group', `${regular.id}`, '--operator', 'summarize', '--count', '8', '-o', join(dir, 'stair-sum.glb'));
  assert.equal(summary.elements_after, g.elements.length - 24 + 8);
  const info = json('info', join(dir, 'stair-sum.glb'));
  assert.equal(info.elements.length, summary.elements_after);
  const hull = json('abstract', scene, '--group', `${regular.id}`, '--operator', 'hull', '-o', join(dir, 'stair-hull.glb'));
  assert.equal(hull.elements_after, g.elements.length - 24 + 1);
  assert.equal(json('info', join(dir, 'stair-hull.glb')).elements.at(-1).name, 'embraced');
  const single = g.groups.find((grp) => grp.members.length === 1);
  const bad = run('abstract', scene, '--group', `${single.id}`, '--operator', 'summarize', '-o', join(dir, 'x.glb'));
  assert.equal(bad.code, 2);
  assert.match(bad.err, /not a whole regularity group/);
});

// A sketch over the facade's third window row (y 7..8.6, x 0..11), drawn in an orthographic
// front view 16 units tall on an 800 x 600 canvas.
function facadeSketch(strokes) {
  return JSON.stringify({ width: 800, height: 600,
    camera: { eye: [5.5, 7, 40], target: [5.5, 7, 0], up: [0, 1, 0], height_world: 16 }, strokes });
}
const px = (x, y, t) => [(x - 5.5) / (16 * 800 / 600) * 800 + 400, 300 - (y - 7) / 16 * 600, t];
function loopStroke(x0, y0, x1, y1, t0) {
  const c = [[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]], points = [];
  for (let i = 0; i < 4; ++i)
    for (let k = 0; k < 10; ++k)
      points.push(px(c[i][0] + k / 10 * (c[i + 1][0] - c[i][0]), c[i][1] + k / 10 * (c[i + 1][1] - c[i][1]), t0 + (10 * i + k) * 0.02));
  points.push(px(x0, y0, t0 + 0.8));
  return { points };
}
const lineStroke = (x, t0) => ({ points: Array.from({ length: 11 }, (_, k) => px(x, 7.2 + 0.12 * k, t0 + 0.03 * k)) });

test('abstract --sketch: a closed stroke embraces the window row, single strokes summarise it, both substitute a base shape', () => {
  const scene = join(dir, 'facade-sketch.glb');
  assert.equal(run('gestalt-scene', 'facade', '-o', scene).code, 0);
  const cases = [
    ['closed', [loopStroke(-0.3, 6.8, 11.3, 8.8, 0)], 'embrace', 26 - 6 + 1],
    ['lines', [0.5, 6.5, 10.5].map((x, i) => lineStroke(x, 2 * i)), 'summarize', 26 - 6 + 3],
    ['both', [loopStroke(-0.3, 6.8, 11.3, 8.8, 0), ...[0.5, 6.5, 10.5].map((x, i) => lineStroke(x, 3 + 2 * i))], 'base_shape', 26 - 6 + 1],
  ];
  for (const [name, strokes, operator, after] of cases) {
    const out = join(dir, `facade-${name}.glb`), report = join(dir, `facade-${name}.json`);
    const r = json('abstract', scene, '--sketch', file(`${name}-sketch.json`, facadeSketch(strokes)), '-o', out, '--report', report, '--gallery', '3');
    assert.equal(r.operator, operator, name);
    assert.equal(r.elements_after, after, name);
    assert.equal(json('info', out).elements.length, after, name);
    const rep = JSON.parse(readFileSync(report, 'utf8'));
    assert.deepEqual(rep.gallery[0].members.map((m) => Math.floor(m)).length, 6, name);
    assert.equal(rep.targets[0].type, 'regularity', name);
    assert.ok(rep.targets[0].f1 > 0.3 && rep.targets[0].visible > 0.9, JSON.stringify(rep.targets[0]));
    assert.equal(rep.stroke_sets.length, strokes.length);
    for (let i = 1; i < rep.gallery.length; ++i) assert.ok(existsSync(out.replace('.glb', `.alt${i + 1}.glb`)));
  }
  // --transfer repeats the closed-stroke embrace on the other complete window rows (1 and 3).
  const t = json('abstract', scene, '--sketch', file('closed-sketch.json', facadeSketch(cases[0][1])), '-o', join(dir, 'facade-transfer.glb'), '--transfer');
  assert.equal(t.copies, 2);
  assert.equal(t.elements_after, 26 - 18 + 3);
  assert.equal(json('info', join(dir, 'facade-transfer.glb')).elements.length, 26 - 18 + 3);
  // A sketch beside the model, or a broken sketch file, is a clear error.
  const beside = run('abstract', scene, '--sketch', file('beside.json', facadeSketch([loopStroke(13.5, 0, 15.5, 2, 0)])), '-o', join(dir, 'x.glb'));
  assert.equal(beside.code, 2);
  assert.match(beside.err, /covers no visible group/);
  const broken = run('abstract', scene, '--sketch', file('broken.json', '{"width": 800'), '-o', join(dir, 'x.glb'));
  assert.equal(broken.code, 2);
  assert.match(broken.err, /bad sketch/);
  // The base-shape and alpha-shape operators by group id.
  const g = json('gestalt', scene);
  const rowGroup = g.groups.find((grp) => grp.type !== 'ungrouped' && grp.members.length >= 4);
  assert.ok(rowGroup);
  const base = json('abstract', scene, '--group', `${rowGroup.id}`, '--operator', 'base', '-o', join(dir, 'facade-base.glb'));
  assert.equal(base.elements_after, 26 - rowGroup.members.length + 1);
  assert.equal(json('info', join(dir, 'facade-base.glb')).elements.at(-1).name, 'base_shape');
  const alpha = json('abstract', scene, '--group', `${rowGroup.id}`, '--operator', 'alpha', '-o', join(dir, 'facade-alpha.glb'));
  assert.equal(alpha.elements_after, 26 - rowGroup.members.length + 1);
});

test('abstract --auto reaches a target element count; --direction turns the grid into rows or columns; --view measures from a camera', () => {
  const facade = join(dir, 'facade-sample.glb');
  assert.equal(run('sample', 'facade', '-o', facade).code, 0);
  const out = join(dir, 'facade-auto.glb'), report = join(dir, 'facade-auto.json');
  const r = json('abstract', facade, '--auto', '--target-elements', '10', '-o', out, '--report', report);
  assert.equal(r.elements_before, 26);
  assert.ok(r.reached && r.elements_after <= 10, JSON.stringify(r));
  assert.equal(json('info', out).elements.length, r.elements_after);
  const steps = JSON.parse(readFileSync(report, 'utf8')).steps;
  assert.equal(steps.length, r.steps);
  assert.equal(steps.at(-1).elements_after, r.elements_after);
  // Favouring the vertical, the automatic abstraction works on columns: summarised, not embraced whole.
  const v = json('abstract', facade, '--auto', '--target-elements', '20', '--direction', '0,1,0', '-o', join(dir, 'facade-auto-v.glb'), '--report', report);
  const vsteps = JSON.parse(readFileSync(report, 'utf8')).steps;
  assert.ok(v.reached);
  assert.ok(vsteps.every((st) => st.type === 'regularity' && st.members.length === 4), JSON.stringify(vsteps));
  const sizes = (g) => g.groups.filter((x) => x.members.length > 1).map((x) => x.members.length);
  assert.deepEqual(sizes(json('gestalt', facade, '--direction', '0,1,0')), [4, 4, 4, 4, 4, 4]);
  assert.deepEqual(sizes(json('gestalt', facade, '--direction', '1,0,0')), [6, 6, 6, 6]);
  // View-dependent: from a camera that sees only the top-left window, every other window counts as hidden.
  // View-dependent: from a camera that sees only the lowest left window, the whole window group
  // hardly shows (its dominance falls), unlike over the sphere of directions.
  const cam = file('camera.json', JSON.stringify({ eye: [0.62, 0.77, 2], target: [0.62, 0.77, 0], fov: 15, aspect: 1 }));
  const dominance = (g) => g.candidates.find((c) => c.rows && c.members.length === 24).dominance;  // the window grid
  const seen = json('gestalt', facade, '--view', cam);
  assert.ok(dominance(seen) < 0.1 && dominance(json('gestalt', facade)) > 0.2, `${dominance(seen)}`);
  const badCam = run('gestalt', facade, '--view', file('bad-camera.json', '{"eye": [0, 0, 1]}'));
  assert.equal(badCam.code, 2);
  assert.match(badCam.err, /camera/);
  const region = run('abstract', facade, '--auto', '--target-elements', '3', '--region', '1,2,x', '-o', join(dir, 'x.glb'));
  assert.equal(region.code, 2);
  assert.match(region.err, /--region/);
  const dirBad = run('gestalt', facade, '--direction', '0,0,0');
  assert.equal(dirBad.code, 2);
  assert.match(dirBad.err, /--direction/);
  const noTarget = run('abstract', facade, '--auto', '-o', join(dir, 'x.glb'));
  assert.equal(noTarget.code, 2);
  assert.match(noTarget.err, /--target-elements/);
  // --keep: the window grid is summarised row by row, keeping that share of each row of 6.
  const kept = (k) => {
    json('abstract', facade, '--auto', '--target-elements', '20', '--keep', k, '-o', join(dir, 'facade-keep.glb'), '--report', report);
    return JSON.parse(readFileSync(report, 'utf8')).steps[0];
  };
  const few = kept('0.3'), many = kept('0.9');
  assert.equal(few.operator, 'summarize');
  assert.equal(few.members.length, 24);
  assert.ok(few.exemplars < many.exemplars, `${few.exemplars} ${many.exemplars}`);
  const badKeep = run('abstract', facade, '--auto', '--target-elements', '20', '--keep', '2', '-o', join(dir, 'x.glb'));
  assert.equal(badKeep.code, 2);
  assert.match(badKeep.err, /--keep must be in \(0, 1\), got 2/);
});

test('abstract --operator alpha takes the ball radius --alpha', () => {
  const stair = join(dir, 'stair-alpha.glb');
  assert.equal(run('gestalt-scene', 'spiral_stair', '-o', stair).code, 0);
  const steps = json('gestalt', stair).groups.find((g) => g.type === 'regularity' && g.members.length === 24);
  const tris = (...extra) => json('abstract', stair, '--group', `${steps.id}`, '--operator', 'alpha', ...extra, '-o', join(dir, 'stair-alpha-out.glb')).triangles;
  const tight = tris('--alpha', '0.5'), loose = tris('--alpha', '100'), fitted = tris();
  assert.notEqual(tight, loose);  // a smaller ball follows the helix more closely
  assert.ok(fitted > 0);
  const bad = run('abstract', stair, '--group', `${steps.id}`, '--operator', 'alpha', '--alpha', '-1', '-o', join(dir, 'x.glb'));
  assert.equal(bad.code, 2);
  assert.match(bad.err, /--alpha must be a number >= 0/);
});

test('bad input exits with code 2 and one line on stderr, never a crash', () => {
  const cases = [
    ['info', file('empty.obj', '')],
    ['info', file('empty.ply', '')],
    ['info', file('empty.stl', '')],
    ['info', file('empty.off', '')],
    ['info', file('empty.gltf', '')],
    ['info', file('empty.glb', '')],
    ['info', file('bad.obj', 'v 0 0 0\nf 1 2 3\n')],
    ['info', file('nan.obj', 'v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n')],
    ['info', file('bad.ply', 'ply\nformat ascii 1.0\nelement vertex 99999999999\nend_header\n')],
    ['info', file('bad.stl', 'x'.repeat(300))],
    ['info', file('bad.off', 'OFF\n1 1 0\n0 0 0\n3 0 0 5\n')],
    ['info', file('bad.gltf', '{"asset": {"version": "2.0"}, "meshes": [{}]')],
    ['info', file('bad.glb', 'glTF\u0002\u0000\u0000\u0000garbage')],
    ['info', join(dir, 'missing.obj')],
    ['info', file('model.fbx', 'x')],
    ['info'],
    ['frobnicate'],
    ['tetra', file('open.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n')],
    ['tetra', join(dir, 'torus.obj'), '--quality', '0.2'],
    ['tetra', join(dir, 'torus.obj'), '--quality', 'abc'],
    ['tetra', join(dir, 'torus.obj'), '--max-volume', '1e-15'],
    ['convert', join(dir, 'torus.obj'), join(dir, 'out.ply')],
    ['sample', 'castle', '-o', join(dir, 'castle.glb')],
    ['info', join(dir, 'torus.obj'), '--bogus'],
    ['lod-eval', join(dir, 'torus.obj')],
    ['lod', join(dir, 'torus.obj'), '-o', join(dir, 'torus-lod')],
    ['lod', join(dir, 'tree.glb'), '-o', join(dir, 'x'), '--budget', '1'],
    ['lod', join(dir, 'tree.glb'), '-o', join(dir, 'x'), '--levels', '0.01,abc'],
    ['lod', join(dir, 'tree.glb'), '-o', join(dir, 'x'), '--epsilon', '-2'],
    ['lod', join(dir, 'tree.glb'), '-o', join(dir, 'x'), '--wood-error', '3'],
    ['lod', join(dir, 'tree.glb')],
    ['lod-eval', join(dir, 'torus.obj'), join(dir, 'torus.obj'), '--mode', 'fancy'],
    ['lod-eval', join(dir, 'torus.obj'), join(dir, 'torus.obj'), '--resolution', '2'],
    ['lod-eval', join(dir, 'torus.obj'), join(dir, 'torus.obj'), '--views', '-3'],
    ['lod-eval', file('empty2.obj', ''), join(dir, 'torus.obj')],
    ['gestalt'],
    ['gestalt', file('empty3.obj', '')],
    ['gestalt', join(dir, 'torus.obj'), '--neighbours', '0'],
    ['gestalt', join(dir, 'torus.obj'), '--similarity', '5'],
    ['gestalt', join(dir, 'torus.obj'), '--restarts', 'x'],
    ['gestalt', join(dir, 'torus.obj'), '--truth', file('truth.json', '{"groups": [{"members": [5]}]}')],
    ['gestalt', join(dir, 'torus.obj'), '--truth', file('truth2.json', '{"groups": 3')],
    ['gestalt-scene', 'castle', '-o', join(dir, 'castle2.glb')],
    ['abstract', join(dir, 'torus.obj'), '--group', '7', '-o', join(dir, 'a.glb')],
    ['abstract', join(dir, 'torus.obj'), '--group', '0', '--operator', 'melt', '-o', join(dir, 'a.glb')],
    ['abstract', join(dir, 'torus.obj'), '-o', join(dir, 'a.glb')],
    ['gestalt-scene', 'facade', '-o', join(dir, 'f.glb'), '--jitter', '2'],
  ];
  for (const args of cases) {
    const r = run(...args);
    assert.equal(r.signal, null, `formwerk ${args.join(' ')} was killed by ${r.signal}`);
    assert.equal(r.code, 2, `formwerk ${args.join(' ')} exited ${r.code}: ${r.err}`);
    const lines = r.err.trim().split('\n');
    assert.ok(args.length === 0 || lines.length >= 1);
    assert.match(lines[0], /^formwerk: /, `formwerk ${args.join(' ')}: ${r.err}`);
  }
  assert.equal(existsSync(join(dir, 'castle.glb')), false);
});

test('outputs are written atomically: a failed write leaves no file behind', () => {
  const target = join(dir, 'no-such-folder', 'x.glb');
  const r = run('convert', join(dir, 'torus.obj'), target);
  assert.equal(r.code, 2);
  assert.match(r.err, /cannot write/);
  assert.deepEqual(readdirSync(dir).filter((f) => f.includes('tmp-formwerk')), []);
});

test('stylize-analyze and stylize: box-like facade parts get planes, clipped inside each segment', () => {
  const facade = join(dir, 'stylize-facade.glb');
  assert.equal(run('sample', 'facade', '-o', facade).code, 0);
  const a = json('stylize-analyze', facade, '--json');
  assert.equal(a.segments.length, 26);
  const wall = a.segments.find((s) => s.name === 'wall');
  assert.equal(wall.primitive, 'box');
  assert.ok(wall.fits.box.rms < wall.fits.ellipsoid.rms);
  assert.equal(wall.suggestions.length, 3);
  assert.ok(wall.suggestions[0].endsWith('planes'), wall.suggestions.join());
  // One segment with crossed planes, the others as they were.
  const out = join(dir, 'stylized.glb');
  const r = json('stylize', facade, '-o', out, '--segment', `${wall.id}`, '--pattern', 'crossed_planes', '--param', 'count=4', '--param', 'thickness=0.02');
  const wallReport = r.segments.find((s) => s.id === wall.id);
  assert.equal(wallReport.pattern, 'crossed_planes');
  const info = json('info', out);
  assert.equal(info.elements.length, 25 + wallReport.parts);
  assert.ok(info.elements.some((e) => e.name === 'wall_crossed_planes_0'));
  assert.ok(info.bounds.max.every((x, i) => x <= json('info', facade).bounds.max[i] + 1e-4));
  // --evaluate: the pattern's time and fidelity (silhouette F1 against the segment, nothing outside).
  const ev = json('stylize', facade, '-o', join(dir, 'stylized-ev.glb'), '--segment', `${wall.id}`, '--pattern', 'orthogonal_planes', '--evaluate');
  const w = ev.segments.find((x) => x.id === wall.id);
  assert.ok(w.silhouette_f1 > 0.5 && w.silhouette_f1 <= 1 && w.silhouette_f1_min <= w.silhouette_f1, JSON.stringify(w));
  assert.ok(w.outside <= 0.005 && w.seconds > 0, JSON.stringify(w));
  assert.equal(ev.segments.find((x) => x.id !== wall.id).silhouette_f1, undefined);  // only styled segments
  // --auto: every segment gets its first suggestion.
  const auto = json('stylize', facade, '-o', join(dir, 'stylized-auto.glb'), '--auto');
  assert.ok(auto.segments.every((s) => s.pattern === s.suggestions[0]), JSON.stringify(auto.segments[0]));
  // A growth pattern, grown inside the wall: nothing outside it.
  const sp = json('stylize', facade, '-o', join(dir, 'stylized-spiral.glb'), '--segment', `${wall.id}`, '--pattern', 'voronoi',
    '--param', 'count=40', '--param', 'thickness=0.01', '--evaluate');
  const v = sp.segments.find((x) => x.id === wall.id);
  assert.ok(v.parts === 1 && v.outside <= 0.005 && v.silhouette_f1 > 0.3, JSON.stringify(v));
  // --stl: the printable assembly (crossed slabs through a tower, united) and its report.
  const tower = join(dir, 'tower.obj');
  writeFileSync(tower, 'v 0 0 0\nv 1 0 0\nv 1 4 0\nv 0 4 0\nv 0 0 1\nv 1 0 1\nv 1 4 1\nv 0 4 1\n' +
    'f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n');
  const stl = join(dir, 'print.stl');
  const pr = json('stylize', tower, '-o', join(dir, 'stylized-print.glb'), '--segment', '0', '--pattern', 'crossed_planes',
    '--param', 'count=3', '--stl', stl, '--print-size', '150', '--printer-resolution', '0.2');
  assert.ok(pr.print.printable && pr.print.closed && pr.print.manifold && !pr.print.self_intersecting, JSON.stringify(pr.print));
  assert.equal(pr.print.components, 1);
  assert.ok(Math.abs(pr.print.mm_per_unit - 150 / 4) < 1e-6 && pr.print.min_thickness_mm > 1, JSON.stringify(pr.print));
  const printed = json('info', stl);
  assert.equal(printed.closed, true);
  assert.equal(printed.manifold, true);
  // Semantic features (Sec. 4.4.2): two strokes along window edges find the window rows (floors, 1 m
  // apart) and columns (0.95 m apart); --align puts the wall's crossed planes on them.
  const rowStroke = '0.37,0.45,0.62;0.6,0.452,0.62;0.88,0.45,0.62';
  const colStroke = '0.35,0.5,0.62;0.351,0.8,0.62;0.35,1.05,0.62';
  const feat = json('stylize-features', facade, '--stroke', rowStroke, '--stroke', colStroke);
  assert.ok(feat.sharp_edges > 0 && feat.paths > 0);
  const [rows, cols] = feat.repetitions;
  assert.ok(Math.abs(rows.spacing - 1) < 1e-3 && rows.count === 4 && Math.abs(rows.axis[1]) > 0.999, JSON.stringify(rows.positions));
  assert.ok(Math.abs(cols.spacing - 0.95) < 1e-3 && cols.count === 6, JSON.stringify(cols.positions));
  assert.ok(rows.edges.length >= 8 && rows.edges[0].length === 6);
  const aligned = json('stylize', facade, '-o', join(dir, 'stylized-aligned.glb'), '--segment', `${wall.id}`, '--pattern', 'crossed_planes',
    '--align', rowStroke, '--align', colStroke, '--param', 'thickness=0.01');
  assert.equal(aligned.segments.find((x) => x.id === wall.id).parts, 5 + 6);  // 0.45 .. 4.45 m, 0.35 .. 5.1 m
  const lost = run('stylize-features', facade, '--stroke', '3,2.2,0.5;3.2,2.2,0.5');
  assert.equal(lost.code, 2);
  assert.match(lost.err, /no sharp edge follows the stroke/);
  assert.match(run('stylize-features', facade, '--stroke', '1,2').err, /x,y,z/);
  const notPlanes = run('stylize', facade, '-o', join(dir, 'x-aligned.glb'), '--segment', `${wall.id}`, '--pattern', 'voronoi', '--align', rowStroke);
  assert.equal(notPlanes.code, 2);
  assert.match(notPlanes.err, /--align lays plane patterns/);
  assert.match(run('stylize', facade, '-o', join(dir, 'x-aligned.glb'), '--segment', `${wall.id}`, '--pattern', 'crossed_planes', '--align', '1,2').err, /x,y,z/);
  assert.equal(existsSync(join(dir, 'x-aligned.glb')), false);
  // A selection as one segment: two windows merged, the segments after them move up.
  const merged = json('stylize-analyze', facade, '--merge', '1,2', '--json');
  assert.equal(merged.segments.length, 25);
  assert.equal(merged.segments[1].name, 'window_0_0+window_0_1');
  assert.equal(merged.segments[1].triangles, 24);
  const mergedStyled = json('stylize', facade, '-o', join(dir, 'stylized-merged.glb'), '--merge', '1,2', '--segment', '1', '--pattern', 'parallel_planes');
  assert.equal(mergedStyled.segments[1].name, 'window_0_0+window_0_1');
  assert.ok(mergedStyled.segments[1].parts >= 2, JSON.stringify(mergedStyled.segments[1]));
  assert.match(run('stylize-analyze', facade, '--merge', '1').err, /at least two/);
  assert.match(run('stylize-analyze', facade, '--merge', '1,x').err, /--merge/);
  // Automatic segmentation: the vase (one welded surface) split by shape diameter, holes filled.
  const vase = join(dir, 'sdf-vase.glb');
  assert.equal(run('sample', 'vase', '-o', vase).code, 0);
  const sdf = json('stylize-analyze', vase, '--sdf', '3', '--json');
  assert.ok(sdf.segments.length >= 2 && sdf.segments.every((x) => !x.wrapped && /_part_\d+$/.test(x.name)), JSON.stringify(sdf.segments.map((x) => x.name)));
  assert.equal(json('stylize-analyze', vase, '--json').segments.length, 1);
  assert.match(run('stylize-analyze', vase, '--sdf', '40').err, /--sdf/);
  // A tree's crown as lobes: leaves clustered, each lobe a wrapped segment.
  const tree = join(dir, 'lobes-tree.glb');
  assert.equal(run('sample', 'tree', '-o', tree).code, 0);
  const lobes = json('stylize-analyze', tree, '--lobes', '3', '--json');
  assert.deepEqual(lobes.segments.map((x) => x.name), ['trunk', 'branches', 'lobe_0', 'lobe_1', 'lobe_2']);
  assert.ok(lobes.segments.slice(2).every((x) => x.wrapped), JSON.stringify(lobes.segments[2]));
  const noLobes = run('stylize-analyze', tree, '--lobes', '-1');
  assert.equal(noLobes.code, 2);
  assert.match(noLobes.err, /--lobes/);
  // Bad requests: a clear message and exit code 2, nothing written.
  for (const [args, message] of [
    [['--segment', '99', '--pattern', 'crossed_planes'], /no segment 99/],
    [['--segment', '0', '--pattern', 'voronoi', '--param', 'band=-1'], /band/],
    [['--segment', '0', '--pattern', 'crossed_planes', '--print-size', '0'], /--print-size/],
    [['--segment', '0', '--pattern', 'zigzag'], /unknown fill pattern/],
    [['--segment', '0', '--pattern', 'parallel_planes', '--param', 'spacing=0.00001'], /more than 256/],
    [['--segment', '0', '--pattern', 'parallel_planes', '--param', 'thickness=0'], /thickness/],
    [['--segment', '0', '--param', 'count=2'], /needs a --pattern/],
    [[], /needs --segment ID --pattern NAME, or --auto/],
  ]) {
    const bad = run('stylize', facade, '-o', join(dir, 'x-stylized.glb'), ...args);
    assert.equal(bad.code, 2, args.join(' '));
    assert.match(bad.err, message);
  }
  assert.equal(existsSync(join(dir, 'x-stylized.glb')), false);
});

// ---- grow (thesis Sec. 6.3-6.4) ----
const BOX_OBJ = (x0, y0, z0, x1, y1, z1) =>
  `v ${x0} ${y0} ${z0}\nv ${x1} ${y0} ${z0}\nv ${x1} ${y1} ${z0}\nv ${x0} ${y1} ${z0}\n` +
  `v ${x0} ${y0} ${z1}\nv ${x1} ${y0} ${z1}\nv ${x1} ${y1} ${z1}\nv ${x0} ${y1} ${z1}\n` +
  'f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n';

test('grow writes a closed grown surface, per-step stats without inverted tets, and nested rings', () => {
  const torus = join(dir, 'grow-torus.glb');
  assert.equal(run('sample', 'torus', '-o', torus).code, 0);
  const out = join(dir, 'grown.glb'), stats = join(dir, 'grow-stats.json'), rings = join(dir, 'rings.glb');
  const j = json('grow', torus, '-o', out, '--steps', '12', '--speed', '0.05', '--stats', stats, '--rings-every', '4',
    '--rings-out', rings, '--check');
  assert.equal(j.steps, 12);
  assert.equal(j.inverted_tets, 0);
  const lines = jsonLines(stats);
  assert.equal(lines.length, 13, 'step 0 (the input) and one line per step');
  assert.equal(lines[0].step, 0);
  let volume = lines[0].volume;
  assert.ok(volume > 0);
  for (const [i, e] of lines.slice(1).entries()) {
    assert.equal(e.step, i + 1);
    assert.equal(e.inverted_tets, 0);
    for (const k of ['interface_vertices', 'interface_triangles', 'tets', 'min_tet_quality', 'volume', 'ms']) assert.ok(k in e, k);
    assert.ok(e.volume > volume, 'volume grows');
    volume = e.volume;
  }
  const info = json('info', out);
  assert.equal(info.closed, true);
  assert.equal(info.manifold, true);
  const before = json('info', torus);
  assert.ok(info.bounds.diagonal > before.bounds.diagonal);
  const ri = json('info', rings);
  assert.equal(ri.elements.length, 4);  // the input and steps 4, 8, 12
});

test('grow freezes the front at an obstacle and keeps the obstacle out of the wood', () => {
  const torus = join(dir, 'grow-torus2.glb');
  assert.equal(run('sample', 'torus', '-o', torus).code, 0);
  const t = json('info', torus);
  const top = t.bounds.max[1];
  // A plate just above the torus tube.
  const plate = file('plate.obj', BOX_OBJ(-2, top + 0.05, -2, 2, top + 0.15, 2));
  const out = join(dir, 'grown-plate.glb');
  const j = json('grow', torus, '-o', out, '--steps', '20', '--speed', '0.1', '--constant-speed', '--obstacle', plate);
  assert.ok(j.frozen_vertices > 0, 'some vertices froze at the plate');
  const g = json('info', out);
  assert.ok(g.bounds.max[1] < top + 0.05, `the front stays below the plate (${g.bounds.max[1]})`);
  assert.ok(g.bounds.max[0] > t.bounds.max[0], 'it grows sideways');
});

// A reader of stored zip archives (what grow --animation-out writes), with CRC-32 checks.
function readZip(bytes) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  let end = -1;
  for (let i = bytes.length - 22; i >= 0; --i) if (dv.getUint32(i, true) === 0x06054b50) { end = i; break; }
  assert.ok(end >= 0, 'an end of central directory record');
  const count = dv.getUint16(end + 10, true);
  let p = dv.getUint32(end + 16, true);
  const table = Array.from({ length: 256 }, (_, n) => {
    let c = n;
    for (let k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    return c >>> 0;
  });
  const crc = (b) => {
    let c = 0xffffffff;
    for (const x of b) c = table[(c ^ x) & 0xff] ^ (c >>> 8);
    return (c ^ 0xffffffff) >>> 0;
  };
  const entries = [];
  for (let k = 0; k < count; ++k) {
    assert.equal(dv.getUint32(p, true), 0x02014b50);
    const method = dv.getUint16(p + 10, true), sum = dv.getUint32(p + 16, true), size = dv.getUint32(p + 24, true);
    const nlen = dv.getUint16(p + 28, true), xlen = dv.getUint16(p + 30, true), clen = dv.getUint16(p + 32, true);
    const offset = dv.getUint32(p + 42, true);
    const name = new TextDecoder().decode(bytes.subarray(p + 46, p + 46 + nlen));
    assert.equal(method, 0, 'stored');
    const start = offset + 30 + dv.getUint16(offset + 26, true) + dv.getUint16(offset + 28, true);
    const data = bytes.subarray(start, start + size);
    assert.equal(crc(data), sum, `CRC of ${name}`);
    entries.push({ name, data });
    p += 46 + nlen + xlen + clen;
  }
  return entries;
}

test('grow --animation-every writes a zip of one GLB per frame with a manifest and texture magnification', () => {
  const trunk = join(dir, 'grow-trunk.glb');
  assert.equal(run('sample', 'trunk', '-o', trunk).code, 0);
  const out = join(dir, 'grown-trunk.glb'), anim = join(dir, 'trunk-anim.zip');
  const j = json('grow', trunk, '-o', out, '--steps', '12', '--speed', '0.05', '--animation-every', '4', '--animation-out', anim);
  assert.equal(j.animation_frames, 4);  // steps 0, 4, 8 and 12
  assert.ok(j.texture_magnification_mean > 1.05, `the bark texture is magnified as the trunk grows (${j.texture_magnification_mean})`);
  const entries = readZip(new Uint8Array(readFileSync(anim)));
  assert.deepEqual(entries.map((e) => e.name), ['animation.json', 'step_00000.glb', 'step_00004.glb', 'step_00008.glb', 'step_00012.glb']);
  const manifest = JSON.parse(new TextDecoder().decode(entries[0].data));
  assert.equal(manifest.every, 4);
  assert.deepEqual(manifest.frames.map((f) => f.step), [0, 4, 8, 12]);
  assert.equal(manifest.frames[0].texture_magnification_mean, 1);
  assert.ok(manifest.frames[3].texture_magnification_mean > manifest.frames[1].texture_magnification_mean);
  let diagonal = 0;
  for (const [i, e] of entries.slice(1).entries()) {
    assert.equal(new TextDecoder().decode(e.data.subarray(0, 4)), 'glTF');
    const path = join(dir, `frame-${i}.glb`);
    writeFileSync(path, e.data);
    const info = json('info', path);
    assert.equal(info.closed, true, `frame ${i} is closed`);
    assert.equal(info.manifold, true, `frame ${i} is manifold`);
    assert.equal(info.vertices, manifest.frames[i].vertices);
    assert.ok(info.bounds.diagonal > diagonal, 'each frame is larger than the one before');
    diagonal = info.bounds.diagonal;
  }
  assert.equal(json('info', out).vertices, manifest.frames[3].vertices, 'the last frame is the output');
  // Both options or neither.
  let r = run('grow', trunk, '-o', join(dir, 'x.glb'), '--steps', '2', '--animation-every', '1');
  assert.equal(r.code, 2);
  assert.match(r.err, /--animation-out/);
  r = run('grow', trunk, '-o', join(dir, 'x.glb'), '--steps', '2', '--animation-out', join(dir, 'x.zip'));
  assert.equal(r.code, 2);
  assert.match(r.err, /--animation-every/);
});

test('grow rejects bad input with exit code 2 and a message', () => {
  const open = file('open.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\n');
  let r = run('grow', open, '-o', join(dir, 'x.glb'), '--steps', '2');
  assert.equal(r.code, 2);
  assert.match(r.err, /not closed/);
  const box = file('grow-box.obj', BOX_OBJ(0, 0, 0, 1, 1, 1));
  r = run('grow', box, '-o', join(dir, 'x.glb'), '--steps', '0');
  assert.equal(r.code, 2);
  assert.match(r.err, /--steps/);
  r = run('grow', box, '-o', join(dir, 'x.glb'), '--speed', 'nan');
  assert.equal(r.code, 2);
  r = run('grow', box, '-o', join(dir, 'x.glb'), '--eccentricity', '4');
  assert.equal(r.code, 2);
  assert.match(r.err, /eccentricity/);
  r = run('grow', box, '-o', join(dir, 'x.glb'), '--field', file('bad-field.json', '{"brushes": [{"radius": 1}]}'));
  assert.equal(r.code, 2);
  assert.match(r.err, /center/);
  r = run('grow', box, '-o', join(dir, 'x.glb'), '--obstacle', file('inside.obj', BOX_OBJ(0.2, 0.2, 0.2, 0.8, 0.8, 0.8)));
  assert.equal(r.code, 2);
  assert.ok(!existsSync(join(dir, 'x.glb')));
});

test('grow follows a painted field: a brush with magnitude 3 grows its side further', () => {
  const box = file('grow-box2.obj', BOX_OBJ(-1, -1, -1, 1, 1, 1));
  const field = file('field.json', JSON.stringify({ brushes: [{ center: [1, 0, 0], radius: 1.5, magnitude: 3 }] }));
  const out = join(dir, 'grown-field.glb');
  json('grow', box, '-o', out, '--steps', '15', '--speed', '0.1', '--constant-speed', '--field', field, '--edge-length', '0.4');
  const g = json('info', out);
  const grownPlus = g.bounds.max[0] - 1, grownMinus = -1 - g.bounds.min[0];
  assert.ok(grownPlus > 1.8 * grownMinus, `+x grew ${grownPlus}, -x ${grownMinus}`);
});

// ---- bark cracks (thesis Sec. 6.5) ----

test('grow: a progress line at most once a second, stats streamed per step, SIGINT keeps the last step and exits 130', async () => {
  const trunk = join(dir, 'stop-trunk.glb');
  assert.equal(run('sample', 'trunk', '-o', trunk).code, 0);
  const out = join(dir, 'stopped.glb'), stats = join(dir, 'stopped.jsonl');
  const child = spawn(bin, ['grow', trunk, '-o', out, '--steps', '100000', '--stats', stats],
    { env: { ...process.env, FORMWERK_PROGRESS: '1' } });
  let stdout = '', stderr = '';
  child.stdout.on('data', (d) => { stdout += d; });
  child.stderr.on('data', (d) => { stderr += d; });
  const t0 = Date.now();
  // Stop once the stream holds a few steps (it is written as the run goes).
  while (!(existsSync(stats) && readFileSync(stats, 'utf8').split('\n').length > 20)) {
    assert.ok(Date.now() - t0 < 60000, 'the stats stream grows');
    await new Promise((r) => setTimeout(r, 100));
  }
  await new Promise((r) => setTimeout(r, 2500));
  child.kill('SIGINT');
  const code = await new Promise((r) => child.on('close', (c) => r(c)));
  const seconds = (Date.now() - t0) / 1000;
  assert.equal(code, 130, stderr);
  const summary = JSON.parse(stdout);
  assert.equal(summary.stopped, true);
  assert.ok(summary.steps > 20 && summary.steps < 100000);
  const lines = jsonLines(stats);
  assert.equal(lines.length, summary.steps + 1, 'the input and every finished step');
  assert.equal(lines.at(-1).step, summary.steps);
  assert.equal(lines.at(-1).interface_vertices, summary.interface_vertices);
  const info = json('info', out);
  assert.equal(info.closed, true);
  assert.equal(info.manifold, true);
  assert.equal(info.triangles, summary.interface_triangles, 'the surface of the last finished step');
  const progress = stderr.split('\n').filter((l) => /^formwerk: step \d+ of 100000, \d+ vertices, \d+ ms$/.test(l));
  assert.ok(progress.length >= 2, stderr);
  assert.ok(progress.length <= seconds + 2, `${progress.length} progress lines in ${seconds.toFixed(1)} s`);
  assert.match(stderr, /stopped by a signal after step \d+ of 100000/);
  // A model that cannot be read leaves no stats file; a stats path that cannot be written is exit 2.
  const none = join(dir, 'none.jsonl');
  assert.equal(run('grow', file('broken.obj', 'v 0 0 0\nf 1 2 3\n'), '-o', join(dir, 'none.glb'), '--stats', none).code, 2);
  assert.equal(existsSync(none), false);
  const r = run('grow', trunk, '-o', join(dir, 'nostats.glb'), '--steps', '2', '--stats', join(dir, 'no', 'such', 'dir', 's.jsonl'));
  assert.equal(r.code, 2);
  assert.match(r.err, /cannot write .*s\.jsonl/);
});

test('grow: the trunk beside the Growth tab\'s sign obstacle (where TetGen failed inside) grows', () => {
  const trunk = join(dir, 'sign-trunk.glb');
  assert.equal(run('sample', 'trunk', '-o', trunk).code, 0);
  const sign = join(root, 'tests', 'data', 'growth', 'sign_beside_trunk.obj');
  const j = json('grow', trunk, '-o', join(dir, 'sign-grown.glb'), '--obstacle', sign, '--steps', '5', '--check');
  assert.equal(j.steps, 5);
  assert.equal(j.inverted_tets, 0);
});

test('grow --cracks writes closed displaced bark, crack lines and crack stats per step', () => {
  const trunk = join(dir, 'crack-trunk.glb');
  assert.equal(run('sample', 'trunk', '-o', trunk).code, 0);
  const out = join(dir, 'cracked-trunk.glb'), lines = join(dir, 'crack-lines.json'), stats = join(dir, 'crack-stats.json');
  const plain = json('grow', trunk, '-o', join(dir, 'uncracked.glb'), '--steps', '60');
  const j = json('grow', trunk, '-o', out, '--steps', '60', '--cracks', '--cpi', '8', '--snap-angle', '0.4pi',
    '--crack-lines', lines, '--stats', stats, '--animation-every', '30', '--animation-out', join(dir, 'crack-anim.zip'));
  assert.ok(j.cracks.crack_edges > 50, `cracks formed (${j.cracks.crack_edges})`);
  assert.equal(j.cracks.edges_lost_unexplained, 0);
  assert.ok(j.cracks.length_carried_min >= 0.9, `crack length carried between steps (${j.cracks.length_carried_min})`);
  assert.ok(j.vertices > plain.interface_vertices, 'the cracked surface is refined near the cracks');
  const info = json('info', out);
  assert.equal(info.closed, true);
  assert.equal(info.manifold, true);
  const c = JSON.parse(readFileSync(lines, 'utf8'));
  assert.ok(c.cracks.length >= j.cracks.crack_components);
  let edges = 0;
  for (const l of c.cracks) edges += l.length - 1;
  assert.equal(edges, j.cracks.crack_edges, 'the polylines hold every crack edge once');
  const steps = jsonLines(stats).slice(1);
  assert.equal(steps.length, 60);
  for (const e of steps) {
    assert.ok('crack_edges' in e && 'crack_components' in e && 'max_stress' in e);
    assert.equal(e.crack_edges_lost, 0);
  }
  assert.ok(steps[59].crack_edges >= steps[30].crack_edges, 'cracks stay');
  // Cracking is seeded: the same run gives the same cracks.
  const again = json('grow', trunk, '-o', join(dir, 'cracked-again.glb'), '--steps', '60', '--cracks', '--cpi', '8', '--snap-angle', '0.4pi');
  assert.equal(again.cracks.crack_edges, j.cracks.crack_edges);
  assert.equal(again.vertices, j.vertices);
});

test('crack cracks a static mesh along a pattern or a stroke, and rejects bad parameters', () => {
  const trunk = join(dir, 'crack-static.glb');
  assert.equal(run('sample', 'trunk', '-o', trunk).code, 0);
  const none = json('crack', trunk, '-o', join(dir, 'c0.glb'), '--iterations', '10');
  assert.equal(none.crack_edges, 0, 'no stress, no cracks');
  const v = json('crack', trunk, '-o', join(dir, 'cv.glb'), '--iterations', '60', '--stress-pattern', 'vertical', '--cpi', '100', '--rpi', '3');
  assert.ok(v.crack_edges > 30);
  const strict = json('crack', trunk, '-o', join(dir, 'cs.glb'), '--iterations', '60', '--stress-pattern', 'vertical',
    '--cpi', '100', '--rpi', '3', '--pattern-stress', '0.3', '--crack-threshold', '0.25');
  assert.ok(strict.crack_edges < v.crack_edges, 'a tougher bark cracks less');
  const info = json('info', join(dir, 'cv.glb'));
  assert.equal(info.closed, true);
  // A stroke across the trunk's side: the crack follows it.
  const strokes = file('strokes.json', JSON.stringify({ strokes: [{ points: [[0.3, 0.5, 0], [0.3, 1.2, 0]], radius: 0.15 }] }));
  const lines = join(dir, 'stroke-lines.json');
  const st = json('crack', trunk, '-o', join(dir, 'cst.glb'), '--iterations', '30', '--stress-strokes', strokes, '--crack-lines', lines);
  assert.ok(st.crack_edges > 3, `the stroke cracked (${st.crack_edges})`);
  let along = 0, total = 0;
  for (const l of JSON.parse(readFileSync(lines, 'utf8')).cracks) {
    for (const p of l) assert.ok(Math.hypot(p[0] - 0.3, p[2]) < 0.2, `crack points stay near the stroke (${p})`);
    for (let i = 1; i < l.length; ++i) {
      const d = [0, 1, 2].map((k) => l[i][k] - l[i - 1][k]);
      along += Math.abs(d[1]);
      total += Math.hypot(...d);
    }
  }
  assert.ok(along / total > 0.85, `the cracks run along the stroke (${along / total})`);
  for (const [opt, val, msg] of [['--crack-threshold', '-1', /threshold/], ['--tip-stress', '2', /--tip-stress must be in \[0, 1\]/],
    ['--snap-angle', '5', /--snap-angle/], ['--stress-pattern', 'zigzag', /--stress-pattern must be one of none, vertical/], ['--cpi', '0', /--cpi/],
    ['--crack-threshold', 'nan', /--crack-threshold/]]) {
    const r = run('crack', trunk, '-o', join(dir, 'crack-bad.glb'), opt, val);
    assert.equal(r.code, 2, `${opt} ${val}`);
    assert.match(r.err, msg);
  }
  const r = run('crack', trunk, '-o', join(dir, 'crack-bad.glb'), '--stress-strokes', file('bad-strokes.json', '{"strokes": [{"points": [[0, 0]]}]}'));
  assert.equal(r.code, 2);
  assert.match(r.err, /\[x, y, z\]/);
  assert.ok(!existsSync(join(dir, 'crack-bad.glb')), 'nothing is written for bad input');
  const g = run('grow', trunk, '-o', join(dir, 'crack-bad.glb'), '--cpi', '3');
  assert.equal(g.code, 2);
  assert.match(g.err, /needs --cracks/);
});

// Real models (tests/data/real/manifest.json: Debian packages that scripts/setup fetches, variants
// that tests/data/real/prepare.mjs makes).
const manifest = JSON.parse(readFileSync(join(root, 'tests/data/real/manifest.json'), 'utf8'));
const real = (id) => join(root, manifest.models.find((m) => m.id === id).file);

test('info on every real model gives the elements a person counts, with node paths and materials', () => {
  for (const m of manifest.models) {
    const j = json('info', join(root, m.file));
    assert.equal(j.elements.length, m.elements, m.id);
    assert.equal(j.triangles, m.triangles, m.id);
    assert.ok(Array.isArray(j.warnings), m.id);
    for (const e of j.elements) {
      assert.equal(typeof e.path, 'string', m.id);
      assert.ok(Array.isArray(e.materials), m.id);
    }
  }
  const house = json('info', real('fzk-haus'));
  const door = house.elements.find((e) => e.name === 'IfcDoor_Haustuer_2jTRqchjf7oB0yhQ6462T0');
  assert.ok(door, 'the front door is one element under its IFC name');
  assert.match(door.path, /IfcBuildingStorey_0\.Erdgeschoss_[^/]+\/IfcDoor_Haustuer_/);
  assert.ok(door.materials.length >= 2, 'the door keeps its materials');
});

test('--elements primitive|component divides a file otherwise, for every command; a bad mode is refused', () => {
  assert.equal(json('info', real('fzk-haus'), '--elements', 'primitive').elements.length, 294);
  const components = json('info', '--elements', 'component', real('fzk-haus')).elements.length;
  assert.ok(components > 294, `${components} components`);
  // A GLB round trip keeps the elements, per node or per primitive.
  const out = join(dir, 'house-round.glb');
  assert.equal(run('convert', real('fzk-haus'), out).code, 0);
  assert.equal(json('info', out).elements.length, 110);
  assert.equal(run('convert', '--elements', 'primitive', real('fzk-haus'), join(dir, 'house-prims.glb')).code, 0);
  assert.equal(json('info', join(dir, 'house-prims.glb')).elements.length, 294);
  const r = run('info', real('fzk-haus'), '--elements', 'object');
  assert.equal(r.code, 2);
  assert.match(r.err, /^formwerk: --elements must be one of node, primitive, component, got 'object'/);
  assert.equal(run('info', real('fzk-haus'), '--elements').code, 2);
});

test('real models that a module cannot take are refused in one clear line', () => {
  let r = run('grow', real('sphere-with-hole'), '-o', join(dir, 'g.glb'), '--steps', '2');
  assert.equal(r.code, 2);
  assert.match(r.err, /^formwerk: .*the mesh is not closed \(\d+ boundary edges in 1 hole\)/);
  r = run('lod', real('duck'), '-o', join(dir, 'duck-lod'));
  assert.equal(r.code, 2);
  assert.match(r.err, /^formwerk: .*no foliage/);
  r = run('info', dir);
  assert.equal(r.code, 2);
  assert.match(r.err, /is a folder, not a file/);
  // An OBJ without its .mtl beside it is read with a warning, not refused.
  const alone = join(dir, 'spider-alone.obj');
  writeFileSync(alone, readFileSync(real('spider')));
  r = run('info', alone);
  assert.equal(r.code, 0);
  assert.match(r.err, /^formwerk: warning: .*spider\.mtl/);
});

test('gestalt groups the real house and the engine assembly', () => {
  for (const id of ['fzk-haus', '2cylinder-engine']) {
    const out = join(dir, `${id}-groups.json`);
    const r = run('gestalt', real(id), '--groups-json', out);
    assert.equal(r.code, 0, `${id}: ${r.err}`);
    const g = JSON.parse(readFileSync(out, 'utf8'));
    assert.equal(g.elements.length, manifest.models.find((m) => m.id === id).elements, id);
    assert.ok(g.groups.length >= 1, id);
  }
});

test('the modules take the real CAD parts: tetra, stylize --auto and grow (slivers remeshed first)', () => {
  for (const id of ['part1', 'hinge']) {
    const before = json('info', real(id));
    assert.ok(json('tetra', real(id)).tets > 1000, id);
    const styled = join(dir, `${id}-styled.glb`);
    assert.equal(run('stylize', real(id), '--auto', '-o', styled).code, 0, id);
    assert.ok(json('info', styled).elements.length > 1, `${id}: the pattern's parts`);
    // These STL exports are fans of slivers, on which TetGen crashed (hinge) or took 40 s (part1).
    const grown = join(dir, `${id}-grown.glb`);
    const r = run('grow', real(id), '-o', grown, '--steps', '20');
    assert.equal(r.code, 0, `${id}: ${r.err}`);
    const after = json('info', grown);
    assert.equal(after.closed, true, id);
    assert.ok(after.bounds.diagonal > before.bounds.diagonal, `${id} did not grow`);
  }
});

test('lod builds billboard-cloud levels of the EZ-Tree oak and pine', () => {
  for (const id of ['ez-oak', 'ez-pine']) {
    const out = join(dir, `${id}-lod`);
    const r = run('lod', real(id), '-o', out);
    assert.equal(r.code, 0, `${id}: ${r.err}`);
    const report = JSON.parse(readFileSync(join(out, 'report.json'), 'utf8'));
    const tris = report.levels.map((l) => l.stats.triangles);
    assert.equal(tris.length, 3, id);
    for (let i = 1; i < tris.length; ++i) assert.ok(tris[i] < tris[i - 1], `${id}: ${tris}`);
    assert.ok(tris[2] < report.input.triangles / 5, `${id}: ${tris}`);
    assert.ok(existsSync(join(out, 'chain.glb')), id);
  }
});

test('every module command on every real model ends in success or one clear line, never a crash', () => {
  const out = join(dir, 'sweep');
  for (const m of manifest.models) {
    const file = join(root, m.file);
    for (const args of [['gestalt', file, '--groups-json', join(dir, 'sweep.json')], ['stylize-analyze', file], ['tetra', file],
      ['grow', file, '-o', join(dir, 'sweep.glb'), '--steps', '3'], ['lod', file, '-o', out]]) {
      const r = run(...args);
      const what = `${args[0]} ${m.id}`;
      assert.equal(r.signal, null, `${what} was killed by ${r.signal}`);
      assert.ok(r.code === 0 || r.code === 2, `${what} exited ${r.code}: ${r.err}`);
      if (r.code === 2) assert.match(r.err, /^formwerk: [^\n]+\n$/, `${what}: ${r.err}`);
    }
  }
});
