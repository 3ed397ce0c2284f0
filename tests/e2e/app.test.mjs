// Browser end-to-end tests: headless Debian Chromium driven by playwright-core against the real
// server, wasm module and worker. Screenshots land in build/e2e/ for a person to look at.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, readFileSync } from 'node:fs';
import zlib from 'node:zlib';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const root = resolve(fileURLToPath(new URL('../..', import.meta.url)));
const shots = join(root, 'build', 'e2e');
mkdirSync(shots, { recursive: true });
let server, baseUrl, context, page, profile;
// FORMWERK_E2E_ISOLATION=off serves the app without COOP/COEP, so that every test runs on the
// single-threaded wasm build that embedding pages get (scripts/test browser-single does this).
const isolated = process.env.FORMWERK_E2E_ISOLATION !== 'off';
const consoleErrors = [];

// The app's server on a free port: the process and the URL it prints.
async function startServer(...extra) {
  const proc = spawn(process.execPath, [join(root, 'scripts', 'server.mjs'), '--port', '0', ...extra], { stdio: ['ignore', 'pipe', 'inherit'] });
  const url = await new Promise((ok, fail) => {
    let out = '';
    proc.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/localhost:(\d+)\//);
      if (m) ok(m[0]);
    });
    proc.on('exit', (code) => fail(new Error(`server exited with ${code}`)));
  });
  return { proc, url };
}

before(async () => {
  ({ proc: server, url: baseUrl } = await startServer(...(isolated ? [] : ['--no-isolation'])));
  profile = mkdtempSync(join(tmpdir(), 'formwerk-chromium-'));
  context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1100, height: 700 },
    acceptDownloads: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  page = context.pages()[0] || (await context.newPage());
  // RGBA pixels of a base64 PNG, for the pixel checks below.
  await page.addInitScript(() => {
    window.decodePng = async (b64) => {
      const img = new Image();
      img.src = 'data:image/png;base64,' + b64;
      await img.decode();
      const g = new OffscreenCanvas(img.width, img.height).getContext('2d');
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, img.width, img.height).data;
    };
  });
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
});

after(async () => {
  await context?.close();
  server?.kill();
  if (profile) rmSync(profile, { recursive: true, force: true });
});

// Fraction of canvas pixels that differ from the background, of leaf-green pixels and of strongly
// blue ones (the first Gestalt group colour).
async function canvasStats() {
  const png = await page.locator('#viewport canvas').screenshot();
  return page.evaluate(async (b64) => {
    const d = await window.decodePng(b64);
    let model = 0, green = 0, blue = 0;
    const bg = [0x30, 0x35, 0x3c];
    for (let i = 0; i < d.length; i += 4) {
      const diff = Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]);
      if (diff > 30) model++;
      if (d[i + 1] > d[i] + 25 && d[i + 1] > d[i + 2] + 25) green++;
      if (d[i + 2] > d[i] + 60) blue++;
    }
    const n = d.length / 4;
    return { model: model / n, green: green / n, blue: blue / n };
  }, png.toString('base64'));
}

async function dropFile(name, text) {
  await page.evaluate(([fileName, content]) => {
    const dt = new DataTransfer();
    dt.items.add(new File([content], fileName, { type: 'application/octet-stream' }));
    const target = document.getElementById('viewport');
    for (const type of ['dragenter', 'dragover', 'drop']) {
      target.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
    }
  }, [name, text]);
}

// Drops several files at once, as a file manager does: [{name, bytes (Buffer)}].
async function dropFiles(files) {
  await page.evaluate((list) => {
    const dt = new DataTransfer();
    for (const f of list) {
      const bin = atob(f.b64);
      const bytes = new Uint8Array(bin.length);
      for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
      dt.items.add(new File([bytes], f.name, { type: 'application/octet-stream' }));
    }
    const target = document.getElementById('viewport');
    for (const type of ['dragenter', 'dragover', 'drop']) {
      target.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
    }
  }, files.map((f) => ({ name: f.name, b64: f.bytes.toString('base64') })));
}

// A ZIP archive with deflated entries, as file managers write them: [{name, bytes}].
function makeZip(entries) {
  const locals = [], centrals = [];
  let offset = 0;
  for (const e of entries) {
    const name = Buffer.from(e.name), data = zlib.deflateRawSync(e.bytes), crc = zlib.crc32(e.bytes);
    const local = Buffer.alloc(30);
    local.writeUInt32LE(0x04034b50, 0); local.writeUInt16LE(20, 4); local.writeUInt16LE(8, 8);
    local.writeUInt32LE(crc, 14); local.writeUInt32LE(data.length, 18); local.writeUInt32LE(e.bytes.length, 22);
    local.writeUInt16LE(name.length, 26);
    const central = Buffer.alloc(46);
    central.writeUInt32LE(0x02014b50, 0); central.writeUInt16LE(20, 4); central.writeUInt16LE(20, 6); central.writeUInt16LE(8, 10);
    central.writeUInt32LE(crc, 16); central.writeUInt32LE(data.length, 20); central.writeUInt32LE(e.bytes.length, 24);
    central.writeUInt16LE(name.length, 28); central.writeUInt32LE(offset, 42);
    locals.push(local, name, data);
    centrals.push(central, name);
    offset += 30 + name.length + data.length;
  }
  const dir = Buffer.concat(centrals), end = Buffer.alloc(22);
  end.writeUInt32LE(0x06054b50, 0); end.writeUInt16LE(entries.length, 8); end.writeUInt16LE(entries.length, 10);
  end.writeUInt32LE(dir.length, 12); end.writeUInt32LE(offset, 16);
  return Buffer.concat([...locals, dir, end]);
}

// The files of a real model (tests/data/real/manifest.json) with everything beside it.
const realFolder = (relative) => join(root, relative);
function realFiles(folder, names) {
  return names.map((name) => ({ name, bytes: readFileSync(join(realFolder(folder), name)) }));
}

const CUBE_OBJ = `# two boxes as groups
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
g left_box
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
v 2 0 0
v 3 0 0
v 3 1 0
v 2 1 0
v 2 0 1
v 3 0 1
v 3 1 1
v 2 1 1
g right_box
f 9 12 11 10
f 13 14 15 16
f 9 10 14 13
f 10 11 15 14
f 11 12 16 15
f 12 9 13 16
`;

test('the app loads and renders the built-in tree sample', async () => {
  await page.goto(baseUrl);
  await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60000 });
  assert.equal(await page.evaluate(() => document.body.dataset.model), 'tree');
  await page.waitForTimeout(800); // a few frames for SwiftShader
  await page.screenshot({ path: join(shots, 'tree.png') });
  const s = await canvasStats();
  assert.ok(s.model > 0.05, `model covers only ${(s.model * 100).toFixed(1)}% of the view`);
  assert.ok(s.green > 0.01, `leaves (green pixels) cover only ${(s.green * 100).toFixed(2)}%`);
  const info = await page.locator('#info-list').innerText();
  assert.match(info, /Elements\s+3\b/);
  assert.equal(await page.locator('#error').isHidden(), true);
  // An isolated page's worker runs the threaded build on every core (at most 16), another the
  // single-threaded build.
  assert.equal(await page.evaluate(() => self.crossOriginIsolated), isolated);
  const cores = await page.evaluate(() => navigator.hardwareConcurrency);
  const n = isolated ? Math.min(16, cores) : 1;
  assert.equal(await page.locator('#engine-info').innerText(), `wasm · ${n} thread${n === 1 ? '' : 's'}`);
});

