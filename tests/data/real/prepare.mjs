// Makes the derived files of the real-model corpus (manifest.json) in build/corpus/: models that a
// converter makes from a source file (the IFC house through Debian's assimp), trees that EZ-Tree
// (npm @dgreenheck/ez-tree, a procedural tree generator for three.js) grows from its presets, and each listed
// variant of a glTF model written by glTF Transform: 'draco' (KHR_draco_mesh_compression),
// 'meshopt' (EXT_meshopt_compression with quantization and filters) and 'quantized'
// (KHR_mesh_quantization). Files already newer than their source are kept.
// Usage: node tests/data/real/prepare.mjs
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, statSync, renameSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { Document, Logger, NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { draco, meshopt, quantize } from '@gltf-transform/functions';
import draco3d from 'draco3dgltf';
import { MeshoptDecoder, MeshoptEncoder } from 'meshoptimizer';

const top = join(dirname(fileURLToPath(import.meta.url)), '..', '..', '..');
const manifest = JSON.parse(readFileSync(join(top, 'tests/data/real/manifest.json'), 'utf8'));
const out = join(top, 'build/corpus');
mkdirSync(out, { recursive: true });

const fresh = (file, source) => existsSync(file) && statSync(file).mtimeMs >= statSync(source).mtimeMs;
const missing = [];

// A tree from EZ-Tree's preset and seed as a GLB: its two meshes as the nodes "branches" and
// "leaves" (as the generator's three.js group holds them), the bark and leaf textures of the
// package, the leaves alpha-tested at the generator's cutoff and double-sided.
async function ezTree(preset, seed) {
  // The generator loads its textures through three.js's TextureLoader, which needs a DOM: a stub
  // that never loads them (the GLB takes the image files themselves).
  globalThis.document ??= { createElementNS: () => ({ addEventListener() {}, removeEventListener() {}, style: {} }) };
  const { Tree } = await import('@dgreenheck/ez-tree');
  const tree = new Tree();
  tree.loadPreset(preset);
  tree.options.seed = seed;
  tree.generate();
  const assets = join(top, 'node_modules/@dgreenheck/ez-tree/src/lib/assets');
  const doc = new Document();
  doc.setLogger(new Logger(Logger.Verbosity.ERROR));
  const buffer = doc.createBuffer();
  const scene = doc.createScene(preset);
  const texture = (file, mime) => doc.createTexture(file).setImage(readFileSync(join(assets, file))).setMimeType(mime);
  const bark = doc.createMaterial('bark').setBaseColorTexture(texture(`bark/${tree.options.bark.type}_color_1k.jpg`, 'image/jpeg'))
    .setMetallicFactor(0).setRoughnessFactor(0.9);
  const leaves = doc.createMaterial('leaves').setBaseColorTexture(texture(`leaves/${tree.options.leaves.type}_color.png`, 'image/png'))
    .setAlphaMode('MASK').setAlphaCutoff(tree.options.leaves.alphaTest).setDoubleSided(true).setMetallicFactor(0).setRoughnessFactor(0.9);
  for (const [name, mesh, material] of [['branches', tree.branchesMesh, bark], ['leaves', tree.leavesMesh, leaves]]) {
    const g = mesh.geometry;
    const uv = Float32Array.from(g.attributes.uv.array);
    for (let i = 1; i < uv.length; i += 2) uv[i] = 1 - uv[i];  // three.js flips textures; glTF's v runs down
    const accessor = (type, array) => doc.createAccessor().setType(type).setArray(array).setBuffer(buffer);
    const prim = doc.createPrimitive().setMaterial(material)
      .setAttribute('POSITION', accessor('VEC3', Float32Array.from(g.attributes.position.array)))
      .setAttribute('NORMAL', accessor('VEC3', Float32Array.from(g.attributes.normal.array)))
      .setAttribute('TEXCOORD_0', accessor('VEC2', uv))
      .setIndices(accessor('SCALAR', Uint32Array.from(g.index.array)));
    scene.addChild(doc.createNode(name).setMesh(doc.createMesh(name).addPrimitive(prim)));
  }
  return io.writeBinary(doc);
}

for (const m of manifest.models) {
  if (!m.make || m.make === 'ez-tree') continue;
  const from = join(top, m.from), file = join(top, m.file);
  if (!existsSync(from)) { missing.push(m.from); continue; }
  if (fresh(file, from)) continue;
  const tmp = file.replace(/(\.[a-z0-9]+)$/, '.tmp$1');
  const [cmd, ...args] = m.make.split(' ').map((a) => (a === 'FROM' ? from : a === 'FILE' ? tmp : a));
  execFileSync(cmd, args, { stdio: 'pipe' });
  renameSync(tmp, file);
  console.log(`corpus: ${m.id} <- ${m.from}`);
}

await MeshoptEncoder.ready;
await MeshoptDecoder.ready;
const io = new NodeIO().setLogger(new Logger(Logger.Verbosity.ERROR)).registerExtensions(ALL_EXTENSIONS).registerDependencies({
  'draco3d.decoder': await draco3d.createDecoderModule(),
  'draco3d.encoder': await draco3d.createEncoderModule(),
  'meshopt.decoder': MeshoptDecoder,
  'meshopt.encoder': MeshoptEncoder,
});
for (const m of manifest.models) {
  if (m.make !== 'ez-tree') continue;
  const file = join(top, m.file), lock = join(top, 'package-lock.json');
  if (fresh(file, lock) && fresh(file, join(top, 'tests/data/real/manifest.json'))) continue;
  writeFileSync(file + '.tmp', await ezTree(m.preset, m.seed));
  renameSync(file + '.tmp', file);
  console.log(`corpus: ${m.id} <- EZ-Tree '${m.preset}', seed ${m.seed}`);
}

const transforms = {
  draco: () => [draco({ method: 'edgebreaker' })],
  meshopt: () => [meshopt({ encoder: MeshoptEncoder, level: 'medium' })],
  quantized: () => [quantize()],
};
for (const m of manifest.models) {
  const source = join(top, m.file);
  for (const v of m.variants ?? []) {
    if (!existsSync(source)) { missing.push(m.file); continue; }
    const file = join(out, `${m.id}.${v}.glb`);
    if (fresh(file, source)) continue;
    const doc = await io.read(source);
    doc.setLogger(new Logger(Logger.Verbosity.ERROR));
    await doc.transform(...transforms[v]());
    const tmp = file + '.tmp';
    writeFileSync(tmp, await io.writeBinary(doc));
    renameSync(tmp, file);
    console.log(`corpus: ${m.id}.${v}.glb`);
  }
}
if (missing.length) {
  console.error(`corpus: missing sources (run scripts/setup): ${[...new Set(missing)].join(', ')}`);
  process.exit(1);
}
