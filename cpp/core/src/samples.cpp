// Built-in sample models. All geometry is generated here, deterministically, so the repository
// holds no binary fixtures and the samples look the same natively and in the browser.
#include "formwerk/core/samples.h"

#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/random.h"

namespace formwerk {

namespace {
const float kPi = 3.14159265358979f;

using V3 = std::array<float, 3>;
V3 sub(V3 a, V3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 add(V3 a, V3 b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V3 scale(V3 a, float s) { return {a[0] * s, a[1] * s, a[2] * s}; }
V3 cross(V3 a, V3 b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
float norm(V3 a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
V3 normalize(V3 a) {
  float n = norm(a);
  return n > 0 ? scale(a, 1.f / n) : V3{0, 1, 0};
}

struct Builder {
  Mesh m;
  uint32_t vertex(V3 p, V3 n, float u = 0, float v = 0) {
    m.positions.insert(m.positions.end(), p.begin(), p.end());
    m.normals.insert(m.normals.end(), n.begin(), n.end());
    m.uvs.push_back(u);
    m.uvs.push_back(v);
    return uint32_t(m.positions.size() / 3 - 1);
  }
  void tri(uint32_t a, uint32_t b, uint32_t c) { m.triangles.insert(m.triangles.end(), {a, b, c}); }
  void quad(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    tri(a, b, c);
    tri(a, c, d);
  }
  Mesh done(const std::string& name) {
    m.element_names = {name};
    m.element_ids.assign(m.triangle_count(), 0);
    return std::move(m);
  }
};

// Appends `part` as a new element called `name` (a part without elements becomes one element).
void add_element(Mesh& mesh, Mesh part, const std::string& name) {
  part.element_names = {name};
  part.element_ids.assign(part.triangle_count(), 0);
  append(mesh, part);
}

// Merges `part` into the existing element `element` of `mesh`.
void merge_into(Mesh& mesh, Mesh part, uint32_t element) {
  const size_t before = mesh.element_names.size();
  part.element_names = {"tmp"};
  part.element_ids.assign(part.triangle_count(), 0);
  append(mesh, part);
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    if (mesh.element_ids[t] == before) mesh.element_ids[t] = element;
  mesh.element_names.resize(before);
}

Texture leaf_texture() {
  // A pointed leaf with a midrib, alpha 0 outside: exercises alpha-tested rendering and baking.
  Texture t;
  t.name = "leaf";
  t.width = t.height = 64;
  t.rgba.resize(64 * 64 * 4);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      float u = (x + 0.5f) / 64.f, v = (y + 0.5f) / 64.f;   // v = 0 at the top (leaf tip)
      float half_width = 0.42f * std::sin(kPi * v) * (0.6f + 0.4f * v);
      bool inside = std::fabs(u - 0.5f) < half_width;
      float rib = std::fabs(u - 0.5f) < 0.03f ? 0.75f : 1.f;
      uint8_t* p = &t.rgba[(size_t(y) * 64 + x) * 4];
      p[0] = uint8_t(60 * rib);
      p[1] = uint8_t((120 + 60 * v) * rib);
      p[2] = uint8_t(40 * rib);
      p[3] = inside ? 255 : 0;
    }
  return t;
}

Mesh make_tree() {
  Random rng(7);
  Mesh tree;
  V3 base{0, 0, 0}, top{0, 1.1f, 0};
  add_element(tree, make_tube(base, top, 0.07f, 0.035f, 12), "trunk");
  struct Twig { V3 a, b; float r; };
  std::vector<Twig> tips;
  const int branches = 7;
  for (int i = 0; i < branches; ++i) {
    float h = 0.45f + 0.6f * float(i) / branches;
    float ang = 2.3999632f * float(i);  // golden angle phyllotaxis
    V3 a{0, h, 0};
    V3 dir = normalize(V3{std::cos(ang), 0.55f + 0.2f * float(rng.uniform()), std::sin(ang)});
    float len = 0.55f - 0.3f * float(i) / branches;
    V3 b = add(a, scale(dir, len));
    float r = 0.03f - 0.015f * float(i) / branches;
    add_element(tree, make_tube(a, b, r, r * 0.45f, 8), "branch_" + std::to_string(i));
    // Two side twigs per branch.
    for (int j = 0; j < 2; ++j) {
      V3 s = add(a, scale(dir, len * (0.45f + 0.3f * j)));
      V3 side = normalize(add(cross(dir, V3{0, 1, 0}), scale(V3{0, 1, 0}, 0.4f)));
      if (j == 1) side = normalize(add(scale(cross(dir, V3{0, 1, 0}), -1.f), scale(V3{0, 1, 0}, 0.4f)));
      V3 e = add(s, scale(normalize(add(side, dir)), len * 0.35f));
      merge_into(tree, make_tube(s, e, r * 0.5f, r * 0.25f, 6), uint32_t(tree.element_names.size() - 1));
      tips.push_back({s, e, r});
    }
    tips.push_back({a, b, r});
  }
  // Leaves: separate double-sided quads along the outer part of every branch and twig.
  tree.textures.push_back(leaf_texture());
  Material wood{"bark"};
  wood.base_color = {0.20f, 0.12f, 0.07f, 1.f};  // linear RGB
  Material leaf{"leaf"};
  leaf.base_color_texture = 0;
  leaf.alpha_mask = true;
  leaf.alpha_cutoff = 0.5f;
  leaf.double_sided = true;
  tree.materials = {wood, leaf};
  tree.material_ids.assign(tree.triangle_count(), 0);
  int leaf_index = 0;
  for (const Twig& t : tips) {
    V3 d = sub(t.b, t.a);
    for (int k = 0; k < 24; ++k) {
      float s = 0.35f + 0.65f * float(rng.uniform());
      V3 p = add(t.a, scale(d, s));
      V3 out = normalize(V3{float(rng.uniform(-1, 1)), float(rng.uniform(-0.3, 1)), float(rng.uniform(-1, 1))});
      V3 side = normalize(cross(out, V3{float(rng.uniform(-1, 1)), 1.f, float(rng.uniform(-1, 1))}));
      float size = 0.09f + 0.04f * float(rng.uniform());
      V3 n = normalize(cross(side, out));
      V3 c0 = add(p, scale(side, -0.3f * size)), c1 = add(p, scale(side, 0.3f * size));
      V3 c2 = add(c1, scale(out, size)), c3 = add(c0, scale(out, size));
      Builder b;
      uint32_t i0 = b.vertex(c0, n, 0.f, 1.f), i1 = b.vertex(c1, n, 1.f, 1.f);
      uint32_t i2 = b.vertex(c2, n, 1.f, 0.f), i3 = b.vertex(c3, n, 0.f, 0.f);
      b.quad(i0, i1, i2, i3);
      // Geometry only; the triangles are then pointed at the shared leaf material.
      size_t t0 = tree.triangle_count();
      append(tree, b.done("leaf_" + std::to_string(leaf_index++)));
      tree.materials.resize(2);  // append() adds a default material for a part without one
      for (size_t tt = t0; tt < tree.triangle_count(); ++tt) tree.material_ids[tt] = 1;
    }
  }
  return tree;
}

Mesh make_facade() {
  Mesh m;
  add_element(m, make_box({0, 0, 0}, {6.f, 4.5f, 0.5f}), "wall");
  const int rows = 4, cols = 6;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      float x0 = 0.35f + c * 0.95f, y0 = 0.45f + r * 1.0f;
      add_element(m, make_box({x0, y0, 0.5f}, {x0 + 0.55f, y0 + 0.65f, 0.62f}),
                  "window_" + std::to_string(r) + "_" + std::to_string(c));
    }
  add_element(m, make_box({-0.1f, 4.5f, -0.05f}, {6.1f, 4.75f, 0.75f}), "cornice");
  Material wall{"plaster"};
  wall.base_color = {0.86f, 0.80f, 0.70f, 1.f};
  Material glass{"window"};
  glass.base_color = {0.25f, 0.35f, 0.45f, 1.f};
  m.materials = {wall, glass};
  m.material_ids.assign(m.triangle_count(), 0);
  for (size_t t = 0; t < m.triangle_count(); ++t)
    if (m.element_names[m.element_ids[t]].rfind("window", 0) == 0) m.material_ids[t] = 1;
  return m;
}

Mesh make_temple() {
  Mesh m;
  add_element(m, make_box({-3.2f, 0, -1.7f}, {3.2f, 0.15f, 1.7f}), "step_0");
  add_element(m, make_box({-3.0f, 0.15f, -1.5f}, {3.0f, 0.3f, 1.5f}), "stylobate");
  int index = 0;
  auto column = [&](float x, float z) {
    Mesh c = make_tube({x, 0.3f, z}, {x, 2.3f, z}, 0.16f, 0.13f, 16);
    append(c, make_box({x - 0.2f, 2.3f, z - 0.2f}, {x + 0.2f, 2.42f, z + 0.2f}));  // capital
    add_element(m, c, "column_" + std::to_string(index++));
  };
  for (int i = 0; i < 8; ++i) column(-2.6f + i * (5.2f / 7), 1.2f);
  for (int i = 0; i < 8; ++i) column(-2.6f + i * (5.2f / 7), -1.2f);
  add_element(m, make_box({-3.0f, 2.42f, -1.5f}, {3.0f, 2.75f, 1.5f}), "entablature");
  // Pediment roof: a closed triangular prism along x.
  Builder b;
  V3 p[6] = {{-3.1f, 2.75f, -1.6f}, {-3.1f, 2.75f, 1.6f}, {-3.1f, 3.45f, 0}, {3.1f, 2.75f, -1.6f}, {3.1f, 2.75f, 1.6f}, {3.1f, 3.45f, 0}};
  auto face = [&](std::initializer_list<int> ids) {
    std::vector<int> v(ids);
    V3 n = normalize(cross(sub(p[v[1]], p[v[0]]), sub(p[v[2]], p[v[0]])));
    std::vector<uint32_t> idx;
    for (int i : v) idx.push_back(b.vertex(p[i], n));
    for (size_t i = 1; i + 1 < idx.size(); ++i) b.tri(idx[0], idx[i], idx[i + 1]);
  };
  face({0, 1, 2});
  face({3, 5, 4});
  face({0, 3, 4, 1});   // bottom
  face({1, 4, 5, 2});   // +z slope
  face({0, 2, 5, 3});   // -z slope
  add_element(m, b.done("roof"), "roof");
  Material marble{"marble"};
  marble.base_color = {0.92f, 0.90f, 0.86f, 1.f};
  m.materials = {marble};
  m.material_ids.assign(m.triangle_count(), 0);
  return m;
}
}  // namespace

Mesh make_box(const std::array<float, 3>& lo, const std::array<float, 3>& hi) {
  if (!(lo[0] < hi[0] && lo[1] < hi[1] && lo[2] < hi[2])) throw Error("box needs min < max on every axis");
  Builder b;
  // Six faces with their own vertices (hard edges), outward counter-clockwise.
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      int u = (axis + 1) % 3, v = (axis + 2) % 3;
      V3 n{0, 0, 0};
      n[axis] = side ? 1.f : -1.f;
      uint32_t idx[4];
      for (int c = 0; c < 4; ++c) {
        V3 p;
        p[axis] = side ? hi[axis] : lo[axis];
        int cu = (c == 1 || c == 2), cv = (c >= 2);
        p[u] = cu ? hi[u] : lo[u];
        p[v] = cv ? hi[v] : lo[v];
        idx[c] = b.vertex(p, n, float(cu), float(1 - cv));
      }
      if (side) b.quad(idx[0], idx[1], idx[2], idx[3]);
      else b.quad(idx[0], idx[3], idx[2], idx[1]);
    }
  return b.done("box");
}

Mesh make_uv_sphere(float radius, int segments, int rings) {
  if (!(radius > 0) || segments < 3 || rings < 2) throw Error("sphere needs radius > 0, >= 3 segments, >= 2 rings");
  Builder b;
  uint32_t north = b.vertex({0, radius, 0}, {0, 1, 0}, 0.5f, 0.f);
  std::vector<uint32_t> ring_start;
  for (int r = 1; r < rings; ++r) {
    float th = kPi * float(r) / rings;
    ring_start.push_back(uint32_t(b.m.vertex_count()));
    for (int s = 0; s < segments; ++s) {
      float ph = 2 * kPi * float(s) / segments;
      V3 n{std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)};
      b.vertex(scale(n, radius), n, float(s) / segments, float(r) / rings);
    }
  }
  uint32_t south = b.vertex({0, -radius, 0}, {0, -1, 0}, 0.5f, 1.f);
  for (int s = 0; s < segments; ++s) {
    int s1 = (s + 1) % segments;
    b.tri(north, ring_start[0] + s1, ring_start[0] + s);
    for (int r = 0; r + 1 < int(ring_start.size()); ++r)
      b.quad(ring_start[r] + s, ring_start[r] + s1, ring_start[r + 1] + s1, ring_start[r + 1] + s);
    b.tri(south, ring_start.back() + s, ring_start.back() + s1);
  }
  return b.done("sphere");
}

Mesh make_torus(float R, float r, int nu, int nv) {
  if (!(R > r && r > 0) || nu < 3 || nv < 3) throw Error("torus needs major > minor > 0 radii and >= 3 segments");
  Builder b;
  for (int i = 0; i < nu; ++i) {
    float u = 2 * kPi * float(i) / nu;
    for (int j = 0; j < nv; ++j) {
      float v = 2 * kPi * float(j) / nv;
      V3 n{std::cos(v) * std::cos(u), std::sin(v), std::cos(v) * std::sin(u)};
      V3 p{(R + r * std::cos(v)) * std::cos(u), r * std::sin(v), (R + r * std::cos(v)) * std::sin(u)};
      b.vertex(p, n, float(i) / nu, float(j) / nv);
    }
  }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      uint32_t a = i * nv + j, c = ((i + 1) % nu) * nv + j;
      uint32_t a1 = i * nv + (j + 1) % nv, c1 = ((i + 1) % nu) * nv + (j + 1) % nv;
      b.quad(a, a1, c1, c);
    }
  return b.done("torus");
}

