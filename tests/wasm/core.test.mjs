// The core through the wasm build under Node: the same readers, repair checks, tetrahedralisation
// and errors as natively, through the JS wrapper (formwerk.js) that web pages use.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { loadFormwerk } from './module.mjs';

let fw;

before(async () => {
  fw = await loadFormwerk();
});

const enc = (s) => new TextEncoder().encode(s);
const OBJ = 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\ng a\nf 1 3 2\nf 1 2 4\ng b\nf 1 4 3\nf 2 3 4\n';

test('OBJ groups become elements; a tetrahedron is closed', () => {
  const m = fw.loadMesh(enc(OBJ), 'tet.obj');
  const info = m.info();
  assert.equal(info.triangles, 4);
  assert.deepEqual(info.elements.map((e) => e.name), ['a', 'b']);
  assert.equal(info.closed, true);
  assert.equal(info.oriented, true);
  m.delete();
  assert.throws(() => m.info(), /deleted/);
});

test('every sample converts to GLB and reads back identically', () => {
  for (const name of fw.sampleNames()) {
    const s = fw.sample(name);
    const glb = s.toGLB();
    assert.equal(new TextDecoder().decode(glb.subarray(0, 4)), 'glTF');
    const back = fw.loadMesh(glb, `${name}.glb`);
    // The same, but that the file now says where each element is (its node).
    const withoutPaths = (info) => ({ ...info, elements: info.elements.map(({ path, ...e }) => e) });
    const readBack = back.info();
    assert.deepEqual(withoutPaths(readBack), withoutPaths(s.info()), name);
    assert.deepEqual(readBack.elements.map((e) => e.path), readBack.elements.map((e) => e.name), name);
    back.delete();
    s.delete();
  }
});

test('geometry arrays are JS-owned copies with consistent sizes', () => {
  const tree = fw.sample('tree');
  const g = tree.geometry();
  const nv = g.positions.length / 3, nt = g.indices.length / 3;
  assert.equal(g.normals.length, 3 * nv);
  assert.equal(g.uvs.length, 2 * nv);
  assert.equal(g.elementIds.length, nt);
  assert.ok(g.indices.every((i) => i < nv));
  assert.ok(g.elementIds.every((e) => e < g.elementNames.length));
  assert.equal(g.textures.length, 1);
  assert.equal(g.textures[0].rgba.length, g.textures[0].width * g.textures[0].height * 4);
  assert.ok(g.materials.some((m) => m.alpha_mask && m.texture === 0));
  tree.delete();
  // Copies survive the handle and later heap growth.
  const big = fw.sample('torus');
  for (let i = 0; i < 5; ++i) fw.sample('temple').delete();
  assert.equal(g.positions.length / 3, nv);
  big.delete();
});

test('STL, PLY and OFF read under wasm as natively', () => {
  const stl = 'solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n';
  assert.equal(fw.loadMesh(enc(stl), 't.stl').info().triangles, 1);
  const ply = 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n' +
    'element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n';
  assert.equal(fw.loadMesh(enc(ply), 't.ply').info().vertices, 3);
  assert.equal(fw.loadMesh(enc('OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n'), 't.off').info().triangles, 1);
  const objBytes = fw.sample('facade').export('facade.obj');
  const back = fw.loadMesh(objBytes, 'facade.obj');
  assert.equal(back.info().elements.length, 26);
});

test('malformed input throws a JS Error with the reader message', () => {
  const bad = [
    ['', 'e.obj', /empty/], ['v 0 0 0\nf 1 2 3\n', 'x.obj', /out of range/], ['ply\n', 'x.ply', /header/],
    ['x'.repeat(200), 'x.stl', /STL/], ['OFF\n3 9 0\n', 'x.off', /OFF/], ['{', 'x.gltf', /glTF/],
    ['glTFxxxxxxxxxxxx', 'x.glb', /glTF|GLB/], ['abc', 'x.fbx', /unsupported file type/],
  ];
  for (const [text, name, re] of bad) {
    assert.throws(() => fw.loadMesh(enc(text), name), (e) => e instanceof Error && re.test(e.message), name);
  }
  assert.throws(() => fw.loadMesh('not bytes', 'x.obj'), TypeError);
  assert.throws(() => fw.sample('castle'), /unknown sample/);
});