test('the page\'s option controls show the core\'s defaults and ranges; a bad value is refused by the core, by name', async () => {
  await page.goto(baseUrl);
  await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60000 });
  const controls = await page.evaluate(() => {
    const schema = window.formwerkApp.optionSchema();
    return [...document.querySelectorAll('[data-option]')].map((el) => {
      const [name, key] = el.dataset.option.split('.');
      return { id: el.id, type: el.type, value: el.value, min: el.min, max: el.max, scale: el.dataset.optionScale === 'pi' ? Math.PI : 1,
        spec: schema[name]?.options.find((o) => o.key === key) ?? null };
    });
  });
  assert.ok(controls.length >= 20, `${controls.length} controls carry an option`);
  for (const c of controls) {
    assert.ok(c.spec, `${c.id} names an option of the schema`);
    if (c.id === 'stylize-lobes') continue;  // the sample shown (crown: 4) sets it
    const shown = (v) => +(v / c.scale).toPrecision(12);
    if (c.spec.type === 'numbers') assert.equal(c.value, c.spec.default.map(shown).join(','), c.id);
    else if (c.spec.type === 'choice') assert.equal(c.value, c.spec.default, c.id);
    else assert.equal(Number(c.value), shown(c.spec.default), `${c.id}: the core's default`);
    if (c.type === 'number') {
      if (c.spec.min !== undefined) assert.equal(Number(c.min), shown(c.spec.min), `${c.id}: the core's minimum`);
      if (c.spec.max !== undefined) assert.equal(Number(c.max), shown(c.spec.max), `${c.id}: the core's maximum`);
    } else if (c.type === 'range') {
      if (c.spec.min !== undefined) assert.ok(Number(c.min) >= shown(c.spec.min) - 1e-9, `${c.id}: the slider stays in the core's range`);
      if (c.spec.max !== undefined) assert.ok(Number(c.max) <= shown(c.spec.max) + 1e-9, `${c.id}: the slider stays in the core's range`);
    }
  }
  // The page does not check the levels itself: the core refuses them and names the option.
  await page.click('[data-tab="lod"]');
  await page.fill('#lod-levels', '0.01,5');
  await page.click('#lod-build');
  await page.waitForFunction(() => /levels must be 1 to 8 numbers in \(0, 1\) unit-cube units, got 0.01,5/.test(document.body.dataset.error || ''), null, { timeout: 20000 });
  assert.equal(await page.evaluate(() => document.body.dataset.model), 'tree', 'the model stays');
  await page.click('#error-close');
  await page.click('[data-tab="info"]');  // the tests after this one start on the Info tab
});

test('without cross-origin isolation the app runs the single-threaded build', async () => {
  const { proc: plain, url } = await startServer('--no-isolation');
  const other = await context.newPage();
  try {
    await other.goto(url + '?sample=torus');
    await other.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60000 });
    assert.equal(await other.evaluate(() => self.crossOriginIsolated), false);
    assert.equal(await other.locator('#engine-info').innerText(), 'wasm · 1 thread');
    assert.equal(await other.evaluate(() => document.body.dataset.model), 'torus');
    assert.equal(await other.locator('#error').isHidden(), true);
  } finally {
    await other.close();
    plain.kill();
  }
});

test('clicking the model picks and names an element', async () => {
  const box = await page.locator('#viewport canvas').boundingBox();
  // Element 0 is the trunk; its centroid lies inside it (a tube), so the click hits it unless a
  // leaf is in front, which is a valid pick too.
  const at = await page.evaluate(() => window.formwerkApp.elementScreenPosition(0));
  assert.ok(at, 'the trunk is not in view');
  await page.mouse.click(box.x + at.x, box.y + at.y);
  await page.waitForFunction(() => document.body.dataset.selected, null, { timeout: 5000 });
  const name = await page.evaluate(() => document.body.dataset.selected);
  assert.match(name, /^(trunk|branches|leaves)$/);
  assert.match(await page.locator('#selection').innerText(), new RegExp(name));
  await page.screenshot({ path: join(shots, 'picked.png') });
  // Clicking the empty background clears the selection.
  await page.mouse.click(box.x + 10, box.y + 10);
  await page.waitForFunction(() => document.body.dataset.selected === '', null, { timeout: 5000 });
});

test('dropping an OBJ file loads it with its groups as elements', async () => {
  await dropFile('boxes.obj', CUBE_OBJ);
  await page.waitForFunction(() => document.body.dataset.model === 'boxes.obj', null, { timeout: 20000 });
  await page.waitForTimeout(500);
  await page.screenshot({ path: join(shots, 'boxes.png') });
  const items = await page.locator('#element-list li').allInnerTexts();
  assert.deepEqual(items, ['left_box (12)', 'right_box (12)']);
  assert.match(await page.locator('#info-list').innerText(), /Closed\s+yes/);
  const s = await canvasStats();
  assert.ok(s.model > 0.03, `boxes cover only ${(s.model * 100).toFixed(1)}%`);
});

test('a malformed file shows an error and keeps the current model', async () => {
  await dropFile('broken.obj', 'v 0 0 0\nv 1 0 0\nf 1 2 9\n');
  await page.waitForSelector('#error:not([hidden])', { timeout: 20000 });
  const message = await page.locator('#error-text').innerText();
  assert.match(message, /broken\.obj/);
  assert.match(message, /out of range/);
  assert.equal(await page.evaluate(() => document.body.dataset.model), 'boxes.obj');
  await page.screenshot({ path: join(shots, 'error.png') });
  const s = await canvasStats();
  assert.ok(s.model > 0.03, 'the previous model is no longer shown');
  await dropFile('notes.txt', 'hello');
  await page.waitForFunction(() => /no model among the files given \(notes\.txt\); supported: \.gltf/.test(document.body.dataset.error), null, { timeout: 5000 });
  await page.click('#error-close');
});

test('a .gltf dropped with its .bin and texture opens with its nodes as elements; alone it names what is missing', async () => {
  const truck = realFiles('.deps/draco-src/testdata/CesiumMilkTruck/glTF', ['CesiumMilkTruck.gltf', 'CesiumMilkTruck0.bin', 'CesiumMilkTruck.png']);
  await dropFiles(truck);
  await page.waitForFunction(() => document.body.dataset.model === 'CesiumMilkTruck.gltf', null, { timeout: 30000 });
  await page.waitForTimeout(500);
  await page.screenshot({ path: join(shots, 'real-milk-truck.png') });
  const items = await page.locator('#element-list li').allInnerTexts();
  assert.deepEqual(items.sort(), ['Cesium_Milk_Truck (2088)', 'Wheels (768)', 'Wheels#1 (768)']);
  assert.doesNotMatch(await page.locator('#info-list').innerText(), /Read with/);
  const s = await canvasStats();
  assert.ok(s.model > 0.03, `the truck covers only ${(s.model * 100).toFixed(1)}%`);
  // The .gltf alone: a readable error that names the buffer; the truck stays.
  await dropFiles(truck.slice(0, 1));
  await page.waitForSelector('#error:not([hidden])', { timeout: 20000 });
  assert.match(await page.locator('#error-text').innerText(), /CesiumMilkTruck\.gltf: .*CesiumMilkTruck0\.bin/);
  assert.equal(await page.evaluate(() => document.body.dataset.model), 'CesiumMilkTruck.gltf');
  await page.click('#error-close');
});

test('an OBJ dropped with its .mtl and textures opens with its groups and materials', async () => {
  await dropFiles(realFiles('.deps/assimp-src/test/models/OBJ',
    ['spider.obj', 'spider.mtl', 'wal67ar_small.jpg', 'wal69ar_small.jpg', 'SpiderTex.jpg', 'drkwood2.jpg', 'engineflare1.jpg']));
  await page.waitForFunction(() => document.body.dataset.model === 'spider.obj', null, { timeout: 30000 });
  await page.waitForTimeout(500);
  await page.screenshot({ path: join(shots, 'real-spider.png') });
  assert.equal(await page.evaluate(() => document.body.dataset.elements), '19');
  const info = await page.locator('#info-list').innerText();
  assert.match(info, /Materials\s+.*Skin/);
  assert.doesNotMatch(info, /Read with/);
  const s = await canvasStats();
  assert.ok(s.model > 0.02, `the spider covers only ${(s.model * 100).toFixed(1)}%`);
});

