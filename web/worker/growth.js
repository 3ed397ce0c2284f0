// Worker operations of the Growth tab: the growth session, its obstacle, the animation frames and the
// bark cracks (thesis chapter 6).
import { current, currentName, formwerkReady, geometryMessage, registerModule } from './model.js';
import { obstacleObj, translatedObj } from './obstacles.js';

let growth = null; // GrowthSession of the current model (after 'growthStart')
let growthSurface = null; // FormwerkMesh: the last grown surface
// Animation frames recorded while growing: {step, name, glb, vertices, triangles, magnification}.
const animation = { every: 0, frames: [], bytes: 0, full: false, step: 0 };
const kMaxAnimationBytes = 512 * 1024 * 1024;
// Bark cracks (thesis Sec. 6.5): the displayed surface is the displaced crack geometry with these
// options ({width, depth} in mesh units and over the width); exports check it for self-intersections.
let crackGeometry = null;
export function clearGrowth() {
  growth?.delete();
  growth = null;
  crackGeometry = null;
  growthSurface?.delete();
  growthSurface = null;
  Object.assign(animation, { every: 0, frames: [], bytes: 0, full: false, step: 0 });
}

// The obstacle the page describes, {kind, angle, gap, offset} or {kind: 'mesh', bytes, name, offset},
// as a loaded mesh (the caller deletes it), or null for none.
function obstacleMesh(fw, obstacle) {
  if (!obstacle || obstacle.kind === 'none') return null;
  if (obstacle.kind === 'mesh') {
    if (!obstacle.bytes) throw new Error('load an obstacle mesh first');
    const loaded = fw.loadMesh(new Uint8Array(obstacle.bytes), obstacle.name || 'obstacle');
    try {
      return fw.loadMesh(translatedObj(loaded, obstacle.offset || [0, 0, 0]), 'obstacle.obj');
    } finally {
      loaded.delete();
    }
  }
  const bytes = obstacleObj(current, obstacle);
  return bytes ? fw.loadMesh(bytes, 'obstacle.obj') : null;
}

function obstacleGeometry(mesh) {
  const g = mesh.geometry();
  return { value: { positions: g.positions, indices: g.indices }, transfer: [g.positions.buffer, g.indices.buffer] };
}

// The surface to show: the grown wood, with the cracks displaced into it when cracking is on.
function refreshGrowthSurface(checked = false) {
  growthSurface?.delete();
  growthSurface = null;
  growthSurface = crackGeometry ? growth.crackedSurface({ ...crackGeometry, checkIntersections: checked }) : growth.surface();
}

// Records the current surface as an animation frame (a GLB) when recording.
function recordFrame(stats) {
  if (!animation.every || animation.full) return;
  if (animation.bytes > kMaxAnimationBytes) {
    animation.full = true;
    return;
  }
  const step = stats.step ?? 0;
  if (crackGeometry) refreshGrowthSurface(true);  // exported frames are free of self-intersections
  const glb = growthSurface.export('frame.glb');
  const mag = growth.magnification();
  let sum = 0, max = 0;
  for (const x of mag) { sum += x; max = Math.max(max, x); }
  animation.frames.push({ step, name: `step_${String(step).padStart(5, '0')}.glb`, glb,
    vertices: growthSurface.vertexCount, triangles: growthSurface.triangleCount,
    magnification: mag.length ? { mean: sum / mag.length, max } : null });
  animation.bytes += glb.length;
}

function growthMessage(stats) {
  const msg = geometryMessage(growthSurface, currentName + ' (grown)');
  msg.value.stats = stats;
  const mag = growth.magnification();
  if (mag.length) {
    msg.value.magnification = mag;
    msg.transfer.push(mag.buffer);
  }
  msg.value.animation = { frames: animation.frames.length, every: animation.every, full: animation.full };
  if (crackGeometry) {
    const lines = growth.crackLines();
    const depth = growth.crackDepth();
    msg.value.cracks = { lines, depth, stats: growth.crackStats() };
    msg.transfer.push(lines.buffer, depth.buffer);
  }
  return msg;
}

// Crack options from the page: {enabled, options: {threshold, cpi, ...}, pattern, geometry: {width, depth}}.
function applyCracks(cracks, initial) {
  if (!cracks?.enabled) {
    if (growth.cracksEnabled()) growth.disableCracks();
    crackGeometry = null;
    return;
  }
  const first = !growth.cracksEnabled();
  // The pattern is added to the stress once: when cracking starts.
  growth.enableCracks({ ...cracks.options, pattern: first || initial ? (cracks.pattern || 'none') : 'none' });
  crackGeometry = { ...(cracks.geometry || {}) };
}

registerModule({ reset(reason) { if (reason === 'model') clearGrowth(); } });