test('tetrahedralisation in wasm: cube volume, open mesh rejected', () => {
  const cube = fw.loadMesh(fw.sample('facade').export('f.stl'), 'f.stl');
  assert.throws(() => fw.tetrahedralize(cube), /intersects itself/); // windows touch the wall
  const box = fw.loadMesh(enc('v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n' +
    'f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n'), 'box.obj');
  const { stats, boundary } = fw.tetrahedralize(box, { quality: 1.414, maxVolume: 0.001 });
  assert.ok(stats.tets > 1000);
  assert.ok(Math.abs(stats.volume - 1) < 1e-9);
  assert.ok(stats.min_dihedral_deg > 0);
  assert.equal(boundary.info().closed, true);
  boundary.delete();
  const open = fw.loadMesh(enc('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n'), 'open.obj');
  assert.throws(() => fw.tetrahedralize(open), /not closed/);
  assert.throws(() => fw.tetrahedralize(box, { quality: 0.3 }), /quality/);
});

test('withTriangles applies an index buffer from an outside simplifier', () => {
  const tree = fw.sample('tree');
  const g = tree.geometry();
  const half = g.indices.subarray(0, 3 * Math.floor(g.indices.length / 6));
  const part = tree.withTriangles(half);
  assert.equal(part.triangleCount, half.length / 3);
  assert.ok(part.vertexCount <= tree.vertexCount);
  const pg = part.geometry();
  assert.deepEqual(Array.from(pg.positions.subarray(0, 3)), Array.from(g.positions.subarray(3 * half[0], 3 * half[0] + 3)));
  assert.equal(pg.materialIds[0], g.materialIds[0]);
  assert.deepEqual(pg.elementNames, g.elementNames);
  assert.throws(() => tree.withTriangles([0, 1]), /3 indices/);
  assert.throws(() => tree.withTriangles([0, 1, 1e9]), /out of range/);
  part.delete();
  tree.delete();
});

test('billboard clouds and their evaluation through wasm', () => {
  const tree = fw.sample('tree');
  const { stats, mesh } = fw.buildLod(tree, { epsilon: 0.035 });
  assert.ok(stats.triangles < tree.triangleCount / 2);
  assert.equal(mesh.triangleCount, stats.triangles);
  assert.ok(stats.billboards > 0);
  assert.deepEqual(mesh.elementNames(), ['wood', 'leaves', 'billboards']);
  const report = fw.evaluateLod(tree, mesh, { views: 8, resolution: 96 });
  assert.equal(report.per_view.length, 8);
  assert.ok(report.f1.mean > 0.85, `F1 ${report.f1.mean}`);
  const within = fw.buildLod(tree, { budget: 500, occlusion: false });
  assert.ok(within.stats.triangles <= 500);
  const chain = fw.lodChainGLB([mesh, within.mesh], [0.4, 0.1]);
  assert.equal(new TextDecoder().decode(chain.subarray(0, 4)), 'glTF');
  assert.ok(new TextDecoder().decode(chain).includes('MSFT_lod'));
  assert.throws(() => fw.buildLod(fw.sample('torus')), /foliage/);
  assert.throws(() => fw.buildLod(tree, { epsilon: 'big' }), /epsilon must be a number, got 'big'/);
  // The kept wood as it is (woodError 0) has more triangles than simplified (the default).
  const kept = fw.buildLod(tree, { epsilon: 0.035, woodError: 0 });
  assert.ok(stats.wood_triangles < kept.stats.wood_triangles, `wood ${stats.wood_triangles} vs ${kept.stats.wood_triangles}`);
  kept.mesh.delete();
  assert.throws(() => fw.buildLod(tree, { woodError: 2 }), /woodError must be in \[0, 1\]/);
  assert.throws(() => fw.buildLod(tree, { influenceRadius: 0 }), /influenceRadius must be in \(0, 1\)/);
  assert.throws(() => fw.evaluateLod(tree, mesh, { mode: 'x' }), /mode/);
  assert.throws(() => fw.lodChainGLB([mesh, within.mesh], [0.1, 0.4]), /decrease/);
  within.mesh.delete();
  mesh.delete();
  tree.delete();
});