test('Open folder picks the model in a folder with the files beside it', async () => {
  await page.setInputFiles('#folder-input', realFolder('.deps/draco-src/testdata/Lantern/glTF'));
  await page.waitForFunction(() => document.body.dataset.model === 'Lantern.gltf', null, { timeout: 60000 });
  await page.waitForTimeout(500);
  await page.screenshot({ path: join(shots, 'real-lantern-folder.png') });
  assert.equal(await page.evaluate(() => document.body.dataset.elements), '3');
  assert.doesNotMatch(await page.locator('#info-list').innerText(), /Read with/);
});

test('a ZIP of a .gltf and its files opens by drop', async () => {
  await dropFile('boxes.obj', CUBE_OBJ);
  await page.waitForFunction(() => document.body.dataset.model === 'boxes.obj', null, { timeout: 20000 });
  const zip = makeZip(realFiles('.deps/draco-src/testdata/CesiumMilkTruck/glTF', ['CesiumMilkTruck.gltf', 'CesiumMilkTruck0.bin', 'CesiumMilkTruck.png'])
    .map((f) => ({ name: `truck/${f.name}`, bytes: f.bytes })));
  await dropFiles([{ name: 'truck.zip', bytes: zip }]);
  await page.waitForFunction(() => document.body.dataset.model === 'CesiumMilkTruck.gltf' && document.body.dataset.elements === '3', null, { timeout: 30000 });
  await page.screenshot({ path: join(shots, 'real-milk-truck-zip.png') });
  // Back to the boxes for the tests that follow.
  await dropFile('boxes.obj', CUBE_OBJ);
  await page.waitForFunction(() => document.body.dataset.model === 'boxes.obj', null, { timeout: 20000 });
});

test('the Open button reads a file and the wireframe toggle changes the rendering', async () => {
  const stl = 'solid t\n' + [[0, 0, 0, 1, 0, 0, 0, 1, 0], [0, 0, 0, 0, 1, 0, 0, 0, 1], [0, 0, 0, 0, 0, 1, 1, 0, 0], [1, 0, 0, 0, 0, 1, 0, 1, 0]]
    .map((f) => `facet normal 0 0 0\nouter loop\n${[0, 3, 6].map((i) => `vertex ${f[i]} ${f[i + 1]} ${f[i + 2]}`).join('\n')}\nendloop\nendfacet\n`).join('') + 'endsolid t\n';
  await page.setInputFiles('#file-input', { name: 'tet.stl', mimeType: 'model/stl', buffer: Buffer.from(stl) });
  await page.waitForFunction(() => document.body.dataset.model === 'tet.stl', null, { timeout: 20000 });
  assert.match(await page.locator('#info-list').innerText(), /Triangles\s+4/);
  await page.waitForTimeout(300);
  const solid = await canvasStats();
  await page.check('#wireframe-toggle');
  await page.waitForTimeout(300);
  await page.screenshot({ path: join(shots, 'wireframe.png') });
  const wire = await canvasStats();
  assert.ok(wire.model < solid.model * 0.6, `wireframe covers ${wire.model} vs solid ${solid.model}`);
  await page.uncheck('#wireframe-toggle');
  // Back to the boxes for the export test.
  await dropFile('boxes.obj', CUBE_OBJ);
  await page.waitForFunction(() => document.body.dataset.model === 'boxes.obj', null, { timeout: 20000 });
});

test('every built-in sample renders', async () => {
  for (const name of ['conifer', 'facade', 'temple', 'torus']) {
    await page.selectOption('#sample-select', name);
    await page.waitForFunction((n) => document.body.dataset.model === n, name, { timeout: 20000 });
    await page.waitForTimeout(400);
    await page.screenshot({ path: join(shots, `${name}.png`) });
    const s = await canvasStats();
    assert.ok(s.model > 0.05, `${name} covers only ${(s.model * 100).toFixed(1)}% of the view`);
  }
  await dropFile('boxes.obj', CUBE_OBJ);
  await page.waitForFunction(() => document.body.dataset.model === 'boxes.obj', null, { timeout: 20000 });
});

test('export downloads a GLB of the current model', async () => {
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-button')]);
  assert.equal(download.suggestedFilename(), 'boxes.glb');
  const path = await download.path();
  const bytes = readFileSync(path);
  assert.equal(bytes.subarray(0, 4).toString('latin1'), 'glTF');
});

test('a long computation shows progress and can be cancelled without losing the model', async () => {
  await page.selectOption('#sample-select', 'torus');
  await page.waitForFunction(() => document.body.dataset.model === 'torus', null, { timeout: 20000 });
  await page.fill('#tet-volume', '0.00002'); // ~120k tets: seconds of work in wasm
  await page.click('#tet-button');
  await page.waitForSelector('#progress:not([hidden])', { timeout: 5000 });
  assert.match(await page.locator('#progress-text').innerText(), /tetrahedralising|tetrahedralize/);
  await page.screenshot({ path: join(shots, 'progress.png') });
  await page.click('#cancel-button');
  await page.waitForSelector('#progress', { state: 'hidden', timeout: 5000 });
  assert.equal(await page.locator('#error').isHidden(), true);
  // The restarted worker has the model again: a quick tetrahedralisation works.
  await page.fill('#tet-volume', '0');
  await page.click('#tet-button');
  await page.waitForFunction(() => /tets/.test(document.getElementById('tet-result').textContent), null, { timeout: 30000 });
  assert.match(await page.locator('#tet-result').innerText(), /\d[\d,]* tets/);
  assert.equal(await page.evaluate(() => document.body.dataset.model), 'torus');
});

test('the LoD tab builds, shows, evaluates and downloads billboard-cloud levels', async () => {
  await page.selectOption('#sample-select', 'tree');
  await page.waitForFunction(() => document.body.dataset.model === 'tree', null, { timeout: 20000 });
  await page.click('.tabs button[data-tab="lod"]');
  await page.fill('#lod-levels', '0.025,0.035');
  await page.click('#lod-build');
  await page.waitForFunction(() => document.body.dataset.lods === '2', null, { timeout: 120000 });
  await page.waitForTimeout(800);
  await page.screenshot({ path: join(shots, 'lod-levels.png') });
  const rows = await page.locator('#lod-table tr').allInnerTexts();
  assert.equal(rows.length, 4);  // header, original, lod1, lod2
  const tris = rows.slice(1).map((r) => Number(r.split('\t')[1].replace(/,/g, '')));
  assert.ok(tris[0] > tris[1] && tris[1] > tris[2], `triangles ${tris}`);
  const s = await canvasStats();
  assert.ok(s.green > 0.02, 'the levels show foliage');
  await page.click('#lod-evaluate');
  await page.waitForFunction(() => document.body.dataset.lodEvaluated === '1', null, { timeout: 120000 });
  const evaluated = await page.locator('#lod-table tr').allInnerTexts();
  const f1 = Number(evaluated[3].split('\t')[3]);
  assert.ok(f1 > 0.85 && f1 <= 1, `F1 of lod2: ${f1}`);
  assert.equal(await page.locator('#lod-boxplot').isVisible(), true);
  await page.screenshot({ path: join(shots, 'lod-evaluated.png') });
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#lod-download')]);
  const bytes = readFileSync(await download.path());
  assert.equal(bytes.subarray(0, 4).toString('latin1'), 'glTF');
  assert.ok(bytes.includes('MSFT_lod'));
  // Forest view: 300 instances, near ones at full detail, far ones at coarser levels.
  await page.click('#lod-forest');
  await page.waitForFunction(() => document.body.dataset.forest === '1', null, { timeout: 10000 });
  await page.waitForTimeout(1500);
  const forest = await page.evaluate(() => window.formwerkApp.forestState());
  assert.equal(forest.trees, 300);
  assert.equal(forest.counts.reduce((a, b) => a + b, 0), 300);
  assert.ok(forest.counts[forest.counts.length - 1] > 0, `far trees use the coarsest level: ${forest.counts}`);
  assert.ok(forest.triangles < 300 * 13192 / 2, 'the forest costs far less than 300 full trees');
  assert.match(await page.locator('#forest-stats').innerText(), /300 trees, [\d,]+ triangles/);
  await page.screenshot({ path: join(shots, 'forest.png') });
  await page.check('#lod-forest-colour');
  await page.waitForTimeout(800);
  await page.screenshot({ path: join(shots, 'forest-colour.png') });
  await page.click('#lod-forest');
  await page.waitForFunction(() => document.body.dataset.forest === '', null, { timeout: 10000 });
  await page.selectOption('#lod-show', 'lod2');
  await page.waitForTimeout(400);
  await page.click('#lod-overlay-button');
  await page.waitForFunction(() => document.body.dataset.lodOverlay === '2', null, { timeout: 60000 });
  const classes = await page.evaluate(() => {
    const d = document.getElementById('lod-overlay').getContext('2d').getImageData(0, 0, 256, 256).data;
    const n = { tp: 0, fn: 0, fp: 0 };
    for (let i = 0; i < d.length; i += 4) {
      if (!d[i + 3]) continue;
      if (d[i] === 200) n.tp++; else if (d[i] === 128) n.fn++; else if (d[i] === 0) n.fp++;
    }
    return n;
  });
  // The overlay's own F1 (2 tp / (2 tp + fn + fp)): level 2 of the sample tree scores about 0.9.
  assert.ok((2 * classes.tp) / (2 * classes.tp + classes.fn + classes.fp) > 0.85, JSON.stringify(classes));
  assert.ok(classes.fn + classes.fp > 0, 'a simplified level differs somewhere');
  await page.screenshot({ path: join(shots, 'lod2-alone.png') });
  // A model without foliage gives a readable error and stays on screen.
  await page.selectOption('#sample-select', 'torus');
  await page.waitForFunction(() => document.body.dataset.model === 'torus', null, { timeout: 20000 });
  await page.click('#lod-build');
  await page.waitForSelector('#error:not([hidden])', { timeout: 20000 });
  assert.match(await page.locator('#error-text').innerText(), /no foliage/);
  assert.equal(await page.evaluate(() => document.body.dataset.model), 'torus');
  await page.click('#error-close');
  await page.click('.tabs button[data-tab="info"]');
});

