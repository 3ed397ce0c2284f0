// Static file server for the web app (no dependencies). Serves the repository's web/ folder, the
// wasm build and three.js; "/" opens the app.
// Usage: node scripts/server.mjs [--port N] [--host H] [--open] [--no-isolation]
//   --open starts the desktop browser. Pages are cross-origin isolated (COOP/COEP headers), so the
//   app's worker can run the threaded wasm build; --no-isolation leaves the headers out (the app
//   then runs the single-threaded build, as on a page that embeds it without them).
import { spawn } from 'node:child_process';
import { createServer } from 'node:http';
import { stat, readFile } from 'node:fs/promises';
import { extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(fileURLToPath(new URL('..', import.meta.url)));
const args = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 && args[i + 1] ? args[i + 1] : fallback;
};
const port = Number(opt('--port', process.env.PORT || 8080));
const host = opt('--host', '127.0.0.1');
// Only these folders are reachable: nothing else of the checkout is published.
const allowed = ['web/', 'build/wasm/', 'build/wasm-threads/', 'node_modules/three/'];
const isolation = args.includes('--no-isolation')
  ? {}
  : { 'Cross-Origin-Opener-Policy': 'same-origin', 'Cross-Origin-Embedder-Policy': 'require-corp' };
const types = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.cjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.wasm': 'application/wasm', '.json': 'application/json', '.png': 'image/png',
  '.glb': 'model/gltf-binary', '.gltf': 'model/gltf+json', '.obj': 'text/plain', '.ts': 'text/plain', '.map': 'application/json',
};

const server = createServer(async (req, res) => {
  try {
    const url = new URL(req.url, 'http://localhost');
    let path = decodeURIComponent(url.pathname);
    if (path === '/' || path === '/index.html') {
      res.writeHead(302, { Location: '/web/index.html' + url.search });
      res.end();
      return;
    }
    const rel = normalize(path).replace(/^[/\\]+/, '');
    const file = join(root, rel);
    if (!file.startsWith(root + sep) || !allowed.some((a) => rel.split(sep).join('/').startsWith(a))) {
      res.writeHead(404).end('not found');
      return;
    }
    const s = await stat(file).catch(() => null);
    if (!s || !s.isFile()) {
      res.writeHead(404).end('not found');
      return;
    }
    res.writeHead(200, {
      'Content-Type': types[extname(file)] || 'application/octet-stream',
      'Content-Length': s.size,
      'Cache-Control': 'no-cache',
      ...isolation,
    });
    res.end(await readFile(file));
  } catch (e) {
    res.writeHead(500).end(String(e));
  }
});
server.on('error', (e) => {
  console.error(`formwerk server: ${e.code === 'EADDRINUSE' ? `port ${port} is already in use (set PORT=...)` : e.message}`);
  process.exit(2);
});
server.listen(port, host, () => {
  const { port: actual } = server.address();
  const url = `http://localhost:${actual}/`;
  console.log(`Formwerk is running at ${url}  (Ctrl-C stops it)`);
  if (args.includes('--open') && (process.env.DISPLAY || process.env.WAYLAND_DISPLAY)) {
    const opener = spawn('xdg-open', [url], { detached: true, stdio: 'ignore' });
    opener.on('error', () => {});
    opener.unref();
  }
});