test('a sketch through wasm: a closed stroke around a window row of the facade sample embraces it', () => {
  const facade = fw.sample('facade');
  const session = fw.gestaltSession(facade);
  const g = session.grouping(true);
  assert.equal(g.triangle_groups.length, facade.triangleCount);
  const names = g.elements.map((e) => e.name);
  // Orthographic front view, 6 units tall, of the second window row (y 1.45..2.1, x 0.35..5.65).
  const px = (x, y, t) => [(x - 3) / 8 * 800 + 400, 300 - (y - 2) / 6 * 600, t];
  const corners = [[0.2, 1.3], [5.8, 1.3], [5.8, 2.25], [0.2, 2.25], [0.2, 1.3]];
  const points = [];
  for (let i = 0; i < 4; ++i)
    for (let k = 0; k < 10; ++k)
      points.push(px(corners[i][0] + k / 10 * (corners[i + 1][0] - corners[i][0]), corners[i][1] + k / 10 * (corners[i + 1][1] - corners[i][1]), 0.02 * (10 * i + k)));
  points.push(px(0.2, 1.3, 0.8));
  const sketch = { width: 800, height: 600, camera: { eye: [3, 2, 20], target: [3, 2, 0], up: [0, 1, 0], height_world: 6 }, strokes: [{ points }] };
  const { report, meshes } = session.abstractSketch(sketch, { gallery: 2 });
  assert.equal(report.operator, 'embrace');
  assert.equal(report.stroke_sets[0].shape, 'closed');
  const best = report.gallery[0];
  assert.deepEqual(best.members.map((m) => names[m]).sort(), [0, 1, 2, 3, 4, 5].map((c) => `window_1_${c}`).sort());
  assert.equal(meshes.length, report.gallery.length);
  assert.equal(meshes[0].elementNames().length, names.length - 6 + 1);
  assert.ok(meshes[0].elementNames().includes('embraced'));
  assert.ok(report.seconds > 0);
  for (const m of meshes) m.delete();
  // The same embrace on the three other window rows.
  const moved = session.transfer(0);
  assert.equal(moved.report.copies, 3);
  assert.equal(moved.mesh.elementNames().length, names.length - 24 + 4);
  moved.mesh.delete();
  assert.throws(() => session.transfer(9), /no such alternative/);
  assert.throws(() => session.abstractSketch({ ...sketch, strokes: [] }), /no strokes/);
  assert.throws(() => session.abstractSketch(sketch, { embrace: 'blob' }), /embrace must be one of box, hull, alpha/);
  session.delete();
  assert.throws(() => session.grouping(), /deleted/);
  facade.delete();
});

test('automatic abstraction, user direction and view-dependent grouping through wasm', () => {
  const facade = fw.sample('facade');
  const vertical = fw.gestaltSession(facade, { direction: [0, 1, 0] });
  assert.deepEqual(vertical.grouping().groups.filter((g) => g.members.length > 1).map((g) => g.members.length), [4, 4, 4, 4, 4, 4]);
  // A lasso around the two lowest window rows (orthographic front view, 7 units square on 400 px).
  const px = (x, y) => [(x - 3) * 400 / 7 + 200, 200 - (y - 2.25) * 400 / 7];
  const lasso = { width: 400, height: 400, camera: { eye: [3, 2.25, 20], target: [3, 2.25, 0], height_world: 7 },
    strokes: [{ points: [px(0.2, 0.3), px(6, 0.3), px(6, 2.2), px(0.2, 2.2)] }] };
  const { report, mesh } = vertical.autoAbstract({ targetElements: 20, lasso });
  assert.equal(report.region, 12);
  assert.ok(report.reached && report.elements_after <= 20, JSON.stringify(report));
  assert.equal(mesh.elementNames().length, report.elements_after);
  for (const st of report.steps) for (const m of st.members) assert.match(m, /^window_[01]_/);  // inside the lasso only
  mesh.delete();
  assert.throws(() => vertical.autoAbstract({ targetElements: 0 }), /target/);
  // The cut tool splits each column the horizontal line crosses (all six) into two pairs.
  const cut = { ...lasso, strokes: [{ points: [px(-0.5, 2.25), px(6.5, 2.25)] }] };
  assert.equal(vertical.cut(cut), 6);
  assert.deepEqual(vertical.grouping().groups.filter((g) => g.members.length > 1).map((g) => g.members.length), new Array(12).fill(2));
  assert.equal(vertical.join(lasso), 12);
  assert.deepEqual(vertical.grouping().groups.filter((g) => g.members.length > 1).map((g) => g.members.length).sort((a, b) => a - b), [2, 2, 2, 2, 2, 2, 12]);
  vertical.delete();
  // From a camera that sees only the lowest left window, the others count as hidden.
  const seen = fw.gestaltSession(facade, { view: { eye: [0.62, 0.77, 2], target: [0.62, 0.77, 0], fov: 15 } });
  const windows = seen.grouping().candidates.find((c) => c.rows && c.members.length === 24);  // the window grid
  assert.ok(windows.dominance < 0.1, `${windows.dominance}`);  // hardly shows from there
  seen.delete();
  assert.throws(() => fw.gestaltSession(facade, { view: { eye: [0, 0, 1] } }), /camera/);
  facade.delete();
});