test("three.js's GLTFLoader loads the LoD chain with MSFT_lod", async () => {
  const out = mkdtempSync(join(tmpdir(), 'formwerk-lod-'));
  const bin = join(root, 'build', 'native', 'bin', 'formwerk');
  const tree = join(out, 'tree.glb');
  assert.equal(spawnSync(bin, ['sample', 'tree', '-o', tree]).status, 0);
  assert.equal(spawnSync(bin, ['lod', tree, '-o', out, '--levels', '0.02,0.04']).status, 0);
  const b64 = readFileSync(join(out, 'chain.glb')).toString('base64');
  const result = await page.evaluate(async (data) => {
    const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
    const bytes = Uint8Array.from(atob(data), (c) => c.charCodeAt(0));
    const gltf = await new GLTFLoader().parseAsync(bytes.buffer, '');
    let meshes = 0, textured = 0;
    gltf.scene.traverse((o) => { if (o.isMesh) { meshes++; if (o.material.map) textured++; } });
    const json = gltf.parser.json;
    const root = json.nodes[json.scenes[0].nodes[0]];
    return { meshes, textured, lod: root.extensions?.MSFT_lod?.ids?.length ?? 0,
      coverage: root.extras?.MSFT_screencoverage ?? [], used: json.extensionsUsed ?? [] };
  }, b64);
  rmSync(out, { recursive: true, force: true });
  assert.ok(result.meshes >= 2, `meshes ${result.meshes}`);
  assert.ok(result.textured >= 1);
  assert.equal(result.lod, 1);
  assert.equal(result.coverage.length, 2);
  assert.ok(result.used.includes('MSFT_lod'));
});

test('the Gestalt tab groups the facade and names the group under the pointer', async () => {
  await page.selectOption('#sample-select', 'facade');
  await page.waitForFunction(() => document.body.dataset.model === 'facade', null, { timeout: 20000 });
  await page.click('.tabs button[data-tab="gestalt"]');
  await page.waitForTimeout(300);
  const before = await canvasStats();
  await page.click('#gestalt-run');
  await page.waitForFunction(() => document.body.dataset.groups && Number(document.body.dataset.groups) >= 1, null, { timeout: 60000 });
  const summary = await page.textContent('#gestalt-summary');
  assert.match(summary, /26 elements/);
  const items = await page.$$eval('#gestalt-groups li', (lis) => lis.map((li) => li.textContent));
  assert.ok(items.some((t) => /grid of 4 rows × 6: 24 elements \(window/.test(t)), items.join(' | '));
  await page.waitForTimeout(500);
  // The windows take the first group colour; nothing was that blue before.
  await page.locator('#viewport canvas').screenshot({ path: join(shots, 'gestalt.png') });
  const after = await canvasStats();
  assert.ok(before.blue < 0.002, `blue before ${before.blue}`);
  assert.ok(after.blue > 0.03, `blue after ${after.blue}`);
  // Sweep the pointer until it rests on a window: the hover line names its group.
  const box = await page.locator('#viewport canvas').boundingBox();
  let found = '';
  for (let y = 0.3; y <= 0.7 && !found; y += 0.05)
    for (let x = 0.3; x <= 0.7 && !found; x += 0.04) {
      await page.mouse.move(box.x + x * box.width, box.y + y * box.height);
      found = await page.evaluate(() => (document.body.dataset.hoverGroup === 'regularity' ? document.getElementById('gestalt-hover').textContent : ''));
    }
  assert.match(found, /grid of 4 rows × 6: 24 elements/);
  await page.screenshot({ path: join(shots, 'gestalt-hover.png') });
});

// Fraction of pixels that differ clearly between two screenshots (PNG bytes) of the same size.
async function pixelChange(a, b) {
  return page.evaluate(async ([x, y]) => {
    const [p, q] = [await window.decodePng(x), await window.decodePng(y)];
    let n = 0;
    for (let i = 0; i < p.length; i += 4) if (Math.abs(p[i] - q[i]) + Math.abs(p[i + 1] - q[i + 1]) + Math.abs(p[i + 2] - q[i + 2]) > 40) n++;
    return n / (p.length / 4);
  }, [a.toString('base64'), b.toString('base64')]);
}

test('a closed stroke drawn over a window row embraces the row, with a gallery, undo and redo', async () => {
  await page.selectOption('#sample-select', 'torus');
  await page.waitForFunction(() => document.body.dataset.model === 'torus', null, { timeout: 20000 });
  await page.selectOption('#sample-select', 'facade');
  await page.waitForFunction(() => document.body.dataset.model === 'facade', null, { timeout: 20000 });
  await page.click('.tabs button[data-tab="gestalt"]');
  assert.equal(await page.getAttribute('#gestalt-sketch-mode', 'disabled'), '');  // no groups yet
  await page.click('#gestalt-run');
  await page.waitForFunction(() => Number(document.body.dataset.groups) >= 1, null, { timeout: 60000 });
  await page.evaluate(() => window.formwerkView.front());
  await page.waitForTimeout(300);
  const before = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'gestalt-sketch-before.png') });
  await page.click('#gestalt-sketch-mode');
  // A loop around the second window row (windows y 1.45..2.1, x 0.35..5.65, front at z 0.62).
  const corners = [[0.22, 1.34], [5.78, 1.34], [5.78, 2.21], [0.22, 2.21], [0.22, 1.36]];
  const pts = [];
  for (const [x, y] of corners) pts.push(await page.evaluate(([a, b]) => window.formwerkView.project(a, b, 0.62), [x, y]));
  await page.mouse.move(pts[0].x, pts[0].y);
  await page.mouse.down();
  for (const p of pts.slice(1)) await page.mouse.move(p.x, p.y, { steps: 12 });
  await page.mouse.up();
  await page.screenshot({ path: join(shots, 'gestalt-sketch-stroke.png') });
  assert.equal(await page.locator('#sketch-layer polyline').count(), 1);
  await page.click('#gestalt-sketch-apply');
  await page.waitForFunction(() => document.body.dataset.history === '1/0', null, { timeout: 60000 });
  // The row's six windows became one embracing element: 26 - 6 + 1.
  assert.equal(await page.evaluate(() => document.body.dataset.elements), '21');
  assert.match(await page.textContent('#gestalt-sketch-result'), /1 stroke set \(closed\) → embraced/);
  const alternatives = Number(await page.evaluate(() => document.body.dataset.gallery));
  assert.ok(alternatives >= 1);
  assert.equal(await page.locator('#gestalt-gallery img').count(), alternatives);
  assert.equal(await page.locator('#sketch-layer polyline').count(), 0);  // the strokes were used
  await page.waitForFunction(() => Number(document.body.dataset.groups) >= 1, null, { timeout: 60000 });  // regrouped
  await page.click('#gestalt-sketch-mode');  // back to orbiting
  await page.waitForTimeout(300);
  const after = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'gestalt-sketch-after.png') });
  await page.screenshot({ path: join(shots, 'gestalt-sketch-panel.png') });
  const changed = await pixelChange(before, after);
  assert.ok(changed > 0.005, `only ${changed} of the pixels changed`);
  // Transfer repeats the embrace on the three other rows, in the same undo step.
  await page.click('#gestalt-transfer');
  await page.waitForFunction(() => document.body.dataset.elements === '6', null, { timeout: 60000 });
  assert.match(await page.textContent('#gestalt-sketch-result'), /Repeated on 3 copies/);
  assert.equal(await page.evaluate(() => document.body.dataset.history), '1/0');
  await page.waitForFunction(() => Number(document.body.dataset.groups) >= 1, null, { timeout: 60000 });
  await page.waitForTimeout(300);
  await page.locator('#viewport canvas').screenshot({ path: join(shots, 'gestalt-transfer.png') });
  // Choosing the first alternative again takes the transfer back.
  await page.click('#gestalt-gallery button[data-index="0"]');
  await page.waitForFunction(() => document.body.dataset.elements === '21', null, { timeout: 60000 });
  // Undo restores the 26 elements, redo the abstraction.
  await page.click('#gestalt-undo');
  await page.waitForFunction(() => document.body.dataset.history === '0/1', null, { timeout: 30000 });
  assert.equal(await page.evaluate(() => document.body.dataset.elements), '26');
  await page.keyboard.press('Control+Shift+Z');
  await page.waitForFunction(() => document.body.dataset.history === '1/0', null, { timeout: 30000 });
  assert.equal(await page.evaluate(() => document.body.dataset.elements), '21');
  // The abstraction downloads as STL.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#gestalt-export-stl')]);
  assert.match(download.suggestedFilename(), /\.stl$/);
});

