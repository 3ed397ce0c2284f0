// Module worker that owns the Formwerk wasm module and the current model. All heavy work happens
// here; the page only renders. Messages:
//   page -> worker: {id, op, args}
//   worker -> page: {id, type: 'progress', stage, value?} | {id, type: 'result', value} |
//                   {id, type: 'error', message}
// A model that fails to load never replaces the current one. The operations live in worker/, one
// file per module (the order of the imports is the order in which they drop their state when the
// model changes); worker/model.js holds the model, its history and the wasm module.
import { ops as coreOps } from './worker/core.js';
import { ops as growthOps } from './worker/growth.js';
import { ops as lodOps } from './worker/lod.js';
import { ops as gestaltOps } from './worker/gestalt.js';
import { ops as stylizeOps } from './worker/stylize.js';

const ops = {};
for (const table of [coreOps, growthOps, lodOps, gestaltOps, stylizeOps])
  for (const [name, op] of Object.entries(table)) {
    if (ops[name]) throw new Error(`worker operation ${name} is defined twice`);
    ops[name] = op;
  }

self.onmessage = async (event) => {
  const { id, op, args } = event.data;
  const progress = (stage, value) => self.postMessage({ id, type: 'progress', stage, value });
  try {
    const handler = ops[op];
    if (!handler) throw new Error('unknown operation ' + op);
    const { value, transfer } = await handler(args || {}, progress);
    self.postMessage({ id, type: 'result', value }, transfer || []);
  } catch (e) {
    self.postMessage({ id, type: 'error', message: e && e.message ? e.message : String(e) });
  }
};
