// The files a user gives the app at once (several picked files, a dropped folder, a zip archive):
// which one is the model, and the files it refers to (a .gltf's buffers and images, an OBJ's .mtl
// and textures), keyed by their path relative to the model's folder, as the reader resolves them.
export const MODEL_EXTENSIONS = ['gltf', 'glb', 'obj', 'ply', 'stl', 'off'];

const extension = (path) => (path.includes('.') ? path.split('.').pop().toLowerCase() : '');

// [{path, file}] from a drop: folders are walked (webkitGetAsEntry), plain files kept as they are.
export async function droppedEntries(dataTransfer) {
  const items = [...(dataTransfer?.items ?? [])].map((i) => i.webkitGetAsEntry?.()).filter(Boolean);
  if (!items.length) return [...(dataTransfer?.files ?? [])].map((file) => ({ path: file.name, file }));
  const out = [];
  const walk = async (entry, prefix) => {
    if (entry.isFile) {
      const file = await new Promise((resolve, reject) => entry.file(resolve, reject));
      out.push({ path: prefix + entry.name, file });
    } else if (entry.isDirectory) {
      const reader = entry.createReader();
      for (;;) {
        const batch = await new Promise((resolve, reject) => reader.readEntries(resolve, reject));
        if (!batch.length) break;
        for (const e of batch) await walk(e, `${prefix}${entry.name}/`);
      }
    }
  };
  for (const entry of items) await walk(entry, '');
  return out;
}

// The entries of a ZIP archive (stored or deflated), each as {path, bytes}.
export async function unzip(bytes, name = 'archive.zip') {
  const data = new Uint8Array(bytes);
  const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
  let eocd = -1;
  for (let i = data.length - 22; i >= Math.max(0, data.length - 22 - 65535); --i)
    if (view.getUint32(i, true) === 0x06054b50) { eocd = i; break; }
  if (eocd < 0) throw new Error(`${name}: not a ZIP archive (no end of central directory)`);
  const count = view.getUint16(eocd + 10, true);
  let at = view.getUint32(eocd + 16, true);
  const out = [];
  const decoder = new TextDecoder();
  for (let k = 0; k < count; ++k) {
    if (at + 46 > data.length || view.getUint32(at, true) !== 0x02014b50) throw new Error(`${name}: the ZIP directory is corrupt`);
    const method = view.getUint16(at + 10, true), size = view.getUint32(at + 20, true);
    const nameLen = view.getUint16(at + 28, true), extraLen = view.getUint16(at + 30, true), commentLen = view.getUint16(at + 32, true);
    const local = view.getUint32(at + 42, true);
    const path = decoder.decode(data.subarray(at + 46, at + 46 + nameLen));
    at += 46 + nameLen + extraLen + commentLen;
    if (path.endsWith('/')) continue;
    if (local + 30 > data.length || view.getUint32(local, true) !== 0x04034b50) throw new Error(`${name}: entry ${path} is corrupt`);
    const start = local + 30 + view.getUint16(local + 26, true) + view.getUint16(local + 28, true);
    if (start + size > data.length) throw new Error(`${name}: entry ${path} is cut short`);
    const raw = data.subarray(start, start + size);
    let content;
    if (method === 0) content = raw.slice();
    else if (method === 8) content = new Uint8Array(await new Response(new Blob([raw]).stream().pipeThrough(new DecompressionStream('deflate-raw'))).arrayBuffer());
    else throw new Error(`${name}: entry ${path} uses ZIP compression method ${method}, which the browser cannot unpack`);
    out.push({ path, bytes: content });
  }
  return out;
}

// Reads the entries ({path, file} or {path, bytes}), unpacks ZIP archives among them, and picks
// the model: by format (.gltf, .glb, .obj, .ply, .stl, .off), then the one nearest the top.
// Returns {name, bytes, files}; `files` holds every other file by its path relative to the model's
// folder. Throws an Error with a readable message when no model is among them.
export async function modelFromEntries(entries) {
  const all = [];
  for (const e of entries) {
    const bytes = e.bytes ?? new Uint8Array(await e.file.arrayBuffer());
    if (extension(e.path) === 'zip') {
      const prefix = e.path.includes('/') ? e.path.slice(0, e.path.lastIndexOf('/') + 1) : '';
      for (const z of await unzip(bytes, e.path)) all.push({ path: prefix + z.path, bytes: z.bytes });
    } else {
      all.push({ path: e.path, bytes });
    }
  }
  const models = all.filter((e) => MODEL_EXTENSIONS.includes(extension(e.path)));
  if (!models.length) {
    const names = all.map((e) => e.path).slice(0, 5).join(', ') || 'nothing';
    throw new Error(`no model among the files given (${names}); supported: ${MODEL_EXTENSIONS.map((x) => '.' + x).join(' ')}`);
  }
  const depth = (p) => p.split('/').length;
  models.sort((a, b) => MODEL_EXTENSIONS.indexOf(extension(a.path)) - MODEL_EXTENSIONS.indexOf(extension(b.path)) ||
    depth(a.path) - depth(b.path) || a.path.localeCompare(b.path));
  const model = models[0];
  const folder = model.path.includes('/') ? model.path.slice(0, model.path.lastIndexOf('/') + 1) : '';
  const files = {};
  for (const e of all) {
    if (e === model) continue;
    files[e.path.startsWith(folder) ? e.path.slice(folder.length) : e.path] = e.bytes;
  }
  return { name: model.path.split('/').pop(), bytes: model.bytes, files };
}
