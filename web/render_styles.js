// Non-photorealistic render styles for stylized models (thesis Sec. 4.6): toon shading, hatching
// and outlines (silhouettes and crease lines), switchable on the shown model. The model's own
// materials are kept and restored for the plain shaded style.
import * as THREE from 'three';

export const RENDER_STYLES = {
  shaded: 'Shaded',
  toon: 'Toon',
  hatching: 'Hatching',
  outlines: 'Outlines',
};

const INK = new THREE.Color(0x15171a);

// Three tones, nearest-sampled: the toon material's light bands.
function toonGradient() {
  const tones = new Uint8Array([70, 70, 70, 255, 160, 160, 160, 255, 255, 255, 255, 255]);
  const g = new THREE.DataTexture(tones, 3, 1, THREE.RGBAFormat);
  g.minFilter = g.magFilter = THREE.NearestFilter;
  g.generateMipmaps = false;
  g.needsUpdate = true;
  return g;
}
let gradient = null;

// Screen-space hatching: the diffuse light of a fixed key light picks how many line layers
// (diagonal, crossed, horizontal) cover a pixel, over paper tinted by the material's colour.
function hatchingMaterial(base) {
  return new THREE.ShaderMaterial({
    uniforms: {
      tint: { value: base.color.clone() },
      light: { value: new THREE.Vector3(0.45, 0.75, 0.5).normalize() },
      spacing: { value: 7.0 },
    },
    vertexShader: `
      varying vec3 vNormal;
      void main() {
        vNormal = normalize(normalMatrix * normal);
        gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
      }`,
    fragmentShader: `
      uniform vec3 tint;
      uniform vec3 light;
      uniform float spacing;
      varying vec3 vNormal;
      float hatch(float coord, float width) { return 1.0 - step(width, mod(coord, spacing)); }
      void main() {
        vec3 n = normalize(vNormal) * (gl_FrontFacing ? 1.0 : -1.0);
        float shade = 0.25 + 0.75 * max(dot(n, light), 0.0);
        vec2 p = gl_FragCoord.xy;
        float ink = 0.0;
        if (shade < 0.85) ink = max(ink, hatch(p.x + p.y, 1.3));
        if (shade < 0.6) ink = max(ink, hatch(p.x - p.y, 1.3));
        if (shade < 0.38) ink = max(ink, hatch(p.y, 1.2));
        vec3 paper = mix(vec3(0.97, 0.96, 0.93), tint, 0.22);
        gl_FragColor = vec4(mix(paper, vec3(0.08, 0.09, 0.1), ink), 1.0);
        #include <colorspace_fragment>
      }`,
    side: THREE.DoubleSide,
  });
}

function styledMaterial(base, style) {
  if (style === 'toon') {
    gradient ??= toonGradient();
    return new THREE.MeshToonMaterial({ color: base.color, map: base.map, alphaTest: base.alphaTest, side: base.side, gradientMap: gradient });
  }
  if (style === 'hatching') return hatchingMaterial(base);
  // Outlines: flat, light fills, so that the lines carry the shape (a technical drawing).
  return new THREE.MeshBasicMaterial({ color: base.color.clone().lerp(new THREE.Color(1, 1, 1), 0.55), map: base.map,
    alphaTest: base.alphaTest, side: base.side, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 });
}

// Silhouettes (the back faces pushed out along their normals and drawn in ink: an inverted hull)
// and crease lines (edges whose faces meet at more than `creaseDegrees`).
function outlineGroup(mesh, { silhouette = true, creases = true, creaseDegrees = 35 } = {}) {
  const group = new THREE.Group();
  const geometry = mesh.geometry;
  geometry.computeBoundingSphere();
  const width = geometry.boundingSphere.radius * 0.006;
  if (silhouette) {
    const hull = new THREE.Mesh(geometry, new THREE.ShaderMaterial({
      uniforms: { width: { value: width }, ink: { value: INK } },
      vertexShader: `
        uniform float width;
        void main() { gl_Position = projectionMatrix * modelViewMatrix * vec4(position + normal * width, 1.0); }`,
      fragmentShader: `
        uniform vec3 ink;
        void main() { gl_FragColor = vec4(ink, 1.0); }`,
      side: THREE.BackSide,
    }));
    hull.name = 'silhouette';
    group.add(hull);
  }
  if (creases) {
    const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry, creaseDegrees), new THREE.LineBasicMaterial({ color: INK }));
    edges.name = 'creases';
    group.add(edges);
  }
  return group;
}

// Applies the style to the model's mesh; returns the state to undo it (restore()).
export function applyRenderStyle(mesh, style, { wireframe = false } = {}) {
  const original = mesh.material;
  if (!RENDER_STYLES[style]) throw new Error(`unknown render style '${style}'`);
  if (style === 'shaded') return { style, restore() {} };
  const materials = original.map((m) => {
    const s = styledMaterial(m, style);
    s.wireframe = wireframe;
    return s;
  });
  mesh.material = materials;
  const lines = outlineGroup(mesh, { silhouette: true, creases: style !== 'toon' });
  mesh.add(lines);
  return {
    style,
    materials,
    restore() {
      mesh.remove(lines);
      for (const c of lines.children) {
        if (c.name === 'creases') c.geometry.dispose();
        c.material.dispose();
      }
      for (const m of materials) m.dispose();
      mesh.material = original;
    },
  };
}
