// Makes the derived files of the real-model corpus (manifest.json) in build/corpus/: models that a
// converter makes from a source file (the IFC house through Debian's assimp), and each listed
// variant of a glTF model written by glTF Transform: 'draco' (KHR_draco_mesh_compression),
// 'meshopt' (EXT_meshopt_compression with quantization and filters) and 'quantized'
// (KHR_mesh_quantization). Files already newer than their source are kept.
// Usage: node tests/data/real/prepare.mjs
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, statSync, renameSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { Logger, NodeIO } from '@gltf-transform/core';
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

for (const m of manifest.models) {
  if (!m.make) continue;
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
