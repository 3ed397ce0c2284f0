// How the wasm suites load a build under Node (not a test file itself).
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

export const root = resolve(fileURLToPath(new URL('../..', import.meta.url)));

// The generated ES-module loader expects CommonJS globals under Node (read when a module is made).
function nodeGlobals(dir) {
  globalThis.require = createRequire(import.meta.url);
  globalThis.__dirname = dir;
}

// The JS API (formwerk.js) over the build in `dir` (default build/wasm).
export async function loadFormwerk(dir = join(root, 'build', 'wasm')) {
  nodeGlobals(dir);
  const { createFormwerk } = await import(pathToFileURL(join(dir, 'formwerk.js')).href);
  return createFormwerk({ wasmBinary: readFileSync(join(dir, 'formwerk.wasm')) });
}

// The raw Embind module build/wasm/NAME.mjs (no JS wrapper), e.g. the small-heap test build.
export async function loadRawModule(name, dir = join(root, 'build', 'wasm')) {
  nodeGlobals(dir);
  const { default: create } = await import(pathToFileURL(join(dir, `${name}.mjs`)).href);
  return create({ wasmBinary: readFileSync(join(dir, `${name}.wasm`)) });
}