test('a direction stroke turns the window grid into columns, a cut halves them, a lasso auto-abstracts the lower rows', async () => {
  // Continues on the abstracted facade of the previous test: undo back to the sample first.
  await page.click('#gestalt-undo');
  await page.waitForFunction(() => document.body.dataset.history === '0/1', null, { timeout: 30000 });
  await page.waitForFunction(() => Number(document.body.dataset.groups) === 1, null, { timeout: 60000 });
  await page.evaluate(() => window.formwerkView.front());
  await page.waitForTimeout(200);
  const p = (x, y) => page.evaluate(([a, b]) => window.formwerkView.project(a, b, 0.62), [x, y]);
  // A vertical line: the grid becomes six columns of four.
  await page.click('#gestalt-direction-mode');
  const [lo, hi] = [await p(3, 0.6), await p(3, 3.8)];
  await page.mouse.move(lo.x, lo.y);
  await page.mouse.down();
  await page.mouse.move(hi.x, hi.y, { steps: 10 });
  await page.mouse.up();
  await page.waitForFunction(() => document.body.dataset.direction === '0.00,1.00,0.00' && Number(document.body.dataset.groups) === 6, null, { timeout: 60000 });
  const items = await page.$$eval('#gestalt-groups li', (lis) => lis.map((li) => li.textContent));
  assert.equal(items.length, 6);
  assert.ok(items.every((t) => /regularity: 4 elements/.test(t)), items.join(' | '));
  await page.locator('#viewport canvas').screenshot({ path: join(shots, 'gestalt-direction.png') });
  // A horizontal cut through the middle splits every column into two pairs.
  await page.click('#gestalt-cut-mode');
  const [l, r] = [await p(-0.3, 2.25), await p(6.3, 2.25)];
  await page.mouse.move(l.x, l.y);
  await page.mouse.down();
  await page.mouse.move(r.x, r.y, { steps: 10 });
  await page.mouse.up();
  await page.waitForFunction(() => Number(document.body.dataset.groups) === 12, null, { timeout: 30000 });
  await page.click('#gestalt-cut-mode');
  await page.locator('#viewport canvas').screenshot({ path: join(shots, 'gestalt-cut.png') });
  // A lasso around the two lowest rows, then automatic abstraction at the default degree.
  await page.click('#gestalt-lasso-mode');
  const loop = [await p(0.2, 0.3), await p(5.9, 0.3), await p(5.9, 2.25), await p(0.2, 2.25), await p(0.2, 0.32)];
  await page.mouse.move(loop[0].x, loop[0].y);
  await page.mouse.down();
  for (const q of loop.slice(1)) await page.mouse.move(q.x, q.y, { steps: 8 });
  await page.mouse.up();
  assert.equal(await page.locator('#sketch-layer polyline.lasso').count(), 1);
  await page.screenshot({ path: join(shots, 'gestalt-lasso.png') });
  await page.click('#gestalt-auto');
  await page.waitForFunction(() => document.body.dataset.history === '1/0', null, { timeout: 60000 });
  const elements = Number(await page.evaluate(() => document.body.dataset.elements));
  assert.ok(elements < 26 && elements >= 26 - 12 + 2, `elements ${elements}`);  // only the lassoed windows went
  assert.match(await page.textContent('#gestalt-auto-result'), /26 → \d+ elements/);
  await page.waitForFunction(() => Number(document.body.dataset.groups) >= 1, null, { timeout: 60000 });
  await page.waitForTimeout(300);
  await page.locator('#viewport canvas').screenshot({ path: join(shots, 'gestalt-auto.png') });
  await page.click('#gestalt-undo');
  await page.waitForFunction(() => document.body.dataset.history === '0/1', null, { timeout: 30000 });
  assert.equal(await page.evaluate(() => document.body.dataset.elements), '26');
});

// A fresh facade sample in the Stylize tab, seen from the front, its 26 segments analysed.
async function analysedFacade() {
  await page.selectOption('#sample-select', 'vase');  // a fresh facade, whatever was shown before
  await page.waitForFunction(() => document.body.dataset.model === 'vase', null, { timeout: 20000 });
  await page.selectOption('#sample-select', 'facade');
  await page.waitForFunction(() => document.body.dataset.model === 'facade' && document.body.dataset.elements === '26', null, { timeout: 20000 });
  await page.click('.tabs button[data-tab="stylize"]');
  await page.evaluate(() => window.formwerkView.front());
  await page.waitForTimeout(300);
  await page.click('#stylize-run');
  await page.waitForFunction(() => document.body.dataset.stylizeSegments === '26', null, { timeout: 60000 });
}