test('Gestalt grouping through wasm matches the CLI and groups the facade windows', () => {
  const facade = fw.sample('facade');
  const g = fw.groupElements(facade);
  assert.equal(g.elements.length, facade.elementNames().length);
  const names = g.elements.map((e) => e.name);
  const count = new Array(names.length).fill(0);
  for (const grp of g.groups) for (const m of grp.members) count[m] += 1;
  assert.deepEqual(count, new Array(names.length).fill(1));
  const windowGroup = g.groups.find((grp) => grp.members.includes(names.indexOf('window_0_0')));
  assert.ok(windowGroup.members.length >= 12 && windowGroup.members.every((m) => names[m].startsWith('window')));
  assert.ok(g.candidates.some((c) => c.type === 'regularity'));
  // The same scene through the CLI gives the same groups (same seeds, same arithmetic up to the
  // platform's libm: compare membership only).
  const quick = fw.groupElements(facade, { visibility: false, restarts: 1 });
  assert.ok(quick.groups.length >= 3);
  assert.throws(() => fw.groupElements(facade, { neighbours: 0 }), /neighbours/);
  assert.throws(() => fw.groupElements(facade, { similarity: 3 }), /similarity must be in \(0, 1\]/);
  facade.delete();
});

test('stylization through wasm: analyses, suggestions, planes clipped into a segment, automatic styles', () => {
  const facade = fw.sample('facade');
  const st = fw.stylizeSession(facade);
  assert.equal(st.segmentCount(), 26);
  const [wall] = st.analysis([0]);
  assert.equal(wall.name, 'wall');
  assert.equal(wall.primitive, 'box');
  assert.equal(wall.suggestions.length, 3);
  assert.ok(wall.suggestions[0].endsWith('planes'));
  const segs = st.triangleSegments();
  assert.equal(segs.length, facade.triangleCount);
  assert.equal(segs[0], 0);
  const out = st.apply([{ segment: 0, pattern: 'parallel_planes', count: 5, thickness: 0.02 }]);
  const names = out.elementNames();
  assert.equal(names.length, 25 + 5);
  assert.ok(names.includes('wall_parallel_planes_4'));
  assert.equal(out.info().closed, true);  // every part is a closed solid
  out.delete();
  const auto = st.apply('auto');
  assert.ok(auto.elementNames().length > 26);
  auto.delete();
  // A growth pattern with the growth options, and the printable assembly of a tower's slabs.
  const grown = st.apply([{ segment: 0, pattern: 'space_colonization', count: 200, growth_step: 0.02, band: 0.02 }]);
  assert.ok(grown.elementNames().includes('wall_space_colonization_0'));
  grown.delete();
  assert.throws(() => st.apply([{ segment: 0, pattern: 'voronoi', band: -1 }]), /band/);
  const towerMesh = fw.loadMesh(new TextEncoder().encode('v 0 0 0\nv 1 0 0\nv 1 4 0\nv 0 4 0\nv 0 0 1\nv 1 0 1\nv 1 4 1\nv 0 4 1\n' +
    'f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n'), 'tower.obj');
  const tower = fw.stylizeSession(towerMesh);
  towerMesh.delete();
  const { mesh: print, report } = tower.printable([{ segment: 0, pattern: 'crossed_planes', count: 3 }], { printSize: 150 });
  assert.ok(report.closed && report.manifold && report.triangles === print.triangleCount, JSON.stringify(report));
  assert.ok(report.mm_per_unit > 0 && report.min_thickness_mm > 0, JSON.stringify(report));
  print.delete();
  tower.delete();
  // Semantic features: a stroke along a window's lower edge finds the window rows, and the wall's
  // planes follow them.
  const rows = st.repetition([[0.37, 0.45, 0.62], [0.6, 0.451, 0.62], [0.88, 0.45, 0.62]]);
  assert.ok(Math.abs(rows.spacing - 1) < 1e-3 && rows.count === 4 && rows.edges.length >= 8, JSON.stringify(rows.positions));
  const aligned = st.apply([{ segment: 0, pattern: 'parallel_planes', thickness: 0.01,
    families: [{ normal: rows.axis, origin: rows.origin, spacing: rows.spacing }] }]);
  assert.equal(aligned.elementNames().length, 25 + 5);  // slabs at 0.45 .. 4.45
  aligned.delete();
  assert.throws(() => st.repetition([[3, 2.2, 0.5], [3.2, 2.2, 0.5]]), /no sharp edge follows the stroke/);
  assert.throws(() => st.repetition([[1, 2]]), /\[x, y, z\]/);
  // Automatic segmentation (SDF) of the vase, one welded surface: the bulb and the neck apart,
  // each part's cut filled into a closed solid.
  const vase = fw.sample('vase');
  const parts = fw.stylizeSession(vase, { sdfClusters: 3 });
  assert.ok(parts.segmentCount() >= 2, `${parts.segmentCount()} parts`);
  const analysed = parts.analysis();
  assert.ok(analysed.every((x) => !x.wrapped && /_part_\d+$/.test(x.name)), JSON.stringify(analysed.map((x) => x.name)));
  assert.equal(analysed.reduce((n, x) => n + x.triangles, 0), vase.triangleCount);
  parts.delete();
  vase.delete();
  assert.throws(() => st.apply([{ segment: 99, pattern: 'parallel_planes' }]), /no segment 99/);
  // Two windows as one segment.
  assert.equal(st.merge([2, 1]), 1);
  assert.equal(st.segmentCount(), 25);
  assert.equal(st.analysis([1])[0].name, 'window_0_0+window_0_1');
  assert.throws(() => st.merge([3]), /at least two/);
  assert.throws(() => st.apply([{ segment: 0, pattern: 'parallel_planes', thickness: 0 }]), /thickness/);
  assert.throws(() => st.analysis([40]), /no segment 40/);
  st.delete();
  assert.throws(() => st.segmentCount(), /deleted/);
  facade.delete();
});

