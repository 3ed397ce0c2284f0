// Procedural trees in the spirit of Weber and Penn ("Creation and rendering of realistic trees",
// SIGGRAPH 1995): recursive branches with per-level angles, length ratios and pipe-model radii,
// bent by tropism; leaves as textured quads on the outer branches.
#include "formwerk/core/tree_generator.h"

#include <cmath>
#include <string>

#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/vec.h"

namespace formwerk {

namespace {

using V = std::array<double, 3>;
V unit(V a) {
  const double n = norm(a);
  return n > 1e-300 ? scale(a, 1.0 / n) : V{0, 1, 0};  // up for a zero vector
}
V any_perpendicular(V d) { return unit(cross(d, std::fabs(d[1]) < 0.9 ? V{0, 1, 0} : V{1, 0, 0})); }
// Rotates v about the unit axis k by angle a (Rodrigues).
V rotate(V v, V k, double a) {
  double c = std::cos(a), s = std::sin(a);
  return add(add(scale(v, c), scale(cross(k, v), s)), scale(k, dot(k, v) * (1 - c)));
}

struct Branch {
  std::vector<V> points;
  std::vector<double> radii;
  int level = 0;
  double length = 0;
};

struct Species {
  int children[6];          // children per branch, by parent level
  double child_start;       // first child position along the parent, fraction of its length
  double angle_deg[6];      // child angle to the parent direction, by child level
  double length_ratio[6];   // child length / parent length, by child level
  double tropism;           // > 0 bends branches upward, < 0 droops them
  double trunk_fraction;    // trunk length as a fraction of the height
  double radius_fraction;   // trunk base radius as a fraction of the height
  double leaf_width;        // leaf width / length
};

const Species kBroadleaf = {{6, 5, 4, 4, 3, 3}, 0.35, {0, 48, 42, 38, 35, 35}, {1, 0.62, 0.55, 0.5, 0.5, 0.5},
                            0.25, 0.42, 0.022, 0.55};
const Species kConifer = {{30, 6, 4, 3, 3, 3}, 0.15, {0, 80, 55, 45, 45, 45}, {1, 0.42, 0.35, 0.4, 0.4, 0.4},
                          -0.08, 1.0, 0.017, 0.6};

// Position, direction and radius at fraction t along a branch polyline.
void sample_branch(const Branch& b, double t, V& p, V& d, double& r) {
  const size_t n = b.points.size() - 1;
  double x = std::min(std::max(t, 0.0), 1.0) * double(n);
  size_t i = std::min(n - 1, size_t(x));
  double f = x - double(i);
  p = add(scale(b.points[i], 1 - f), scale(b.points[i + 1], f));
  d = unit(sub(b.points[i + 1], b.points[i]));
  r = b.radii[i] * (1 - f) + b.radii[i + 1] * f;
}

Branch grow_branch(V start, V dir, double length, double radius, int level, double tropism, Random& rng) {
  Branch b;
  b.level = level;
  b.length = length;
  const int segments = std::max(3, 9 - 2 * level);
  const double step = length / segments;
  V p = start, d = unit(dir);
  for (int s = 0; s <= segments; ++s) {
    b.points.push_back(p);
    const double t = double(s) / segments;
    b.radii.push_back(radius * (1.0 - 0.72 * t));
    // Random bend plus tropism towards (or away from) the vertical.
    V wobble{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    // Trunks stay nearly straight (conifers have an excurrent leader); branches wander more.
    d = unit(add(add(d, scale(wobble, level == 0 ? 0.03 : 0.12)), V{0, tropism * (level == 0 ? 0.2 : 1.0) * 0.35, 0}));
    p = add(p, scale(d, step));
  }
  return b;
}

void append_tube(Mesh& m, const Branch& b, int segments, uint32_t element) {
  const size_t rings = b.points.size();
  const uint32_t base = uint32_t(m.vertex_count());
  // Parallel-transport frames so the tube does not twist.
  V d0 = unit(sub(b.points[1], b.points[0]));
  V u = any_perpendicular(d0);
  for (size_t i = 0; i < rings; ++i) {
    V d = i + 1 < rings ? unit(sub(b.points[i + 1], b.points[i])) : unit(sub(b.points[i], b.points[i - 1]));
    if (i > 0) {
      V prev = unit(sub(b.points[i], b.points[i - 1]));
      V axis = cross(prev, d);
      double s = std::sqrt(dot(axis, axis));
      if (s > 1e-12) u = unit(rotate(u, scale(axis, 1 / s), std::asin(std::min(1.0, s))));
      u = unit(sub(u, scale(d, dot(u, d))));
    }
    V w = cross(d, u);
    for (int k = 0; k < segments; ++k) {
      double a = 2 * kPi * k / segments;
      V n = add(scale(u, std::cos(a)), scale(w, std::sin(a)));
      V p = add(b.points[i], scale(n, b.radii[i]));
      m.positions.insert(m.positions.end(), {float(p[0]), float(p[1]), float(p[2])});
      m.normals.insert(m.normals.end(), {float(n[0]), float(n[1]), float(n[2])});
      m.uvs.insert(m.uvs.end(), {float(k) / segments, float(i) / float(rings - 1) * float(b.length * 4)});
    }
  }
  auto idx = [&](size_t ring, int k) { return uint32_t(base + ring * segments + size_t((k + segments) % segments)); };
  auto tri = [&](uint32_t a, uint32_t c, uint32_t e) {
    m.triangles.insert(m.triangles.end(), {a, c, e});
    m.element_ids.push_back(element);
    m.material_ids.push_back(0);
  };
  for (size_t i = 0; i + 1 < rings; ++i)
    for (int k = 0; k < segments; ++k) {
      tri(idx(i, k), idx(i + 1, k), idx(i + 1, k + 1));
      tri(idx(i, k), idx(i + 1, k + 1), idx(i, k + 1));
    }
  // Caps (fans over the end rings) keep every branch a closed solid.
  for (int end = 0; end < 2; ++end) {
    size_t ring = end ? rings - 1 : 0;
    V d = end ? unit(sub(b.points[rings - 1], b.points[rings - 2])) : scale(unit(sub(b.points[1], b.points[0])), -1);
    uint32_t c = uint32_t(m.vertex_count());
    V p = b.points[ring];
    m.positions.insert(m.positions.end(), {float(p[0]), float(p[1]), float(p[2])});
    m.normals.insert(m.normals.end(), {float(d[0]), float(d[1]), float(d[2])});
    m.uvs.insert(m.uvs.end(), {0.5f, 0.5f});
    for (int k = 0; k < segments; ++k) {
      if (end) tri(c, idx(ring, k + 1), idx(ring, k));
      else tri(c, idx(ring, k), idx(ring, k + 1));
    }
  }
}

Texture make_leaf_texture(TreeSpecies species) {
  Texture t;
  t.name = species == TreeSpecies::conifer ? "needles" : "leaf";
  const int n = 64;
  t.width = t.height = n;
  t.rgba.assign(size_t(n) * n * 4, 0);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double u = (x + 0.5) / n, v = (y + 0.5) / n;  // v = 0: leaf tip (image top)
      bool inside;
      double shade = 1.0;
      if (species == TreeSpecies::conifer) {
        // A spray of needles: a central twig and slanted needles on both sides.
        const double du = u - 0.5;
        const double along = v + std::fabs(du) * 0.9;
        const double phase = along * 9.0 - std::floor(along * 9.0);
        inside = std::fabs(du) < 0.05 || (std::fabs(du) < 0.44 * std::sin(kPi * v) + 0.06 && phase < 0.55);
        shade = 0.75 + 0.25 * v;
      } else {
        const double half_width = 0.45 * std::sin(kPi * std::pow(v, 0.8)) * (0.55 + 0.45 * v);
        inside = std::fabs(u - 0.5) < half_width;
        shade = std::fabs(u - 0.5) < 0.025 ? 0.75 : 0.85 + 0.15 * (1 - std::fabs(u - 0.5) * 2);
      }
      uint8_t* p = &t.rgba[(size_t(y) * n + x) * 4];
      const bool conifer = species == TreeSpecies::conifer;
      p[0] = uint8_t((conifer ? 40 : 70) * shade);
      p[1] = uint8_t((conifer ? 95 : 135 + 40 * v) * shade);
      p[2] = uint8_t((conifer ? 45 : 40) * shade);
      p[3] = inside ? 255 : 0;
    }
  return t;
}

}  // namespace

Mesh generate_tree(const TreeOptions& o) {
  if (o.branching_depth < 1 || o.branching_depth > 5) throw Error("tree branching depth must be between 1 and 5");
  if (o.leaf_count < 0 || o.leaf_count > 500000) throw Error("tree leaf count must be between 0 and 500000");
  if (!(o.leaf_size > 0 && o.leaf_size <= 0.5f)) throw Error("leaf size must be in (0, 0.5] of the tree height");
  if (!(o.height > 0) || !std::isfinite(o.height)) throw Error("tree height must be a positive number");
  if (o.radial_segments < 3 || o.radial_segments > 64) throw Error("radial segments must be between 3 and 64");
  const Species& sp = o.species == TreeSpecies::conifer ? kConifer : kBroadleaf;
  Random rng(o.seed * 0x9e3779b97f4a7c15ULL + (o.species == TreeSpecies::conifer ? 17 : 3));
  const double H = o.height;

  // 1. Branch skeleton, breadth first.
  std::vector<Branch> branches;
  V trunk_dir = unit(V{rng.uniform(-0.05, 0.05), 1, rng.uniform(-0.05, 0.05)});
  branches.push_back(grow_branch({0, 0, 0}, trunk_dir, H * sp.trunk_fraction, H * sp.radius_fraction, 0,
                                 o.species == TreeSpecies::conifer ? 0.05 : sp.tropism, rng));
  for (size_t bi = 0; bi < branches.size(); ++bi) {
    const Branch parent = branches[bi];
    const int level = parent.level + 1;
    if (level > o.branching_depth) continue;
    const int count = sp.children[parent.level];
    double azimuth = rng.uniform(0, 2 * kPi);
    for (int c = 0; c < count; ++c) {
      double t;
      if (o.species == TreeSpecies::conifer && parent.level == 0)
        t = sp.child_start + (0.97 - sp.child_start) * (c + rng.uniform(0.2, 0.8)) / count;  // whorl-like
      else
        t = sp.child_start + (1.0 - sp.child_start) * (c + rng.uniform(0.1, 0.9)) / count;
      V p, d;
      double r;
      sample_branch(parent, t, p, d, r);
      azimuth += 2.39996323 + rng.uniform(-0.3, 0.3);  // golden angle
      V side = any_perpendicular(d);
      side = rotate(side, d, azimuth);
      double angle = sp.angle_deg[level] * kPi / 180 * rng.uniform(0.8, 1.2);
      V dir = rotate(d, unit(cross(d, side)), angle);
      double len = parent.length * sp.length_ratio[level] * rng.uniform(0.8, 1.2);
      if (o.species == TreeSpecies::conifer && parent.level == 0) len = H * 0.42 * std::pow(1.0 - t, 0.9) + H * 0.03;
      else if (o.species == TreeSpecies::broadleaf) len *= 1.0 - 0.45 * (t - sp.child_start);
      if (parent.level == 0 && o.species == TreeSpecies::broadleaf && c == count - 1) {
        // The leader continues the trunk upward.
        dir = unit(add(d, V{rng.uniform(-0.2, 0.2), 0.6, rng.uniform(-0.2, 0.2)}));
        len = parent.length * 0.9;
      }
      double radius = std::max(r * std::pow(sp.length_ratio[level], 0.9) * 0.9, H * 0.0008);
      branches.push_back(grow_branch(p, dir, len, radius, level, sp.tropism, rng));
    }
  }

  // 2. Wood mesh.
  Mesh m;
  m.element_names = {"trunk", "branches", "leaves"};
  for (const Branch& b : branches) {
    int segments = std::max(3, o.radial_segments - 3 * b.level);
    append_tube(m, b, segments, b.level == 0 ? 0 : 1);
  }

  // 3. Leaves on the outer branches, in proportion to their length; counts are exact.
  std::vector<size_t> outer;
  double total = 0;
  for (size_t i = 0; i < branches.size(); ++i)
    if (branches[i].level >= std::max(1, o.branching_depth - 1)) {
      outer.push_back(i);
      total += branches[i].length * (branches[i].level == o.branching_depth ? 1.0 : 0.4);
    }
  const double size = o.leaf_size * H;
  int placed = 0;
  double acc = 0;
  for (size_t oi = 0; oi < outer.size() && o.leaf_count > 0; ++oi) {
    const Branch& b = branches[outer[oi]];
    acc += b.length * (b.level == o.branching_depth ? 1.0 : 0.4);
    int target = oi + 1 == outer.size() ? o.leaf_count : int(std::lround(o.leaf_count * acc / total));
    for (; placed < target; ++placed) {
      V p, d;
      double r;
      sample_branch(b, rng.uniform(b.level == o.branching_depth ? 0.15 : 0.5, 1.0), p, d, r);
      V out = any_perpendicular(d);
      out = rotate(out, d, rng.uniform(0, 2 * kPi));
      V axis;  // from petiole to tip
      if (o.species == TreeSpecies::conifer) axis = unit(add(scale(d, 0.9), scale(out, 0.6)));
      else axis = unit(add(add(scale(out, 1.0), scale(d, 0.5)), V{0, rng.uniform(-0.2, 0.6), 0}));
      V across = unit(cross(axis, V{rng.uniform(-0.4, 0.4), 1, rng.uniform(-0.4, 0.4)}));
      V n = unit(cross(across, axis));
      const double len = size * rng.uniform(0.75, 1.25);
      const double half = 0.5 * len * sp.leaf_width;
      V base = add(p, scale(out, r));
      V c0 = sub(base, scale(across, half)), c1 = add(base, scale(across, half));
      V c2 = add(c1, scale(axis, len)), c3 = add(c0, scale(axis, len));
      const uint32_t v0 = uint32_t(m.vertex_count());
      const V corners[4] = {c0, c1, c2, c3};
      const float uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
      for (int k = 0; k < 4; ++k) {
        m.positions.insert(m.positions.end(), {float(corners[k][0]), float(corners[k][1]), float(corners[k][2])});
        m.normals.insert(m.normals.end(), {float(n[0]), float(n[1]), float(n[2])});
        m.uvs.insert(m.uvs.end(), {uv[2 * k], uv[2 * k + 1]});
      }
      m.triangles.insert(m.triangles.end(), {v0, v0 + 1, v0 + 2, v0, v0 + 2, v0 + 3});
      m.element_ids.insert(m.element_ids.end(), {2, 2});
      m.material_ids.insert(m.material_ids.end(), {1, 1});
    }
  }
  if (o.leaf_count == 0) m.element_names.pop_back();

  Material bark{"bark"};
  bark.base_color = o.species == TreeSpecies::conifer ? std::array<float, 4>{0.16f, 0.09f, 0.05f, 1.f}
                                                     : std::array<float, 4>{0.20f, 0.14f, 0.09f, 1.f};
  Material leaf{"leaf"};
  leaf.base_color_texture = 0;
  leaf.alpha_mask = true;
  leaf.alpha_cutoff = 0.5f;
  leaf.double_sided = true;
  m.materials = {bark, leaf};
  m.textures = {make_leaf_texture(o.species)};
  check_consistent(m);
  return m;
}

}  // namespace formwerk
