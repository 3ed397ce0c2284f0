// Built-in sample models. All geometry is generated here, deterministically, so the repository
// holds no binary fixtures and the samples look the same natively and in the browser.
#include "formwerk/core/samples.h"

#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/tree_generator.h"
#include "formwerk/core/vec.h"

namespace formwerk {

namespace {
using V3 = std::array<float, 3>;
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

// A closed surface of revolution about y through the (radius, height) profile, bottom to top; the
// ends are closed with discs. Smooth normals.
Mesh revolve(const std::vector<std::array<float, 2>>& profile, int segments, const std::string& name) {
  Builder b;
  const uint32_t bottom = b.vertex({0, profile.front()[1], 0}, {0, -1, 0});
  for (const auto& [r, y] : profile)
    for (int s = 0; s < segments; ++s) {
      const float ph = 2 * kPif * float(s) / segments;
      b.vertex({r * std::cos(ph), y, r * std::sin(ph)}, {0, 1, 0}, float(s) / segments, y);
    }
  const uint32_t top = b.vertex({0, profile.back()[1], 0}, {0, 1, 0});
  const uint32_t n = uint32_t(segments);
  for (uint32_t s = 0; s < n; ++s) {
    const uint32_t s1 = (s + 1) % n;
    b.tri(bottom, 1 + s, 1 + s1);
    for (uint32_t i = 0; i + 1 < profile.size(); ++i) b.quad(1 + i * n + s, 1 + (i + 1) * n + s, 1 + (i + 1) * n + s1, 1 + i * n + s1);
    const uint32_t last = 1 + uint32_t(profile.size() - 1) * n;
    b.tri(top, last + s1, last + s);
  }
  Mesh m = b.done(name);
  m.normals = compute_vertex_normals(m);
  return m;
}

// Moves (and turns about z by `turn` radians, then about y by `yaw`) a part in place.
Mesh placed(Mesh m, V3 at, float turn = 0, float yaw = 0) {
  const float c = std::cos(turn), s = std::sin(turn), cy = std::cos(yaw), sy = std::sin(yaw);
  auto rotate = [&](float* p) {
    const float x = c * p[0] - s * p[1], y = s * p[0] + c * p[1], z = p[2];
    p[0] = cy * x + sy * z, p[1] = y, p[2] = -sy * x + cy * z;
  };
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    rotate(&m.positions[3 * v]);
    if (!m.normals.empty()) rotate(&m.normals[3 * v]);
    for (int k = 0; k < 3; ++k) m.positions[3 * v + size_t(k)] += at[size_t(k)];
  }
  return m;
}

void paint(Mesh& m, const std::vector<std::pair<std::string, Material>>& by_prefix) {
  m.materials.clear();
  for (const auto& [prefix, mat] : by_prefix) m.materials.push_back(mat);
  m.material_ids.assign(m.triangle_count(), 0);
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (size_t k = 0; k < by_prefix.size(); ++k)
      if (m.element_names[m.element_ids[t]].rfind(by_prefix[k].first, 0) == 0) m.material_ids[t] = uint32_t(k);
}
Material colour(const std::string& name, float r, float g, float b) {
  Material m{name};
  m.base_color = {r, g, b, 1.f};
  return m;
}

// Fig. 4.1's kind of object: a vase (a bulb, a neck and a flared lip).
Mesh make_vase() {
  std::vector<std::array<float, 2>> profile;
  for (int i = 0; i <= 48; ++i) {
    const float t = float(i) / 48;
    profile.push_back({0.32f + 0.3f * std::sin(kPif * t * 1.25f) + 0.12f * t * t * t, 1.7f * t});
  }
  Mesh m;
  add_element(m, revolve(profile, 64, "vase"), "vase");
  paint(m, {{"vase", colour("glaze", 0.30f, 0.45f, 0.60f)}});
  return m;
}

// A tower with Empire-State-like setbacks: a podium, a shaft, narrowing setbacks, a crown and a spire.
Mesh make_tower() {
  Mesh m;
  const struct { float hx, hz, height; const char* name; } level[] = {
      {2.2f, 1.6f, 0.9f, "podium"}, {1.5f, 1.1f, 4.2f, "shaft"}, {1.15f, 0.85f, 1.0f, "setback_1"},
      {0.85f, 0.65f, 0.8f, "setback_2"}, {0.55f, 0.45f, 0.7f, "setback_3"}, {0.32f, 0.32f, 0.6f, "crown"}};
  float y = 0;
  for (const auto& l : level) {
    add_element(m, make_box({-l.hx, y, -l.hz}, {l.hx, y + l.height, l.hz}), l.name);
    y += l.height;
  }
  add_element(m, make_tube({0, y, 0}, {0, y + 1.4f, 0}, 0.12f, 0.03f, 16), "spire");
  paint(m, {{"", colour("limestone", 0.80f, 0.77f, 0.70f)}, {"spire", colour("steel", 0.60f, 0.62f, 0.66f)}});
  return m;
}

// A house with a gable roof, windows, a door and a chimney.
Mesh make_house() {
  Mesh m;
  add_element(m, make_box({-2.f, 0, -1.5f}, {2.f, 2.4f, 1.5f}), "walls");
  Builder b;  // the gable roof: a prism along x, overhanging the walls
  const V3 p[6] = {{-2.2f, 2.4f, -1.75f}, {-2.2f, 2.4f, 1.75f}, {-2.2f, 3.8f, 0}, {2.2f, 2.4f, -1.75f}, {2.2f, 2.4f, 1.75f}, {2.2f, 3.8f, 0}};
  auto face = [&](std::initializer_list<int> ids) {
    std::vector<int> v(ids);
    const V3 n = normalize(cross(sub(p[v[1]], p[v[0]]), sub(p[v[2]], p[v[0]])));
    std::vector<uint32_t> idx;
    for (int i : v) idx.push_back(b.vertex(p[i], n));
    for (size_t i = 1; i + 1 < idx.size(); ++i) b.tri(idx[0], idx[i], idx[i + 1]);
  };
  face({0, 1, 2});
  face({3, 5, 4});
  face({0, 3, 4, 1});
  face({1, 4, 5, 2});
  face({0, 2, 5, 3});
  add_element(m, b.done("roof"), "roof");
  for (int side = 0; side < 2; ++side) {
    const float z0 = side ? -1.62f : 1.5f, z1 = side ? -1.5f : 1.62f;
    for (int i = 0; i < 3; ++i) {
      const float x = -1.5f + 1.2f * i;
      if (side == 0 && i == 1) continue;  // the door's place
      add_element(m, make_box({x, 1.1f, z0}, {x + 0.6f, 1.8f, z1}), "window_" + std::to_string(side) + "_" + std::to_string(i));
    }
  }
  add_element(m, make_box({-0.35f, 0, 1.5f}, {0.35f, 1.6f, 1.62f}), "door");
  add_element(m, make_box({0.9f, 2.9f, -0.9f}, {1.35f, 4.2f, -0.45f}), "chimney");
  paint(m, {{"walls", colour("plaster", 0.90f, 0.86f, 0.78f)}, {"roof", colour("tiles", 0.62f, 0.25f, 0.18f)},
            {"window", colour("window", 0.25f, 0.35f, 0.45f)}, {"door", colour("wood", 0.45f, 0.30f, 0.18f)},
            {"chimney", colour("brick", 0.55f, 0.30f, 0.25f)}});
  return m;
}

// A wooden toy animal on wheels (thesis Fig. 4.1): body, head, snout, ears, legs, tail, a base
// board, axles and four wheels.
Mesh make_toy() {
  Mesh m;
  Mesh body = make_uv_sphere(1.f, 40, 20);
  for (size_t v = 0; v < body.vertex_count(); ++v) body.positions[3 * v] *= 1.3f, body.positions[3 * v + 2] *= 0.65f;
  body.normals = compute_vertex_normals(body);
  add_element(m, placed(body, {0, 1.85f, 0}), "body");
  add_element(m, placed(make_uv_sphere(0.55f, 32, 16), {1.45f, 2.75f, 0}), "head");
  add_element(m, placed(make_tube({0, 0, 0}, {0.45f, 0, 0}, 0.24f, 0.2f, 20), {1.85f, 2.6f, 0}), "snout");
  for (int s = 0; s < 2; ++s)
    add_element(m, make_tube({1.35f, 3.15f, s ? -0.25f : 0.25f}, {1.25f, 3.6f, s ? -0.35f : 0.35f}, 0.13f, 0.02f, 12),
                std::string("ear_") + (s ? "right" : "left"));
  int leg = 0;
  for (float x : {-0.75f, 0.75f})
    for (float z : {-0.35f, 0.35f}) add_element(m, make_tube({x, 1.3f, z}, {x, 0.55f, z}, 0.16f, 0.14f, 16), "leg_" + std::to_string(leg++));
  add_element(m, make_tube({-1.25f, 2.1f, 0}, {-1.75f, 2.6f, 0}, 0.1f, 0.04f, 12), "tail");
  add_element(m, make_box({-1.3f, 0.4f, -0.55f}, {1.3f, 0.58f, 0.55f}), "board");
  for (int a = 0; a < 2; ++a) {
    const float x = a ? 0.95f : -0.95f;
    add_element(m, make_tube({x, 0.3f, -0.85f}, {x, 0.3f, 0.85f}, 0.05f, 0.05f, 12), "axle_" + std::to_string(a));
    for (float z : {-0.75f, 0.75f})  // the torus's axis turned from y onto the axle (z)
      add_element(m, placed(make_torus(0.2f, 0.09f, 32, 12), {x, 0.3f, z}, kPif / 2, kPif / 2), "wheel_" + std::to_string(a) + (z < 0 ? "r" : "l"));
  }
  paint(m, {{"", colour("beech", 0.82f, 0.64f, 0.42f)}, {"axle", colour("steel", 0.55f, 0.56f, 0.6f)},
            {"wheel", colour("red", 0.75f, 0.18f, 0.14f)}});  // in the order of first use, as GLB keeps them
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
    float th = kPif * float(r) / rings;
    ring_start.push_back(uint32_t(b.m.vertex_count()));
    for (int s = 0; s < segments; ++s) {
      float ph = 2 * kPif * float(s) / segments;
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
    float u = 2 * kPif * float(i) / nu;
    for (int j = 0; j < nv; ++j) {
      float v = 2 * kPif * float(j) / nv;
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
    float ph = 2 * kPif * float(s) / segments;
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
    float ph = 2 * kPif * float(s) / segments;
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

TreeOptions tree_sample_options(TreeSpecies species) {
  TreeOptions o;
  o.species = species;
  if (species == TreeSpecies::conifer) {
    o.branching_depth = 2;
    o.leaf_count = 5000;
    o.leaf_size = 0.07f;
  }
  return o;
}

std::vector<std::string> sample_names() {
  return {"tree", "conifer", "facade", "temple", "torus", "vase", "tower", "house", "toy", "crown", "trunk", "critter", "sign", "fence"};
}

Mesh make_growth_sample(const std::string& name);  // samples_growth.cpp

Mesh make_sample(const std::string& name) {
  if (name == "tree") return generate_tree(tree_sample_options(TreeSpecies::broadleaf));
  if (name == "conifer") return generate_tree(tree_sample_options(TreeSpecies::conifer));
  if (name == "facade") return make_facade();
  if (name == "temple") return make_temple();
  if (name == "vase") return make_vase();
  if (name == "tower") return make_tower();
  if (name == "house") return make_house();
  if (name == "toy") return make_toy();
  if (name == "trunk" || name == "critter" || name == "sign" || name == "fence") return make_growth_sample(name);
  if (name == "crown") {
    // A small broadleaf tree whose crown is stylized as lobes (thesis Fig. 4.13): a short trunk,
    // three branch levels and dense leaves.
    TreeOptions o = tree_sample_options(TreeSpecies::broadleaf);
    o.seed = 3;
    o.height = 6.0f;
    o.leaf_count = 3000;
    o.leaf_size = 0.06f;
    return generate_tree(o);
  }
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
