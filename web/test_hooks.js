// Hooks for the browser tests and embedding pages, all in this file: where a point or an element
// appears on screen, the forest's state, the option schemas the page's controls were made from.
import * as THREE from 'three';
import { forest } from './tabs/forest.js';
import { camera, controls, model, renderer } from './viewer.js';

// For the browser tests: where a world point appears on the page (client pixels).
window.formwerkView = {
  project(x, y, z) {
    camera.updateMatrixWorld();
    const v = new THREE.Vector3(x, y, z).project(camera);
    const r = renderer.domElement.getBoundingClientRect();
    return { x: r.left + (v.x + 1) / 2 * r.width, y: r.top + (1 - v.y) / 2 * r.height };
  },
  // Look straight at the model's front (-z), its bounding box filling the view.
  front() {
    if (!model) return;
    const box = model.mesh.geometry.boundingBox, c = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3());
    const dist = Math.max(size.x / camera.aspect, size.y) / 2 / Math.tan(THREE.MathUtils.degToRad(camera.fov / 2)) * 1.15 + size.z;
    camera.position.set(c.x, c.y, box.max.z + dist);
    controls.target.copy(c);
    controls.update();
  },
};

// Hooks for automated tests and embedding pages: where an element appears on screen (CSS pixels,
// relative to the canvas), or null when it is not in the view.
let optionSchema = null;
export function setOptionSchema(schema) { optionSchema = schema; }

window.formwerkApp = {
  optionSchema() { return optionSchema; },
  forestState() {
    return forest ? { counts: forest.counts, triangles: forest.triangles, trees: forest.positions.length } : null;
  },
  elementScreenPosition(id) {
    if (!model) return null;
    const pos = model.mesh.geometry.getAttribute('position');
    const c = new THREE.Vector3(), p = new THREE.Vector3();
    let n = 0;
    for (let k = 0; k < model.faceElement.length; ++k) {
      if (model.faceElement[k] !== id) continue;
      for (let j = 0; j < 3; ++j) c.add(p.fromBufferAttribute(pos, model.index[3 * k + j]));
      n += 3;
    }
    if (!n) return null;
    c.divideScalar(n).project(camera);
    if (Math.abs(c.x) > 1 || Math.abs(c.y) > 1) return null;
    const rect = renderer.domElement.getBoundingClientRect();
    return { x: (c.x + 1) / 2 * rect.width, y: (1 - c.y) / 2 * rect.height };
  },
};
