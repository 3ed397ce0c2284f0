import { droppedEntries, modelFromEntries } from './files.js';
import { $, client, copyFiles, downloadBytes, setCurrentSource, showError } from './session.js';
import { resetTabs } from './tabs.js';
import { fitView, model, setWireframe, showModel, viewport } from './viewer.js';

// ---- loading ----------------------------------------------------------------------------------
// One file or several at once (a .gltf with its .bin and images, an OBJ with its .mtl and
// textures, a folder, a ZIP archive): see files.js for which is the model.
async function loadFiles(entries) {
  let picked;
  try {
    picked = await modelFromEntries(entries);
  } catch (e) {
    showError(e.message);
    return;
  }
  // The worker takes the bytes; a copy stays here to load the model again after a cancel.
  const source = { kind: 'file', name: picked.name, bytes: picked.bytes.buffer.slice(0), files: copyFiles(picked.files) };
  try {
    const result = await client.call('load', { bytes: picked.bytes.buffer, name: picked.name, files: picked.files }, transferOf(picked));
    setCurrentSource(source);
    $('error').hidden = true;
    resetTabs('load');
    showModel(result);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
}

function transferOf(picked) {
  return [picked.bytes.buffer, ...Object.values(picked.files).map((b) => b.buffer)];
}

export async function loadSample(name) {
  try {
    const result = await client.call('sample', { name });
    setCurrentSource({ kind: 'sample', name });
    resetTabs('load');
    showModel(result);
    $('stylize-lobes').value = name === 'crown' ? '4' : '0';  // the crown sample is stylized as lobes
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
}

$('open-button').addEventListener('click', () => $('file-input').click());
$('open-folder-button').addEventListener('click', () => $('folder-input').click());
for (const id of ['file-input', 'folder-input']) {
  $(id).addEventListener('change', (e) => {
    // A picked folder's files carry their path inside it.
    const files = [...e.target.files].map((file) => ({ path: file.webkitRelativePath || file.name, file }));
    if (files.length) loadFiles(files);
    e.target.value = '';
  });
}
$('sample-select').addEventListener('change', (e) => loadSample(e.target.value));
$('fit-button').addEventListener('click', fitView);
$('wireframe-toggle').addEventListener('change', (e) => {
  setWireframe(e.target.checked);
});
// Downloads the current model (as the worker holds it, edits included) in the given format.
export async function downloadCurrent(extension) {
  if (!model) return;
  try {
    const base = model.name.replace(/\.[^.]+$/, '') || 'model';
    const { bytes, fileName } = await client.call('export', { fileName: `${base}.${extension}` });
    downloadBytes(bytes, fileName);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
}
$('export-button').addEventListener('click', () => downloadCurrent('glb'));


// Drag and drop anywhere on the page; the viewport shows where it lands.
for (const type of ['dragenter', 'dragover']) {
  window.addEventListener(type, (e) => { e.preventDefault(); viewport.classList.add('dragging'); });
}
window.addEventListener('dragleave', (e) => { if (e.target === document.documentElement || !e.relatedTarget) viewport.classList.remove('dragging'); });
window.addEventListener('drop', (e) => {
  e.preventDefault();
  viewport.classList.remove('dragging');
  droppedEntries(e.dataTransfer).then((entries) => { if (entries.length) loadFiles(entries); }, (err) => showError(err.message));
});
