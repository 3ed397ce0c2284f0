// The CLI's options come from the modules' option schemas: --help shows their defaults and ranges,
// every command checks all its options before it reads or writes anything, messages name the flag
// as typed, and the README's CLI reference is the binary's own --help-all.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(fileURLToPath(new URL('../..', import.meta.url)));
const bin = join(root, 'build', 'native', 'bin', 'formwerk');
const dir = mkdtempSync(join(tmpdir(), 'formwerk-cli-options-'));
const run = (...args) => {
  const r = spawnSync(bin, args, { encoding: 'utf8', timeout: 120000 });
  return { code: r.status, out: r.stdout, err: r.stderr };
};

test('a command checks every option before it writes: lod --levels 0.01,5 leaves no lod1.glb', () => {
  const tree = join(dir, 'tree.glb');
  assert.equal(run('sample', 'tree', '-o', tree, '--leaves', '300').code, 0);
  const out = join(dir, 'lod-bad');
  const r = run('lod', tree, '-o', out, '--levels', '0.01,5');
  assert.equal(r.code, 2);
  assert.match(r.err, /^formwerk: --levels must be 1 to 8 numbers in \(0, 1\) unit-cube units, got 0.01,5 \(5 is out of range\)\n$/);
  assert.equal(existsSync(out), false);
  for (const [args, message] of [
    [['lod', tree, '-o', out, '--levels', '0.01,x'], /--levels must be 1 to 8 numbers .* got '0.01,x'/],
    [['lod', tree, '-o', out, '--epsilon', 'nan'], /--epsilon must be a number, got 'nan'/],
    [['lod', tree, '-o', out, '--budget', '-5'], /--budget must be a whole number in \[0, 1000000000\] triangles, got -5/],
    [['lod', tree, '-o', out, '--levels', '0.01', '--epsilon', '0.02'], /--levels makes a chain/],
    [['lod', tree, '-o', out, '--epsilon', '0.02', '--epsilon', '0.03'], /--epsilon is given twice/],
    [['lod', tree, '-o', out, '--frobnicate'], /unknown option '--frobnicate' for formwerk lod/],
    [['gestalt', tree, '--similarity', '3'], /--similarity must be in \(0, 1\], got 3/],
    [['grow', tree, '-o', out, '--speed', '2'], /--speed must be in \[-1, 1\] tenths of the diagonal per step, got 2/],
    [['grow', tree, '-o', out, '--steps', '0'], /--steps must be a whole number in \[1, 100000\], got 0/],
    [['grow', tree, '-o', out, '--tip-stress', '0.5'], /--tip-stress needs --cracks/],
    [['crack', tree, '-o', out, '--snap-angle', '2pi'], /--snap-angle must be in \[0, 3.14159\d*\] radians, got 6.28/],
    [['stylize', tree, '-o', out, '--segment', '0', '--pattern', 'tubes', '--param', 'count=-1'], /--param count must be a whole number in \[0, 4096\], got -1/],
    [['stylize', tree, '-o', out, '--segment', '0', '--pattern', 'tubes', '--param', 'radius=1'], /unknown option '--param radius' for formwerk stylize \(count, spacing,/],
    [['tetra', tree, '--max-volume', '-1'], /--max-volume must be a number >= 0 mesh units\^3, got -1/],
    [['lod-eval', tree, tree, '--mode', 'x'], /--mode must be one of alpha, poly, got 'x'/],
  ]) {
    const bad = run(...args);
    assert.equal(bad.code, 2, args.join(' '));
    assert.match(bad.err, message, args.join(' '));
    assert.equal(existsSync(out), false, args.join(' '));
  }
  // The snap angle also reads as a multiple of pi, as the crack tables give it.
  assert.doesNotMatch(run('crack', join(dir, 'none.obj'), '-o', out, '--snap-angle', '0.4pi').err, /--snap-angle/);
});

test('--help per command lists every option of its schemas with the declared default and range', () => {
  const lod = run('lod', '--help');
  assert.equal(lod.code, 0);
  assert.match(lod.out, /^formwerk lod IN -o OUT_DIR \[options\]/);
  for (const [flag, facts] of [['--levels E1,E2,...', 'default 0.01,0.025,0.035; 1 to 8 numbers in (0, 1) unit-cube units'],
    ['--epsilon E', 'default 0.01; in (0, 1) unit-cube units'], ['--threshold Q', 'default 0.7; in (0, 1]'],
    ['--atlas-texels N', 'default 1048576; a whole number in [1024, 67108864] texels']]) {
    const line = lod.out.split('\n').findIndex((l) => l.trimStart().startsWith(flag));
    assert.ok(line >= 0, flag);
    const block = lod.out.split('\n').slice(line, line + 3).join(' ').replace(/\s+/g, ' ');
    assert.ok(block.includes(`(${facts})`), `${flag}: ${block}`);
  }
  assert.match(lod.out, /--no-occlusion/);
  for (const c of ['info', 'convert', 'tetra', 'sample', 'lod', 'lod-baseline', 'lod-eval', 'gestalt', 'abstract', 'gestalt-scene',
    'stylize-analyze', 'stylize', 'stylize-features', 'grow', 'crack']) {
    const h = run(c, '--help');
    assert.equal(h.code, 0, c);
    assert.match(h.out, new RegExp(`^formwerk ${c} `), c);
  }
  const grow = run('grow', '--help').out;
  for (const flag of ['--steps N', '--speed SG', '--constant-speed', '--crack-threshold T', '--tip-stress A', '--no-crack-check', '--obstacle MESH'])
    assert.ok(grow.includes(flag), flag);
});

test('the README CLI reference is the binary\'s --help-all', () => {
  const r = spawnSync(join(root, 'scripts', 'cli-reference'), ['--check'], { encoding: 'utf8', env: { ...process.env, FORMWERK_BIN: bin } });
  assert.equal(r.status, 0, r.stderr);
});

test('the README\'s thesis index lists every equation and section the headers cite', () => {
  const r = spawnSync(join(root, 'scripts', 'thesis-index'), ['--check'], { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  const readme = spawnSync('grep', ['-c', '^| Eq. 5.14 |', join(root, 'README.md')], { encoding: 'utf8' });
  assert.equal(readme.stdout.trim(), '1', 'Eq. 5.14 (the volume-weighted F1) has a row');
});