export const ops = {
  async growthObstaclePreview({ obstacle }) {
    const fw = await formwerkReady;
    if (!current) throw new Error('there is no model');
    const m = obstacleMesh(fw, obstacle);
    if (!m) return { value: null };
    try {
      return obstacleGeometry(m);
    } finally {
      m.delete();
    }
  },
  async growthStart({ options, obstacle, animationEvery = 0, cracks = null }, progress) {
    const fw = await formwerkReady;
    if (!current) throw new Error('there is no model to grow');
    fw.checkOptions('growthRun', { framesEvery: animationEvery });
    progress('building the deformable simplicial complex');
    clearGrowth();
    const obstacles = [];
    const om = obstacleMesh(fw, obstacle);
    if (om) obstacles.push(om);
    try {
      growth = fw.growthSession(current, obstacles, options);
    } finally {
      for (const o of obstacles) o.delete();
    }
    applyCracks(cracks, true);
    refreshGrowthSurface();
    const stats = growth.stats();
    animation.every = animationEvery;
    recordFrame(stats);
    const msg = growthMessage(stats);
    if (om) {
      const embedded = growth.obstacles();
      try {
        const g = embedded.geometry();
        msg.value.obstacle = { positions: g.positions, indices: g.indices };
        msg.transfer.push(g.positions.buffer, g.indices.buffer);
      } finally {
        embedded.delete();
      }
    }
    return msg;
  },
  async growthStep({ count = 1 }, progress) {
    if (!growth) throw new Error('start the growth first');
    (await formwerkReady).checkOptions('growthRun', { steps: count });
    progress(`growing ${count} step${count === 1 ? '' : 's'}`);
    // Step to each animation frame in turn, so that frames fall exactly every N steps.
    let stats = null, left = count;
    while (left > 0) {
      const n = animation.every ? Math.min(left, animation.every - (animation.step % animation.every)) : left;
      stats = growth.step(n);
      animation.step = stats.step;
      left -= n;
      if (animation.every && stats.step % animation.every === 0) recordFrame(stats);
    }
    refreshGrowthSurface();
    return growthMessage(stats);
  },
  // Cracking on or off and its parameters, during a growth (Sec. 6.5).
  async growthCracks({ cracks }) {
    if (!growth) throw new Error('start the growth first');
    applyCracks(cracks, false);
    refreshGrowthSurface();
    return growthMessage(growth.stats());
  },
  // A stress stroke painted on the surface (Fig. 6.12), then `iterations` crack iterations without growth.
  async growthCrackStroke({ stroke, iterations = 20 }) {
    if (!growth) throw new Error('start the growth first');
    if (!crackGeometry) throw new Error('turn bark cracking on first');
    if (stroke) growth.crackStrokes([stroke]);  // {points, radius, stress}
    const st = growth.crack(iterations);
    refreshGrowthSurface();
    return growthMessage({ ...growth.stats(), ...st });
  },
  // The recorded frames as a zip: one GLB per frame and animation.json (steps, counts, magnification).
  async growthExportAnimation({ fileName }) {
    const fw = await formwerkReady;
    if (!animation.frames.length) throw new Error('no animation frames were recorded (set "Animation frame every" before Start)');
    const manifest = {
      every: animation.every, truncated: animation.full,
      frames: animation.frames.map((f) => ({ step: f.step, file: f.name, vertices: f.vertices, triangles: f.triangles,
        ...(f.magnification ? { texture_magnification_mean: f.magnification.mean, texture_magnification_max: f.magnification.max } : {}) })),
    };
    const bytes = fw.zip([{ name: 'animation.json', data: new TextEncoder().encode(JSON.stringify(manifest, null, 2)) },
      ...animation.frames.map((f) => ({ name: f.name, data: f.glb }))]);
    return { value: { bytes, fileName, frames: animation.frames.length }, transfer: [bytes.buffer] };
  },
  async growthPaint({ brush }) {
    if (!growth) throw new Error('start the growth first');
    growth.paint(brush);
    const vectors = growth.fieldVectors();
    return { value: { vectors }, transfer: [vectors.buffer] };
  },
  async growthClearField() {
    if (!growth) throw new Error('start the growth first');
    growth.clearField();
    const vectors = growth.fieldVectors();
    return { value: { vectors }, transfer: [vectors.buffer] };
  },
  async growthVectors() {
    if (!growth) throw new Error('start the growth first');
    const vectors = growth.fieldVectors();
    return { value: { vectors }, transfer: [vectors.buffer] };
  },
  async growthExport({ fileName }) {
    if (!growthSurface) throw new Error('nothing has grown yet');
    if (crackGeometry) refreshGrowthSurface(true);  // the displaced surface, free of self-intersections
    const bytes = growthSurface.export(fileName);
    return { value: { bytes, fileName }, transfer: [bytes.buffer] };
  },
  async growthCheck() {
    if (!growth) throw new Error('start the growth first');
    return { value: growth.check() };
  },
};