test('the Stylize tab analyses the facade, applies a suggested plane pattern to the wall, tunes it and removes it', async () => {
  await analysedFacade();
  assert.match(await page.textContent('#stylize-summary'), /26 segments: 26 box-like/);
  // Click the wall (between the windows): it becomes the chosen segment.
  const at = await page.evaluate(() => window.formwerkView.project(1.1, 1.25, 0.5));
  await page.mouse.click(at.x, at.y);
  await page.waitForFunction(() => document.body.dataset.stylizeSelected === 'wall', null, { timeout: 5000 });
  const suggestions = await page.$$eval('#stylize-suggestions button', (bs) => bs.map((b) => [b.dataset.pattern, b.disabled]));
  assert.equal(suggestions.length, 3);
  assert.ok(suggestions[0][0].endsWith('planes') && !suggestions[0][1], JSON.stringify(suggestions));
  assert.equal(await page.$$eval('#stylize-suggestions button svg.pattern-icon path', (ps) => ps.filter((p) => p.getAttribute('d')).length), 3);
  const before = await page.locator('#viewport canvas').screenshot();
  await page.click('#stylize-suggestions button[data-pattern="' + suggestions[0][0] + '"]');
  await page.waitForFunction(() => document.body.dataset.stylizeStyled === '1', null, { timeout: 30000 });
  const parts = Number(await page.evaluate(() => document.body.dataset.elements));
  assert.ok(parts > 26, `${parts} elements`);  // the wall became several slabs
  await page.waitForTimeout(400);
  const after = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'stylize.png') });
  assert.ok(await pixelChange(before, after) > 0.01);
  // A thicker slab from the slider (live), then the style removed: the model as it was.
  await page.fill('#stylize-count', '3');
  await page.dispatchEvent('#stylize-count', 'input');
  await page.waitForFunction((n) => Number(document.body.dataset.elements) === 25 + 3, parts, { timeout: 30000 });
  // The printable STL: the slabs, windows and cornice as one union, with its report.
  const download = page.waitForEvent('download', { timeout: 120000 });
  await page.click('#stylize-export-stl');
  const file = await download;
  assert.match(file.suggestedFilename(), /-print\.stl$/);
  await page.waitForFunction(() => document.body.dataset.stylizePrintable !== undefined, null, { timeout: 10000 });
  assert.match(await page.textContent('#stylize-result'), /Printable STL: .*closed/);
  await page.click('#stylize-unstyle');
  await page.waitForFunction(() => document.body.dataset.stylizeStyled === '0' && document.body.dataset.elements === '26', null, { timeout: 30000 });
  // A growth pattern from the selector: Voronoi struts grown inside the wall.
  await page.mouse.click(at.x, at.y);
  await page.waitForFunction(() => document.body.dataset.stylizeSelected === 'wall', null, { timeout: 5000 });
  await page.selectOption('#stylize-pattern', 'voronoi');
  await page.waitForFunction(() => document.body.dataset.stylizeStyled === '1', null, { timeout: 60000 });
  assert.match(await page.textContent('#stylize-count-value'), /proposed|seeds/);
  await page.waitForTimeout(400);
  const grown = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'stylize-voronoi.png') });
  assert.ok(await pixelChange(before, grown) > 0.01);
});

test('the Stylize tab aligns the wall\'s planes to the window rows and columns from two strokes drawn on the surface', async () => {
  await analysedFacade();
  const wall = await page.evaluate(() => window.formwerkView.project(1.1, 1.25, 0.5));
  await page.mouse.click(wall.x, wall.y);
  await page.waitForFunction(() => document.body.dataset.stylizeSelected === 'wall', null, { timeout: 5000 });
  await page.click('#stylize-stroke-mode');
  assert.equal(await page.evaluate(() => document.body.dataset.strokeMode), 'surface');
  // A stroke drawn along points on the surface (model coordinates), in steps like a hand.
  const drawStroke = async (from, to) => {
    const pts = [];
    for (let i = 0; i <= 10; ++i) pts.push(await page.evaluate(([p, q, t]) => window.formwerkView.project(
      p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * (q[2] - p[2])), [from, to, i / 10]));
    await page.mouse.move(pts[0].x, pts[0].y);
    await page.mouse.down();
    for (const p of pts.slice(1)) await page.mouse.move(p.x, p.y, { steps: 2 });
    await page.mouse.up();
  };
  // On the plain wall between windows the stroke follows no edge: a readable message, nothing styled.
  await drawStroke([3.0, 2.2, 0.5], [3.2, 2.2, 0.5]);
  await page.waitForFunction(() => /no sharp edge follows the stroke/.test(document.body.dataset.error || ''), null, { timeout: 10000 }).catch(async (e) => {
    throw new Error(`${e.message}: ${JSON.stringify(await page.evaluate(() => ({ ...document.body.dataset })))}`);
  });
  assert.equal(await page.evaluate(() => document.body.dataset.stylizeAligned), '0');
  await page.click('#error-close');
  // Along the lowest window's bottom edge (a floor line), then up its left side (a column).
  await drawStroke([0.38, 0.46, 0.62], [0.87, 0.46, 0.62]);
  await page.waitForFunction(() => document.body.dataset.stylizeAligned === '1' && document.body.dataset.stylizeStyled === '1', null, { timeout: 30000 });
  assert.match(await page.textContent('#stylize-aligned'), /4 edges 1\.00 apart/);
  assert.equal(await page.inputValue('#stylize-pattern'), 'parallel_planes');
  assert.equal(await page.evaluate(() => document.body.dataset.elements), String(25 + 5));  // slabs at the rows, 1 m apart
  await drawStroke([0.36, 0.5, 0.62], [0.36, 1.05, 0.62]);
  // Columns at 0.35 + 0.95 k, k = 0 .. 5, and k = 6 (6.05 m) whose slab, 3% of the diagonal thick,
  // still reaches 6 cm into the wall.
  await page.waitForFunction(() => document.body.dataset.stylizeAligned === '2' && document.body.dataset.elements === String(25 + 5 + 7),
    null, { timeout: 30000 }).catch(async (e) => {
    throw new Error(`${e.message}: ${JSON.stringify(await page.evaluate(() => ({ ...document.body.dataset, aligned: document.querySelector('#stylize-aligned').textContent })))}`);
  });
  assert.equal(await page.inputValue('#stylize-pattern'), 'crossed_planes');
  assert.match(await page.textContent('#stylize-aligned'), /6 edges 0\.950 apart/);
  await page.click('#stylize-stroke-mode');
  await page.waitForTimeout(400);
  await page.locator('#viewport canvas').screenshot({ path: join(shots, 'stylize-aligned.png') });
  // Cleared: the crossed planes back on the wall's own axes (the proposed counts: other slabs).
  const history = await page.evaluate(() => document.body.dataset.history);
  await page.click('#stylize-strokes-clear');
  await page.waitForFunction((h) => document.body.dataset.stylizeAligned === '0' && document.body.dataset.history === h &&
    document.body.dataset.elements !== String(25 + 5 + 7), history, { timeout: 30000 });
  assert.equal(await page.textContent('#stylize-aligned'), "Plane patterns follow the segment's axes; draw along a repeated edge to align them.");
});

test('shift-clicking two windows in the Stylize tab merges them into one segment that takes a pattern', async () => {
  await analysedFacade();
  const a = await page.evaluate(() => window.formwerkView.project(0.62, 0.77, 0.62));
  const b = await page.evaluate(() => window.formwerkView.project(1.57, 0.77, 0.62));
  await page.mouse.click(a.x, a.y);
  await page.waitForFunction(() => document.body.dataset.stylizeSelected === 'window_0_0', null, { timeout: 5000 });
  await page.keyboard.down('Shift');
  await page.mouse.click(b.x, b.y);
  await page.keyboard.up('Shift');
  await page.waitForFunction(() => document.body.dataset.stylizeMerging === '2', null, { timeout: 5000 });
  assert.equal(await page.textContent('#stylize-merge'), 'Merge 2 segments');
  await page.click('#stylize-merge');
  await page.waitForFunction(() => document.body.dataset.stylizeSegments === '25' && document.body.dataset.stylizeSelected === 'window_0_0+window_0_1',
    null, { timeout: 30000 });
  await page.waitForFunction(() => document.body.dataset.elements === '25', null, { timeout: 30000 });
  await page.click('#stylize-suggestions button');
  await page.waitForFunction(() => document.body.dataset.stylizeStyled === '1' && Number(document.body.dataset.elements) > 25, null, { timeout: 30000 });
});