Mesh make_tube(const std::array<float, 3>& a, const std::array<float, 3>& c, float ra, float rb, int segments) {
  V3 axis = sub(c, a);
  float len = norm(axis);
  if (!(len > 0) || !(ra > 0) || !(rb > 0) || segments < 3) throw Error("tube needs distinct ends, radii > 0, >= 3 segments");
  V3 w = scale(axis, 1.f / len);
  V3 helper = std::fabs(w[1]) < 0.9f ? V3{0, 1, 0} : V3{1, 0, 0};
  V3 u = normalize(cross(helper, w));
  V3 v = cross(w, u);
  Builder b;
  // Side: normals tilted by the cone slope.
  float slope = (ra - rb) / len;
  std::vector<uint32_t> bottom, top;
  for (int s = 0; s < segments; ++s) {
    float ph = 2 * kPi * float(s) / segments;
    V3 radial = add(scale(u, std::cos(ph)), scale(v, std::sin(ph)));
    V3 n = normalize(add(radial, scale(w, slope)));
    bottom.push_back(b.vertex(add(a, scale(radial, ra)), n, float(s) / segments, 1.f));
    top.push_back(b.vertex(add(c, scale(radial, rb)), n, float(s) / segments, 0.f));
  }
  for (int s = 0; s < segments; ++s) {
    int s1 = (s + 1) % segments;
    b.quad(bottom[s], bottom[s1], top[s1], top[s]);
  }
  // Caps with their own vertices (hard edge).
  uint32_t cb = b.vertex(a, scale(w, -1.f)), ct = b.vertex(c, w);
  std::vector<uint32_t> capb, capt;
  for (int s = 0; s < segments; ++s) {
    float ph = 2 * kPi * float(s) / segments;
    V3 radial = add(scale(u, std::cos(ph)), scale(v, std::sin(ph)));
    capb.push_back(b.vertex(add(a, scale(radial, ra)), scale(w, -1.f)));
    capt.push_back(b.vertex(add(c, scale(radial, rb)), w));
  }
  for (int s = 0; s < segments; ++s) {
    int s1 = (s + 1) % segments;
    b.tri(cb, capb[s1], capb[s]);
    b.tri(ct, capt[s], capt[s1]);
  }
  return b.done("tube");
}

std::vector<std::string> sample_names() { return {"tree", "facade", "temple", "torus"}; }

Mesh make_sample(const std::string& name) {
  if (name == "tree") return make_tree();
  if (name == "facade") return make_facade();
  if (name == "temple") return make_temple();
  if (name == "torus") {
    Mesh t = make_torus(1.f, 0.35f, 64, 32);
    Material m{"clay"};
    m.base_color = {0.75f, 0.55f, 0.45f, 1.f};
    t.materials = {m};
    t.material_ids.assign(t.triangle_count(), 0);
    return t;
  }
  std::string list;
  for (const auto& n : sample_names()) list += (list.empty() ? "" : ", ") + n;
  throw Error("unknown sample '" + name + "' (available: " + list + ")");
}

}  // namespace formwerk