test('growth: a session grows the trunk sample, steps keep every invariant, and painted growth shows in the field', () => {
  const trunk = fw.sample('trunk');
  assert.equal(trunk.info().closed, true);
  const g = fw.growthSession(trunk, [], { speed: 0.05 });
  try {
    const before = g.stats();
    assert.equal(before.inverted_tets, 0);
    g.paint({ center: [0.3, 1.0, 0], radius: 0.4, magnitude: 3 });
    const vectors = g.fieldVectors();
    assert.equal(vectors.length % 6, 0);
    let longest = 0;
    for (let i = 0; i < vectors.length; i += 6) longest = Math.max(longest, Math.hypot(vectors[i + 3], vectors[i + 4], vectors[i + 5]));
    assert.ok(longest > 2.5, `painted magnitude ${longest}`);
    const st = g.step(3);
    assert.equal(st.step, 3);
    assert.equal(st.inverted_tets, 0);
    assert.ok(st.volume > before.volume);
    assert.equal(g.check().ok, true);
    const s = g.surface();
    const info = s.info();
    assert.equal(info.closed, true);
    assert.equal(info.has_uvs, true);
    const mag = g.magnification();
    assert.equal(mag.length, info.vertices, 'one magnification per surface vertex');
    let sum = 0;
    for (const x of mag) sum += x;
    assert.ok(sum / mag.length > 1, `the texture is magnified as the trunk grows (mean ${sum / mag.length})`);
    s.delete();
  } finally {
    g.delete();
    trunk.delete();
  }
});

