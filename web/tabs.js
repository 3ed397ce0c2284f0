// The app's tabs, registered by their modules (web/tabs/*.js, imported once by app.js): the list
// of tabs exists only here. A tab says what it drops when the model or the worker changes; the
// tab buttons show one panel at a time.
const tabs = [];

// tab: {id, reset?(reason, options)}; reason is 'model' (a new or edited model is shown; options
// {keepStyles}), 'load' (a new file or sample) or 'worker' (the worker restarted and holds nothing).
export function registerTab(tab) {
  if (tabs.some((t) => t.id === tab.id)) throw new Error(`tab ${tab.id} registered twice`);
  tabs.push(tab);
}
export function resetTabs(reason, options = {}) {
  for (const t of tabs) t.reset?.(reason, options);
}
export function registeredTabs() { return tabs.map((t) => t.id); }

document.querySelectorAll('.tabs button').forEach((b) => b.addEventListener('click', () => {
  document.querySelectorAll('.tabs button').forEach((x) => x.setAttribute('aria-selected', String(x === b)));
  document.querySelectorAll('.tab-panel').forEach((p) => { p.hidden = p.dataset.panel !== b.dataset.tab; });
}));
