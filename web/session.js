import { WorkerClient } from './worker_client.js';

export const $ = (id) => document.getElementById(id);

// ---- worker ---------------------------------------------------------------------------------
const progressBox = $('progress');
export const client = new WorkerClient(new URL('./worker.js', import.meta.url), {
  onBusy(stage) {
    $('progress-text').textContent = stage || 'Working…';
    progressBox.hidden = false;
  },
  onIdle() { progressBox.hidden = true; },
  onProgress(stage, value) {
    if (stage) $('progress-text').textContent = stage;
    const bar = $('progress-bar');
    if (typeof value === 'number') {
      bar.classList.remove('indeterminate');
      bar.style.width = `${Math.round(value * 100)}%`;
    } else {
      bar.classList.add('indeterminate');
      bar.style.width = '30%';
    }
  },
});
// The model's source bytes are kept so that a cancelled (restarted) worker gets it back; after an
// abstraction they are the edited model's GLB, so cancelling keeps the user's work (the undo
// history, which lives in the worker, is lost).
export let currentSource = null; // {kind: 'sample', name} | {kind: 'file', name, bytes}
export function setCurrentSource(source) { currentSource = source; }

export async function restoreSource(src) {
  if (src.kind === 'sample') await client.call('sample', { name: src.name });
  else await client.call('load', { bytes: src.bytes.slice(0), name: src.name, files: copyFiles(src.files) });
}

export function copyFiles(files) {
  return Object.fromEntries(Object.entries(files ?? {}).map(([k, v]) => [k, new Uint8Array(v).slice()]));
}

export function downloadBytes(bytes, fileName) {
  const types = { glb: 'model/gltf-binary', stl: 'model/stl', obj: 'model/obj', gltf: 'model/gltf+json', png: 'image/png', zip: 'application/zip' };
  const type = types[fileName.split('.').pop().toLowerCase()] || 'application/octet-stream';
  const url = URL.createObjectURL(new Blob([bytes], { type }));
  const a = Object.assign(document.createElement('a'), { href: url, download: fileName });
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

// ---- errors ---------------------------------------------------------------------------------
export function showError(message) {
  $('error-text').textContent = message;
  $('error').hidden = false;
  document.body.dataset.error = message;
}
$('error-close').addEventListener('click', () => { $('error').hidden = true; });