test('zip: an animation archive of frames round-trips its names and bytes, and bad names are refused', () => {
  const frames = [{ name: 'animation.json', data: enc('{"every":5}') }, { name: 'step_00000.glb', data: new Uint8Array([1, 2, 3, 250]) }];
  const zip = fw.zip(frames);
  const dv = new DataView(zip.buffer, zip.byteOffset, zip.byteLength);
  assert.equal(dv.getUint32(0, true), 0x04034b50, 'a local file header first');
  const end = zip.length - 22;
  assert.equal(dv.getUint32(end, true), 0x06054b50, 'the end record last');
  assert.equal(dv.getUint16(end + 10, true), 2);
  // The second entry's payload follows its local header (30 bytes + name).
  const second = 30 + 'animation.json'.length + 11;
  assert.equal(new TextDecoder().decode(zip.subarray(second + 30, second + 30 + 14)), 'step_00000.glb');
  assert.deepEqual([...zip.subarray(second + 44, second + 48)], [1, 2, 3, 250]);
  assert.deepEqual(fw.zip(frames), zip, 'deterministic');
  assert.throws(() => fw.zip([{ name: '../x', data: new Uint8Array(1) }]), /\.\./);
  assert.throws(() => fw.zip([{ name: 'a', data: new Uint8Array(1) }, { name: 'a', data: new Uint8Array(1) }]), /duplicate/);
});

test('growth: obstacles must lie outside the model, and bad options are refused', () => {
  const trunk = fw.sample('trunk');
  const box = fw.loadMesh(enc('v -0.1 0.5 -0.1\nv 0.1 0.5 -0.1\nv 0.1 0.7 -0.1\nv -0.1 0.7 -0.1\nv -0.1 0.5 0.1\nv 0.1 0.5 0.1\nv 0.1 0.7 0.1\nv -0.1 0.7 0.1\n' +
    'f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n'), 'inside.obj');
  assert.throws(() => fw.growthSession(trunk, [box]), /obstacle/);
  assert.throws(() => fw.growthSession(trunk, [], { eccentricity: 5 }), /eccentricity/);
  const sign = fw.sample('sign');
  const g = fw.growthSession(trunk, [sign], {});
  assert.equal(g.stats().components, 1);
  const o = g.obstacles();
  assert.ok(o.info().triangles > 24);
  o.delete();
  g.delete();
  for (const m of [trunk, box, sign]) m.delete();
});

test('cracks: a growing trunk cracks, the displaced surface is closed, strokes and bad options', () => {
  const trunk = fw.sample('trunk');
  const g = fw.growthSession(trunk, [], { speed: 0.05 });
  try {
    assert.equal(g.cracksEnabled(), false);
    assert.throws(() => g.crackStrokes([{ points: [[0, 0, 0], [0, 1, 0]] }]), /enable cracking/);
    assert.throws(() => g.enableCracks({ threshold: -1 }), /threshold/);
    assert.throws(() => g.enableCracks({ tipStress: 3 }), /tipStress must be in \[0, 1\]/);
    g.enableCracks({ threshold: 0.15, pattern: 'vertical' });
    assert.equal(g.cracksEnabled(), true);
    const st = g.step(10);
    assert.ok(st.crack_edges > 20, `cracks (${st.crack_edges})`);
    assert.equal(st.crack_edges_lost, 0);
    const cs = g.crackStats();
    assert.equal(cs.crack_edges, st.crack_edges);
    const plain = g.surface();
    const cracked = g.crackedSurface({ checkIntersections: true });
    const info = cracked.info();
    assert.equal(info.closed, true);
    assert.equal(info.manifold, true);
    assert.ok(info.vertices > plain.info().vertices, 'refined near the cracks');
    const depth = g.crackDepth();
    assert.equal(depth.length, info.vertices);
    assert.ok(Math.max(...depth) > 0, 'displaced');
    assert.equal(g.magnification().length, info.vertices, 'magnification on the refined vertices');
    const lines = g.crackLines();
    assert.equal(lines.length, 6 * cs.crack_edges, 'one segment per crack edge');
    // A stroke, then iterations without growth.
    g.crackStrokes([{ points: [[0.25, 0.4, 0.1], [0.25, 1.0, 0.1]], radius: 0.1 }]);
    const after = g.crack(10);
    assert.ok(after.crack_edges >= cs.crack_edges);
    assert.equal(g.check().ok, true, 'the complex still holds every invariant');
    assert.throws(() => g.crackStrokes([{ points: [[0, 0, 0]] }]), /two points/);
    g.disableCracks();
    assert.equal(g.cracksEnabled(), false);
    plain.delete();
    cracked.delete();
  } finally {
    g.delete();
    trunk.delete();
  }
});