test('render styles (toon, hatching, outlines) change the view and the view exports as PNG', async () => {
  await page.selectOption('#sample-select', 'toy');
  await page.waitForFunction(() => document.body.dataset.model === 'toy', null, { timeout: 20000 });
  await page.click('.tabs button[data-tab="stylize"]');
  await page.waitForTimeout(400);
  const shaded = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'render-shaded.png') });
  const dark = async (png) => page.evaluate(async (b64) => {
    const px = await window.decodePng(b64);
    let n = 0;
    for (let i = 0; i < px.length; i += 4) if (px[i] < 40 && px[i + 1] < 40 && px[i + 2] < 40) ++n;
    return n / (px.length / 4);
  }, png.toString('base64'));
  const darkShaded = await dark(shaded);
  for (const style of ['toon', 'hatching', 'outlines']) {
    await page.selectOption('#render-style', style);
    await page.waitForFunction((s) => document.body.dataset.renderStyle === s, style, { timeout: 5000 });
    await page.waitForTimeout(300);
    const shot = await page.locator('#viewport canvas').screenshot({ path: join(shots, `render-${style}.png`) });
    assert.ok(await pixelChange(shaded, shot) > 0.01, style);
    // Ink: silhouettes (all three) and hatching lines add near-black pixels.
    assert.ok(await dark(shot) > darkShaded + 0.002, `${style}: ${await dark(shot)} vs ${darkShaded}`);
  }
  const download = page.waitForEvent('download');
  await page.click('#export-png');
  const file = await download;
  assert.match(file.suggestedFilename(), /^toy-outlines\.png$/);
  const bytes = readFileSync(await file.path());
  assert.deepEqual([...bytes.subarray(1, 4)], [0x50, 0x4e, 0x47]);  // "PNG"
  // The style stays for the next model and goes back to shaded.
  await page.selectOption('#sample-select', 'vase');
  await page.waitForFunction(() => document.body.dataset.model === 'vase', null, { timeout: 20000 });
  assert.equal(await page.evaluate(() => document.body.dataset.renderStyle), 'outlines');
  await page.selectOption('#render-style', 'shaded');
  await page.waitForFunction(() => document.body.dataset.renderStyle === 'shaded', null, { timeout: 5000 });
});

test('the Growth tab grows the trunk around a sign, paints growth, shows UVs and rings, and exports the surface', async () => {
  await page.selectOption('#sample-select', 'trunk');
  await page.waitForFunction(() => document.body.dataset.model === 'trunk', null, { timeout: 20000 });
  await page.click('.tabs button[data-tab="growth"]');
  await page.fill('#growth-speed', '0.08');
  await page.fill('#growth-rings-every', '4');
  await page.fill('#growth-anim-every', '4');
  await page.waitForTimeout(300);
  const before = await page.locator('#viewport canvas').screenshot();
  // The obstacle is previewed before Start and dragged on the ground plane.
  await page.selectOption('#growth-obstacle', 'sign');
  await page.waitForFunction(() => document.body.dataset.growthObstacleCenter, null, { timeout: 30000 });
  await page.waitForTimeout(300);
  const preview = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'growth-obstacle-preview.png') });
  assert.ok(await pixelChange(before, preview) > 0.002, 'the sign is previewed');
  const c0 = (await page.evaluate(() => document.body.dataset.growthObstacleCenter)).split(',').map(Number);
  const at0 = await page.evaluate(([x, y, z]) => window.formwerkView.project(x, y, z), c0);
  await page.mouse.move(at0.x, at0.y);
  await page.mouse.down();
  for (let k = 1; k <= 5; ++k) await page.mouse.move(at0.x - 8 * k, at0.y);
  await page.mouse.up();
  await page.waitForFunction(() => document.body.dataset.growthObstacleOffset, null, { timeout: 10000 });
  const c1 = (await page.evaluate(() => document.body.dataset.growthObstacleCenter)).split(',').map(Number);
  const moved = Math.hypot(c1[0] - c0[0], c1[2] - c0[2]);
  assert.ok(moved > 0.05, `the drag moved the obstacle (${moved})`);
  assert.ok(Math.abs(c1[1] - c0[1]) < 1e-6, 'on the ground plane');
  await page.click('#growth-start');
  await page.waitForFunction(() => document.body.dataset.growthStep === '0', null, { timeout: 60000 });
  assert.match(await page.textContent('#growth-stats'), /0 inverted/);
  const embedded = (await page.evaluate(() => document.body.dataset.growthEmbeddedCenter)).split(',').map(Number);
  assert.ok(Math.hypot(embedded[0] - c1[0], embedded[2] - c1[2]) < 0.02, `the obstacle is embedded where it was dropped (${embedded} vs ${c1})`);
  const start = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'growth-start.png') });
  assert.ok(await pixelChange(before, start) > 0.002, 'the sign appears');
  // Single steps, then play and pause: the UI answers while the worker grows.
  await page.click('#growth-step');
  await page.waitForFunction(() => document.body.dataset.growthStep === '1', null, { timeout: 30000 });
  await page.click('#growth-play');
  await page.waitForFunction(() => Number(document.body.dataset.growthStep) >= 12, null, { timeout: 120000 });
  await page.click('#growth-play');
  await page.waitForFunction(() => document.body.dataset.growthPlaying === 'false', null, { timeout: 30000 });
  assert.equal(await page.evaluate(() => document.body.dataset.growthInverted), '0');
  const grown = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'growth-grown.png') });
  assert.ok(await pixelChange(start, grown) > 0.005, 'the trunk grew');
  // Paint growth on the trunk's front: the field's vectors are drawn.
  await page.click('#growth-brush');
  const at = await page.evaluate(() => window.formwerkView.project(0, 0.8, 0.35));
  await page.mouse.click(at.x, at.y);
  await page.waitForFunction(() => document.body.dataset.growthPainted === '1', null, { timeout: 30000 });
  assert.equal(await page.evaluate(() => document.body.dataset.growthBrushDirection), '', 'a click paints no direction');
  // A drag up the trunk's front paints an upward growth direction (the view does not turn).
  const cameraBefore = await page.evaluate(() => window.formwerkView.project(0, 0, 0));
  const from = await page.evaluate(() => window.formwerkView.project(0, 1.0, 0.36));
  const to = await page.evaluate(() => window.formwerkView.project(0, 1.6, 0.36));
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let k = 1; k <= 6; ++k) await page.mouse.move(from.x + (to.x - from.x) * k / 6, from.y + (to.y - from.y) * k / 6);
  await page.mouse.up();
  await page.waitForFunction(() => document.body.dataset.growthPainted === '2', null, { timeout: 30000 });
  const dir = (await page.evaluate(() => document.body.dataset.growthBrushDirection)).split(',').map(Number);
  assert.ok(dir[1] > 0.7, `the painted direction points up (${dir})`);
  assert.deepEqual(await page.evaluate(() => window.formwerkView.project(0, 0, 0)), cameraBefore, 'the view stayed still');
  await page.click('#growth-brush');
  await page.waitForTimeout(300);
  await page.screenshot({ path: join(shots, 'growth-painted.png') });
  // UV persistence with a checkerboard, and the rings cut by a section plane.
  await page.check('#growth-checker');
  await page.waitForTimeout(300);
  const checker = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'growth-checker.png') });
  assert.ok(await pixelChange(grown, checker) > 0.01, 'the checkerboard shows');
  await page.check('#growth-section');
  await page.waitForTimeout(300);
  assert.ok(Number(await page.evaluate(() => document.body.dataset.growthRings)) >= 3);
  const section = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'growth-section.png') });
  assert.ok(await pixelChange(checker, section) > 0.01, 'the section shows the rings');
  const download = page.waitForEvent('download', { timeout: 30000 });
  await page.click('#growth-export');
  assert.match((await download).suggestedFilename(), /-grown\.glb$/);
  // The bark texture keeps its cell size as the trunk grows (mip level from the magnification).
  await page.uncheck('#growth-section');
  await page.check('#growth-bark');
  assert.equal(await page.isChecked('#growth-checker'), false, 'bark and checkerboard are exclusive');
  await page.waitForTimeout(300);
  const bark = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'growth-bark.png') });
  assert.ok(await pixelChange(checker, bark) > 0.01, 'the bark shows');
  assert.ok(Number(await page.evaluate(() => document.body.dataset.growthMagnification)) > 1, 'the texture is magnified somewhere');
  // The animation: a frame every 4 steps, zipped GLBs and a manifest.
  const frames = Number(await page.evaluate(() => document.body.dataset.growthFrames));
  assert.ok(frames >= 4, `${frames} frames`);
  const animDownload = page.waitForEvent('download', { timeout: 30000 });
  await page.click('#growth-export-anim');
  const anim = await animDownload;
  assert.match(anim.suggestedFilename(), /-growth\.zip$/);
  const zip = readFileSync(await anim.path());
  assert.equal(zip.subarray(0, 2).toString(), 'PK');
  const text = zip.toString('latin1');
  assert.ok(text.includes('animation.json') && text.includes('step_00000.glb') && text.includes('step_00004.glb'), 'the frames are in the zip');
  assert.equal((text.match(/glTF/g) || []).length >= frames, true, 'one GLB per frame');
  await page.uncheck('#growth-bark');
  // Reset shows the input again; a bad option is refused with a message and nothing changes.
  await page.click('#growth-reset');
  await page.fill('#growth-c', '-1');
  await page.click('#growth-start');
  await page.waitForFunction(() => document.getElementById('error')?.textContent.includes('c must be in (0, 20], got -1'), null, { timeout: 30000 });
  assert.equal(await page.evaluate(() => document.body.dataset.growthStep), undefined);
  await page.fill('#growth-c', '2');
  await page.uncheck('#growth-section');
  await page.uncheck('#growth-checker');
  // An obstacle loaded from a file (a post beside the trunk, in the model's coordinates).
  const post = 'v -1 -0.1 -0.1\nv -0.8 -0.1 -0.1\nv -0.8 1.5 -0.1\nv -1 1.5 -0.1\nv -1 -0.1 0.1\nv -0.8 -0.1 0.1\nv -0.8 1.5 0.1\nv -1 1.5 0.1\n' +
    'f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n';
  await page.setInputFiles('#growth-obstacle-file', { name: 'post.obj', mimeType: 'text/plain', buffer: Buffer.from(post) });
  await page.waitForFunction(() => document.body.dataset.growthObstacleCenter?.startsWith('-0.9000'), null, { timeout: 30000 });
  assert.equal(await page.inputValue('#growth-obstacle'), 'mesh');
  await page.click('#growth-start');
  await page.waitForFunction(() => document.body.dataset.growthStep === '0', null, { timeout: 60000 });
  const postCenter = (await page.evaluate(() => document.body.dataset.growthEmbeddedCenter)).split(',').map(Number);
  assert.ok(Math.abs(postCenter[0] + 0.9) < 0.01 && Math.abs(postCenter[1] - 0.7) < 0.01, `the post is embedded (${postCenter})`);
  await page.click('#growth-step');
  await page.waitForFunction(() => document.body.dataset.growthStep === '1', null, { timeout: 30000 });
  await page.screenshot({ path: join(shots, 'growth-post.png') });
  await page.click('#growth-reset');
  await page.selectOption('#growth-obstacle', 'none');
});

