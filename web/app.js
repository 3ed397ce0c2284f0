// Formwerk web app: UI thread. Renders with three.js and talks to the wasm worker; never runs
// geometry work itself. The page is made of modules: session.js (the worker, errors, downloads),
// viewer.js (scene, camera, model, picking), toolbar.js (files, samples, export), tabs.js (the
// registry) and one module per tab in tabs/, imported here once; test_hooks.js for the browser tests.
import { $, client, currentSource, restoreSource, showError } from './session.js';
import { resetTabs } from './tabs.js';
import { loadSample } from './toolbar.js';
import { applyOptionSchema } from './options_form.js';
import { setOptionSchema } from './test_hooks.js';
import './tabs/info.js';
import './tabs/lod.js';
import './tabs/forest.js';
import './tabs/stylize.js';
import './tabs/gestalt.js';
import './tabs/sketch.js';
import './tabs/growth.js';
import './tabs/cracks.js';
import './test_hooks.js';

$('cancel-button').addEventListener('click', async () => {
  client.restart();
  resetTabs('worker');  // it no longer holds the levels, the grouping, the styles, the growth session
  if (currentSource) {
    try {
      await restoreSource(currentSource);
    } catch (e) {
      showError(e.message);
    }
  }
});

// ---- start ------------------------------------------------------------------------------------
(async () => {
  try {
    const { samples, threads, schema } = await client.call('init');
    applyOptionSchema(schema);
    setOptionSchema(schema);
    $('engine-info').textContent = `wasm · ${threads} thread${threads === 1 ? '' : 's'}`;
    const select = $('sample-select');
    select.replaceChildren(...samples.map((s) => Object.assign(document.createElement('option'), { value: s, textContent: s })));
    const initial = new URLSearchParams(location.search).get('sample') || 'tree';
    select.value = samples.includes(initial) ? initial : samples[0];
    await loadSample(select.value);
  } catch (e) {
    showError(`Formwerk could not start: ${e.message}`);
  } finally {
    document.body.dataset.ready = '1';
  }
})();
