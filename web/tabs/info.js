import { $, client, showError } from '../session.js';
import { model, onModelShown, selectElement } from '../viewer.js';
import { registerTab } from '../tabs.js';

// ---- panels -------------------------------------------------------------------------------------
export function renderInfo() {
  const i = model.info;
  const fmt = (v) => (Math.abs(v) >= 1000 || Math.abs(v) < 0.01 ? v.toExponential(2) : v.toFixed(3));
  const rows = [
    ['Model', model.name],
    ['Vertices', i.vertices.toLocaleString('en')],
    ['Triangles', i.triangles.toLocaleString('en')],
    ['Elements', i.elements.length.toLocaleString('en')],
    ['Closed', i.closed ? 'yes' : `no (${i.boundary_edges} boundary edges, ${i.boundary_loops} loops)`],
    ['Manifold', i.manifold ? 'yes' : `no (${i.non_manifold_edges} edges, ${i.non_manifold_vertices} vertices)`],
    ['Size', i.bounds.max.map((m, k) => fmt(m - i.bounds.min[k])).join(' × ')],
    ['Materials', i.materials.length ? i.materials.join(', ') : 'none'],
    ...(i.warnings?.length ? [['Read with', i.warnings.join('; ')]] : []),
  ];
  const dl = $('info-list');
  dl.replaceChildren(...rows.flatMap(([k, v]) => {
    const dt = document.createElement('dt'); dt.textContent = k;
    const dd = document.createElement('dd'); dd.textContent = v;
    return [dt, dd];
  }));
  const list = $('element-list');
  const shown = i.elements.slice(0, 500);
  list.replaceChildren(...shown.map((el) => {
    const li = document.createElement('li');
    li.textContent = `${el.name} (${el.triangles})`;
    if (el.path && el.path !== el.name) li.title = el.path;  // where the object sits in the file
    li.dataset.id = el.id;
    li.addEventListener('click', () => selectElement(el.id));
    return li;
  }));
  if (i.elements.length > shown.length) {
    const li = document.createElement('li');
    li.textContent = `… ${i.elements.length - shown.length} more`;
    list.appendChild(li);
  }
  $('selection').textContent = 'Click the model to pick an element.';
  $('tet-result').textContent = '';
}

$('tet-button').addEventListener('click', async () => {
  const quality = Number($('tet-quality').value);
  const maxVolume = Number($('tet-volume').value);
  $('tet-result').textContent = '';
  try {
    const s = await client.call('tetrahedralize', { quality, maxVolume });
    $('tet-result').textContent = `${s.tets.toLocaleString('en')} tets, ${s.points.toLocaleString('en')} points\n` +
      `dihedral angles ${s.min_dihedral_deg.toFixed(1)}°–${s.max_dihedral_deg.toFixed(1)}°\nvolume ${s.volume.toPrecision(5)}`;
  } catch (e) {
    if (!e.cancelled) showError(e.message);
  }
});

registerTab({ id: 'info' });
onModelShown(renderInfo);