test('the Growth tab cracks the bark as the trunk grows, draws crack lines, follows a stroke and exports the displaced bark', async () => {
  await page.selectOption('#sample-select', 'trunk');
  await page.waitForFunction(() => document.body.dataset.model === 'trunk', null, { timeout: 20000 });
  await page.click('.tabs button[data-tab="growth"]');
  await page.evaluate(() => document.querySelector('#error button')?.click());  // the last test's message
  await page.uncheck('#growth-vectors');
  // The trunk beside the sign post (the growth sample), now with bark.
  await page.selectOption('#growth-obstacle', 'sign');
  await page.waitForFunction(() => document.body.dataset.growthObstacleCenter, null, { timeout: 30000 });
  await page.fill('#growth-speed', '0.08');
  await page.fill('#growth-anim-every', '0');
  await page.check('#growth-cracks');
  await page.selectOption('#growth-crack-preset', 'vertical');
  assert.equal(await page.inputValue('#growth-crack-alpha'), '0.6', 'the preset sets Table 6.2 parameters');
  await page.click('#growth-start');
  await page.waitForFunction(() => document.body.dataset.growthStep === '0', null, { timeout: 60000 });
  const start = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'cracks-start.png') });
  await page.click('#growth-play');
  await page.waitForFunction(() => Number(document.body.dataset.growthStep) >= 10, null, { timeout: 120000 });
  await page.click('#growth-play');
  await page.waitForFunction(() => document.body.dataset.growthPlaying === 'false', null, { timeout: 30000 });
  const edges = Number(await page.evaluate(() => document.body.dataset.growthCrackEdges));
  assert.ok(edges > 20, `the bark cracked (${edges} crack edges)`);
  const frozen = Number((await page.textContent('#growth-stats')).match(/(\d+) frozen/)[1]);
  assert.ok(frozen > 0, `the bark reached the sign (${frozen} vertices frozen)`);
  assert.ok(Number(await page.evaluate(() => document.body.dataset.growthCrackDepth)) > 0, 'the cracks are displaced into the surface');
  assert.match(await page.textContent('#growth-crack-stats'), /crack edges in \d+ crack/);
  const cracked = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'cracks-grown.png') });
  assert.ok(await pixelChange(start, cracked) > 0.005, 'the cracked bark shows');
  await page.check('#growth-crack-lines');
  await page.waitForTimeout(300);
  assert.equal(Number(await page.evaluate(() => document.body.dataset.growthCrackSegments)), edges, 'one line segment per crack edge');
  const lines = await page.locator('#viewport canvas').screenshot({ path: join(shots, 'cracks-lines.png') });
  assert.ok(await pixelChange(cracked, lines) > 0.002, 'the crack lines are drawn');
  // A stroke across the trunk's front: its stress makes a crack follow it.
  await page.click('#growth-crack-stroke');
  const from = await page.evaluate(() => window.formwerkView.project(-0.15, 0.5, 0.3));
  const to = await page.evaluate(() => window.formwerkView.project(0.15, 0.5, 0.3));
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let k = 1; k <= 8; ++k) await page.mouse.move(from.x + (to.x - from.x) * k / 8, from.y + (to.y - from.y) * k / 8);
  await page.mouse.up();
  await page.waitForFunction(() => document.body.dataset.growthCrackStrokes === '1', null, { timeout: 60000 });
  const after = Number(await page.evaluate(() => document.body.dataset.growthCrackEdges));
  assert.ok(after > edges, `the stroke cracked the bark (${edges} -> ${after})`);
  const along = Number(await page.evaluate(() => document.body.dataset.growthCrackAlongStroke));
  assert.ok(along >= 3, `a crack runs along the stroke (${along} segments)`);
  await page.click('#growth-crack-stroke');
  await page.screenshot({ path: join(shots, 'cracks-stroke.png') });
  const download = page.waitForEvent('download', { timeout: 60000 });
  await page.click('#growth-export');
  const glb = readFileSync(await (await download).path());
  assert.equal(glb.subarray(0, 4).toString(), 'glTF');
  // Cracking off drops the cracks; the grown surface stays.
  await page.uncheck('#growth-crack-lines');
  await page.uncheck('#growth-cracks');
  await page.waitForFunction(() => document.body.dataset.growthCrackEdges === undefined, null, { timeout: 30000 });
  assert.ok(Number(await page.evaluate(() => document.body.dataset.growthStep)) >= 10, 'the growth is kept');
  await page.click('#growth-reset');
  await page.selectOption('#growth-crack-preset', 'none');
  await page.selectOption('#growth-obstacle', 'none');
});

test('no script errors were logged', () => {
  assert.deepEqual(consoleErrors, []);
});
