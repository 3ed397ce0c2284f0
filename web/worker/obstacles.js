// The Growth tab's obstacles (thesis chapter 6: growth around obstacles): closed boxes and prisms
// placed beside the model's bounds, as OBJ bytes for fw.loadMesh. Pure functions over a FormwerkMesh,
// so that the wasm tests build the same obstacles as the worker.

function bounds(mesh) {
  const p = mesh.geometry().positions;
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; i += 3) for (let k = 0; k < 3; ++k) { lo[k] = Math.min(lo[k], p[i + k]); hi[k] = Math.max(hi[k], p[i + k]); }
  return { lo, hi };
}
// A box (size: along the radial direction, height, along the tangent) at centre c, turned by angle
// theta about the vertical, as OBJ lines appended to `obj` (vertex numbering continues).
function boxObj(obj, c, size, theta, sides = 4) {
  const base = obj.count;
  const [sr, sh, st] = size.map((x) => x / 2);
  const cos = Math.cos(theta), sin = Math.sin(theta);
  const pts = [];
  if (sides === 4) {
    for (const [r, t] of [[-sr, -st], [sr, -st], [sr, st], [-sr, st]]) pts.push([r, t]);
  } else {
    for (let k = 0; k < sides; ++k) pts.push([sr * Math.cos((2 * Math.PI * k) / sides), st * Math.sin((2 * Math.PI * k) / sides)]);
  }
  for (const y of [-sh, sh])
    for (const [r, t] of pts) {
      // radial axis (cos, 0, sin), tangent axis (-sin, 0, cos)
      obj.lines.push(`v ${c[0] + r * cos - t * sin} ${c[1] + y} ${c[2] + r * sin + t * cos}`);
    }
  const n = pts.length, v = (i) => base + i + 1;
  obj.count += 2 * n;
  for (let k = 1; k + 1 < n; ++k) {
    obj.lines.push(`f ${v(0)} ${v(k + 1)} ${v(k)}`);
    obj.lines.push(`f ${v(n)} ${v(n + k)} ${v(n + k + 1)}`);
  }
  for (let k = 0; k < n; ++k) {
    const k1 = (k + 1) % n;
    obj.lines.push(`f ${v(k)} ${v(k1)} ${v(n + k1)}`);
    obj.lines.push(`f ${v(k)} ${v(n + k1)} ${v(n + k)}`);
  }
}
export function obstacleObj(mesh, { kind, angle = 180, gap = 0.1, offset = [0, 0, 0] }) {
  const { lo, hi } = bounds(mesh);
  const W = Math.max(hi[0] - lo[0], hi[2] - lo[2]), H = hi[1] - lo[1];
  const cx = (lo[0] + hi[0]) / 2, cz = (lo[2] + hi[2]) / 2;
  const theta = (angle * Math.PI) / 180;
  const dir = [Math.cos(theta), Math.sin(theta)], tan = [-Math.sin(theta), Math.cos(theta)];
  // Distance from the centre to the bounds in this direction, then the gap.
  const reach = Math.min(Math.abs((hi[0] - lo[0]) / 2 / (dir[0] || 1e-9)), Math.abs((hi[2] - lo[2]) / 2 / (dir[1] || 1e-9)));
  const d0 = reach + gap * W;
  const at = (dist, along = 0, y = lo[1] + H / 2) =>
    [cx + dir[0] * dist + tan[0] * along + offset[0], y + offset[1], cz + dir[1] * dist + tan[1] * along + offset[2]];
  const obj = { lines: [], count: 0 };
  if (kind === 'box') boxObj(obj, at(d0 + 0.15 * W), [0.3 * W, 0.5 * H, 0.3 * W], theta);
  else if (kind === 'cylinder') boxObj(obj, at(d0 + 0.12 * W), [0.24 * W, 0.8 * H, 0.24 * W], theta, 24);
  else if (kind === 'sign') {
    const plateH = 0.25 * H, t = 0.03 * W;
    boxObj(obj, at(d0 + t / 2, 0, lo[1] + 0.55 * H), [t, plateH, 0.9 * W], theta);          // the plate, facing the model
    boxObj(obj, at(d0 + 2 * t + 0.04 * W, 0, lo[1] + 0.36 * H), [0.08 * W, 0.72 * H, 0.08 * W], theta);  // its post
  } else if (kind === 'fence') {
    for (const along of [-0.6, -0.2, 0.2, 0.6]) boxObj(obj, at(d0 + 0.04 * W, along * W, lo[1] + 0.35 * H), [0.08 * W, 0.7 * H, 0.08 * W], theta);
  } else {
    return null;
  }
  return new TextEncoder().encode(obj.lines.join('\n') + '\n');
}

// A loaded mesh moved by `offset`, as OBJ bytes (positions and triangles only).
export function translatedObj(mesh, offset) {
  const g = mesh.geometry();
  const lines = [];
  for (let i = 0; i < g.positions.length; i += 3)
    lines.push(`v ${g.positions[i] + offset[0]} ${g.positions[i + 1] + offset[1]} ${g.positions[i + 2] + offset[2]}`);
  for (let t = 0; t < g.indices.length; t += 3) lines.push(`f ${g.indices[t] + 1} ${g.indices[t + 1] + 1} ${g.indices[t + 2] + 1}`);
  return new TextEncoder().encode(lines.join('\n') + '\n');
}
