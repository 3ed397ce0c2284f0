// The optimisation of adaptive billboard clouds (Kratt et al. 2014 / thesis Sec. 3.2-3.3): initial
// sub-graphs by bounding-box size from the tips to the trunk, three generators per sub-graph chosen
// by quality (Eq. 3.4), split where the threshold is missed, merge where a parent passes, then
// texture baking with the core rasteriser into one atlas.
#include "formwerk/lod/billboard_cloud.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"
#include "formwerk/core/rasterizer.h"
#include "formwerk/lod/billboard.h"
#include "formwerk/lod/skeleton.h"
#include "formwerk/lod/tree_parts.h"

namespace formwerk::lod {

namespace {

struct Subgraph {
  uint32_t node = 0;
  bool whole = true;  // the node's whole subtree, or only the node's own leaves and twigs
};

struct Choice {
  BillboardSet set;
  double quality = -1;
};

struct Context {
  const Mesh& mesh;
  const TreeParts& parts;
  const TreeSkeleton& sk;
  double unit;            // mesh units per unit-cube unit
  double mean_occlusion;  // sigma-bar over all leaves (1 without occlusion weighting)
};

// Nodes of the subtree rooted at n (iterative DFS).
std::vector<uint32_t> subtree_nodes(const TreeSkeleton& sk, uint32_t n) {
  std::vector<uint32_t> out, stack{n};
  while (!stack.empty()) {
    uint32_t u = stack.back();
    stack.pop_back();
    out.push_back(u);
    for (uint32_t c : sk.nodes[u].children) stack.push_back(c);
  }
  return out;
}

// Triangles a sub-graph's billboards replace: its leaves and its thin wood.
std::vector<uint32_t> geometry(const Context& c, const Subgraph& g, double keep_radius) {
  std::vector<uint32_t> tris;
  auto add_node = [&](uint32_t n) {
    for (uint32_t l : c.sk.leaves[n]) tris.insert(tris.end(), c.parts.leaves[l].triangles.begin(), c.parts.leaves[l].triangles.end());
    if (c.sk.nodes[n].radius < keep_radius) tris.insert(tris.end(), c.sk.wood[n].begin(), c.sk.wood[n].end());
  };
  if (g.whole)
    for (uint32_t n : subtree_nodes(c.sk, g.node)) add_node(n);
  else
    add_node(g.node);
  return tris;
}

double diagonal_of(const Mesh& m, const std::vector<uint32_t>& tris) { return bounds(m, tris).diagonal(); }

Choice best_billboards(const Context& c, const Subgraph& g, const std::vector<uint32_t>& tris, double eps,
                       const OcclusionField* field, int sections) {
  Choice best;
  const Point3 connector = c.sk.nodes[g.node].position;
  auto consider = [&](BillboardSet s) {
    // Eq. 3.4, divided by the tree's mean occlusion so that one threshold means the same for any
    // tree: an averagely occluded sub-graph needs coverage = threshold, a more occluded one less.
    const double q = std::min(1.0, quality(c.mesh, tris, s, eps, field) / c.mean_occlusion);
    // Ties go to the set with fewer quads.
    if (q > best.quality + 1e-9 || (std::fabs(q - best.quality) <= 1e-9 && s.quads.size() < best.set.quads.size())) {
      best.quality = q;
      best.set = std::move(s);
    }
  };
  try {
    consider(plane_fit(c.mesh, tris));
    consider(basic_cross(c.mesh, tris, connector));
    consider(plane_fit_strip(c.mesh, tris, connector, sections));
  } catch (const Error&) {
    // Geometry without extent (a single degenerate leaf): no billboard for it.
  }
  return best;
}

struct Outcome {
  std::vector<std::pair<Subgraph, Choice>> billboarded;
  std::vector<Subgraph> polygonal;
};

// force: a sub-graph that cannot be split further takes its best billboards even below the
// threshold, instead of staying polygonal (used when a small triangle budget must be met).
Outcome optimise(const Context& c, const LodOptions& o, double eps, double threshold, double keep_radius,
                 double initial_size, const OcclusionField* field, bool force = false) {
  Outcome out;
  // Initial sub-graphs (Sec. 3.2.2): the largest subtrees whose geometry fits the initial size.
  std::vector<Subgraph> queue;
  {
    std::vector<uint32_t> stack{0};
    while (!stack.empty()) {
      uint32_t n = stack.back();
      stack.pop_back();
      std::vector<uint32_t> tris = geometry(c, {n, true}, keep_radius);
      if (tris.empty()) continue;
      if (diagonal_of(c.mesh, tris) <= initial_size || c.sk.nodes[n].children.empty()) {
        queue.push_back({n, true});
      } else {
        queue.push_back({n, false});
        for (uint32_t ch : c.sk.nodes[n].children) stack.push_back(ch);
      }
    }
  }
  // Keep or split.
  while (!queue.empty()) {
    Subgraph g = queue.back();
    queue.pop_back();
    std::vector<uint32_t> tris = geometry(c, g, keep_radius);
    if (tris.empty()) continue;
    Choice ch = best_billboards(c, g, tris, eps, field, o.strip_sections);
    if (ch.quality >= threshold) {
      out.billboarded.emplace_back(g, std::move(ch));
    } else if (g.whole && !c.sk.nodes[g.node].children.empty() && !force) {
      queue.push_back({g.node, false});
      for (uint32_t n : c.sk.nodes[g.node].children) queue.push_back({n, true});
    } else if (force && ch.quality >= 0) {
      out.billboarded.emplace_back(g, std::move(ch));
    } else {
      out.polygonal.push_back(g);
    }
  }
  // Merge: where every piece under a node is billboarded, try the node's whole subtree at once.
  for (bool merged = true; merged;) {
    merged = false;
    std::vector<int> owner(c.sk.nodes.size(), -1);  // node -> index of the billboarded entry covering it
    for (size_t i = 0; i < out.billboarded.size(); ++i) {
      const Subgraph& g = out.billboarded[i].first;
      if (g.whole)
        for (uint32_t n : subtree_nodes(c.sk, g.node)) owner[n] = int(i);
      else
        owner[g.node] = int(i);
    }
    std::vector<bool> poly(c.sk.nodes.size(), false);
    for (const Subgraph& g : out.polygonal)
      for (uint32_t n : g.whole ? subtree_nodes(c.sk, g.node) : std::vector<uint32_t>{g.node}) poly[n] = true;
    for (size_t i = 0; i < out.billboarded.size() && !merged; ++i) {
      const Subgraph& g = out.billboarded[i].first;
      const int p = c.sk.nodes[g.node].parent;
      if (p < 0) continue;
      const std::vector<uint32_t> nodes = subtree_nodes(c.sk, uint32_t(p));
      bool all_billboarded = true;
      size_t entries = 0;
      std::vector<bool> seen(out.billboarded.size(), false);
      for (uint32_t n : nodes) {
        if (poly[n]) all_billboarded = false;
        if (owner[n] >= 0 && !seen[size_t(owner[n])]) seen[size_t(owner[n])] = true, ++entries;
      }
      if (!all_billboarded || entries < 2) continue;
      std::vector<uint32_t> tris = geometry(c, {uint32_t(p), true}, keep_radius);
      Choice ch = best_billboards(c, {uint32_t(p), true}, tris, eps, field, o.strip_sections);
      size_t quads_before = 0;
      for (size_t j = 0; j < seen.size(); ++j)
        if (seen[j]) quads_before += out.billboarded[j].second.set.quads.size();
      if (ch.quality >= threshold && ch.set.quads.size() < quads_before) {
        std::vector<std::pair<Subgraph, Choice>> kept;
        for (size_t j = 0; j < out.billboarded.size(); ++j)
          if (!seen[j]) kept.push_back(std::move(out.billboarded[j]));
        kept.emplace_back(Subgraph{uint32_t(p), true}, std::move(ch));
        out.billboarded = std::move(kept);
        merged = true;
      }
    }
  }
  return out;
}

size_t count_triangles(const Context& c, const Outcome& r, double keep_radius, size_t* wood, size_t* leaves) {
  size_t w = 0, l = 0, quads = 0;
  for (size_t n = 0; n < c.sk.nodes.size(); ++n)
    if (c.sk.nodes[n].radius >= keep_radius) w += c.sk.wood[n].size();
  for (const Subgraph& g : r.polygonal) l += geometry(c, g, keep_radius).size();
  for (const auto& b : r.billboarded) quads += b.second.set.quads.size();
  if (wood) *wood = w;
  if (leaves) *leaves = l;
  return w + l + 2 * quads;
}

// Copies the given triangles of `src` (with attributes, materials and textures) as one element.
void copy_triangles(Mesh& dst, const Mesh& src, const std::vector<uint32_t>& tris, uint32_t element,
                    uint32_t material_offset) {
  std::vector<int64_t> remap(src.vertex_count(), -1);
  for (uint32_t t : tris) {
    for (int i = 0; i < 3; ++i) {
      const uint32_t v = src.triangles[3 * t + i];
      if (remap[v] < 0) {
        remap[v] = int64_t(dst.vertex_count());
        dst.positions.insert(dst.positions.end(), &src.positions[3 * v], &src.positions[3 * v] + 3);
        if (!src.normals.empty()) dst.normals.insert(dst.normals.end(), &src.normals[3 * v], &src.normals[3 * v] + 3);
        else dst.normals.insert(dst.normals.end(), {0, 1, 0});
        if (!src.uvs.empty()) dst.uvs.insert(dst.uvs.end(), &src.uvs[2 * v], &src.uvs[2 * v] + 2);
        else dst.uvs.insert(dst.uvs.end(), {0, 0});
      }
      dst.triangles.push_back(uint32_t(remap[v]));
    }
    dst.element_ids.push_back(element);
    dst.material_ids.push_back(material_offset + src.material_of(t));
  }
}

Mesh subset(const Mesh& src, const std::vector<uint32_t>& tris) {
  Mesh m;
  m.materials = src.materials;
  m.textures = src.textures;
  if (m.materials.empty()) m.materials.push_back(Material{"default"});
  copy_triangles(m, src, tris, 0, 0);
  if (src.uvs.empty()) m.uvs.clear();
  m.element_names = {"part"};
  return m;
}

}  // namespace

LodResult build_billboard_cloud(const Mesh& tree, const LodOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(o.epsilon > 0 && o.epsilon < 1)) throw Error("epsilon must be in (0, 1) unit-cube units");
  if (!(o.quality_threshold > 0 && o.quality_threshold <= 1)) throw Error("the quality threshold must be in (0, 1]");
  if (!(o.influence_radius > 0 && o.influence_radius < 1)) throw Error("the influence radius must be in (0, 1) unit-cube units");
  if (!(o.initial_size > 0 && o.initial_size <= 2)) throw Error("the initial sub-graph size must be in (0, 2] unit-cube units");
  if (o.strip_sections < 1 || o.strip_sections > 16) throw Error("strip sections must be between 1 and 16");
  if (o.atlas_texels < 1024 || o.atlas_texels > (size_t(1) << 26)) throw Error("the atlas texel budget must be between 1024 and 64M");
  if (o.triangle_budget > 0 && o.triangle_budget < 4)
    throw Error("a triangle budget below 4 cannot hold a billboard cross (2 quads)");
  check_consistent(tree);
  if (tree.triangles.empty()) throw Error("the tree model is empty");
  Bounds b = bounds(tree);
  const auto ext = b.extent();
  const double unit = std::max({ext[0], ext[1], ext[2]});  // mesh units per unit-cube unit
  if (!(unit > 0)) throw Error("the tree model has no extent");

  const TreeParts parts = split_tree(tree);
  if (parts.leaves.empty()) throw Error("the model has no foliage (no leaf elements and no small flat parts): nothing to turn into billboards");
  const TreeSkeleton sk = build_skeleton(tree, parts);
  std::vector<Point3> centers;
  for (const Leaf& l : parts.leaves) centers.push_back(l.center);
  // The thesis's radius (0.01 of the unit cube) assumes leaves smaller than that; with larger
  // leaves every generator would be an isolated spike, so the radius is at least twice the median
  // leaf size.
  std::vector<double> sizes;
  for (const Leaf& l : parts.leaves) sizes.push_back(l.size);
  std::nth_element(sizes.begin(), sizes.begin() + sizes.size() / 2, sizes.end());
  const double radius = std::max(o.influence_radius * unit, 2 * sizes[sizes.size() / 2]);
  OcclusionField field(centers, radius);
  const OcclusionField* f = o.occlusion ? &field : nullptr;
  double mean_sigma = 1;
  if (f) {
    double sum = 0;
    for (const Point3& p : centers) sum += field.occlusion(p);
    mean_sigma = std::max(1e-6, sum / double(centers.size()));
  }
  Context c{tree, parts, sk, unit, mean_sigma};

  // Under a budget, one relaxation parameter s in [0, 1] moves every knob towards fewer, larger
  // billboards (larger epsilon, lower threshold, more wood baked, larger initial sub-graphs); the
  // smallest s that fits is found by bisection, so the budget is used rather than undershot.
  struct Knobs {
    double eps, threshold, keep, size;
    bool force;
  };
  // Past the middle of the range, sub-graphs no longer fall back to polygons: at small budgets a
  // billboard always beats the few leaves the budget could keep. The initial size then sets how
  // many billboards there are.
  auto knobs = [&](double s) {
    if (s < 0.5)
      return Knobs{o.epsilon * (1 + 18 * s), o.quality_threshold * (1 - 1.6 * s), o.keep_wood_radius * std::pow(50.0, 2 * s),
                   o.initial_size, false};
    const double t = 2 * s - 1;
    return Knobs{o.epsilon * 10, o.quality_threshold * 0.2, o.keep_wood_radius * 50 * std::pow(1000.0, t),
                 std::min(2.0, o.initial_size * std::pow(2.0 / o.initial_size, t)), true};
  };
  auto run = [&](const Knobs& k) { return optimise(c, o, k.eps * unit, k.threshold, k.keep * unit, k.size * unit, f, k.force); };
  Knobs chosen = knobs(0);
  Outcome r = run(chosen);
  if (o.triangle_budget > 0 && count_triangles(c, r, chosen.keep * unit, nullptr, nullptr) > o.triangle_budget) {
    Knobs hi_k = knobs(1);
    Outcome hi = run(hi_k);
    double lo_s = 0, hi_s = 1;
    for (int step = 0; step < 10; ++step) {
      const double mid = 0.5 * (lo_s + hi_s);
      Knobs mk = knobs(mid);
      Outcome mr = run(mk);
      if (count_triangles(c, mr, mk.keep * unit, nullptr, nullptr) <= o.triangle_budget) {
        hi_s = mid;
        hi = std::move(mr);
        hi_k = mk;
      } else {
        lo_s = mid;
      }
    }
    r = std::move(hi);
    chosen = hi_k;
  }
  const double eps = chosen.eps, threshold = chosen.threshold, keep = chosen.keep;
  LodStats st;
  st.epsilon = eps;
  st.quality_threshold = threshold;
  st.triangles = count_triangles(c, r, keep * unit, &st.wood_triangles, &st.leaf_triangles);
  if (o.triangle_budget > 0 && st.triangles > o.triangle_budget)
    throw Error("could not meet the triangle budget of " + std::to_string(o.triangle_budget) + " (best: " +
                std::to_string(st.triangles) + ")");

  // Output geometry: kept wood, polygonal foliage, billboards.
  LodResult out;
  Mesh& m = out.mesh;
  m.element_names = {"wood", "leaves", "billboards"};
  m.materials = tree.materials.empty() ? std::vector<Material>{Material{"default"}} : tree.materials;
  m.textures = tree.textures;
  std::vector<uint32_t> wood;
  for (size_t n = 0; n < sk.nodes.size(); ++n)
    if (sk.nodes[n].radius >= keep * unit) wood.insert(wood.end(), sk.wood[n].begin(), sk.wood[n].end());
  copy_triangles(m, tree, wood, 0, 0);
  for (const Subgraph& g : r.polygonal) copy_triangles(m, tree, geometry(c, g, keep * unit), 1, 0);

  // Baking: one image per quad, sized by its share of the texel budget, packed in shelves.
  struct Tile {
    Billboard q;
    size_t subgraph;
    int w = 0, h = 0, x = 0, y = 0;
  };
  std::vector<Tile> tiles;
  double total_area = 0;
  for (size_t i = 0; i < r.billboarded.size(); ++i)
    for (const Billboard& q : r.billboarded[i].second.set.quads) {
      tiles.push_back({q, i, 0, 0, 0, 0});
      total_area += q.area();
    }
  const double usable = 0.85 * double(o.atlas_texels);  // packing loses some space
  for (Tile& t : tiles) {
    const double lu = std::sqrt(t.q.u[0] * t.q.u[0] + t.q.u[1] * t.q.u[1] + t.q.u[2] * t.q.u[2]);
    const double lv = std::sqrt(t.q.v[0] * t.q.v[0] + t.q.v[1] * t.q.v[1] + t.q.v[2] * t.q.v[2]);
    const double texels = std::max(16.0, usable * t.q.area() / std::max(total_area, 1e-300));
    t.w = std::clamp(int(std::sqrt(texels * lu / std::max(lv, 1e-300))), 2, 2048);
    t.h = std::clamp(int(texels / t.w), 2, 2048);
  }
  std::vector<size_t> by_height(tiles.size());
  for (size_t i = 0; i < tiles.size(); ++i) by_height[i] = i;
  std::sort(by_height.begin(), by_height.end(), [&](size_t a, size_t bb) { return tiles[a].h > tiles[bb].h; });
  // Square power-of-two atlas within the texel budget; tiles shrink until the shelves fit.
  int atlas_w = 64;
  while (size_t(atlas_w) * 2 * size_t(atlas_w) * 2 <= o.atlas_texels) atlas_w *= 2;
  int atlas_h = atlas_w;
  for (int attempt = 0; attempt < 40; ++attempt) {
    int x = 1, y = 1, row_h = 0;
    for (size_t i : by_height) {
      Tile& t = tiles[i];
      t.w = std::min(t.w, atlas_w - 2);
      if (x + t.w + 1 > atlas_w) {
        x = 1;
        y += row_h + 1;
        row_h = 0;
      }
      t.x = x;
      t.y = y;
      x += t.w + 1;
      row_h = std::max(row_h, t.h);
    }
    if (y + row_h + 1 <= atlas_h) break;
    for (Tile& t : tiles) {
      t.w = std::max(2, int(t.w * 0.92));
      t.h = std::max(2, int(t.h * 0.92));
    }
    std::sort(by_height.begin(), by_height.end(), [&](size_t a, size_t bb) { return tiles[a].h > tiles[bb].h; });
  }
  Texture atlas;
  atlas.name = "billboard_atlas";
  atlas.width = atlas_w;
  atlas.height = atlas_h;
  atlas.rgba.assign(size_t(atlas_w) * atlas_h * 4, 0);
  std::vector<Mesh> sources(r.billboarded.size());
  for (size_t i = 0; i < r.billboarded.size(); ++i) sources[i] = subset(tree, geometry(c, r.billboarded[i].first, keep * unit));
  double mean_rgb[3] = {0, 0, 0}, opaque = 0;
  for (Tile& t : tiles) {
    const Mesh& src = sources[t.subgraph];
    Point3 n = t.q.normal();
    Vec3 center{t.q.corner[0] + 0.5 * (t.q.u[0] + t.q.v[0]), t.q.corner[1] + 0.5 * (t.q.u[1] + t.q.v[1]),
                t.q.corner[2] + 0.5 * (t.q.u[2] + t.q.v[2])};
    const double depth = diagonal_of(src, [&] {
      std::vector<uint32_t> all(src.triangle_count());
      for (size_t k = 0; k < all.size(); ++k) all[k] = uint32_t(k);
      return all;
    }()) + 1e-9;
    Vec3 eye{center[0] + n[0] * 2 * depth, center[1] + n[1] * 2 * depth, center[2] + n[2] * 2 * depth};
    const double lu = std::sqrt(t.q.u[0] * t.q.u[0] + t.q.u[1] * t.q.u[1] + t.q.u[2] * t.q.u[2]);
    const double lv = std::sqrt(t.q.v[0] * t.q.v[0] + t.q.v[1] * t.q.v[1] + t.q.v[2] * t.q.v[2]);
    Camera cam = Camera::look_at(eye, center, {t.q.v[0] / lv, t.q.v[1] / lv, t.q.v[2] / lv});
    cam.set_orthographic(-lu / 2, lu / 2, -lv / 2, lv / 2, 0.5 * depth, 3.5 * depth);
    RasterOptions ro;
    ro.width = t.w;
    ro.height = t.h;
    ro.samples_per_axis = 2;
    ro.shade_color = true;
    RasterResult img = rasterize(src, cam, ro);
    for (int yy = 0; yy < t.h; ++yy)
      for (int xx = 0; xx < t.w; ++xx) {
        const uint8_t* s = &img.color[(size_t(yy) * t.w + xx) * 4];
        uint8_t* d = &atlas.rgba[(size_t(t.y + yy) * atlas_w + t.x + xx) * 4];
        const double a = s[3] / 255.0;
        for (int k = 0; k < 3; ++k) d[k] = a > 0 ? uint8_t(std::min(255.0, s[k] / a)) : 0;
        d[3] = s[3];
        if (a > 0.5) {
          for (int k = 0; k < 3; ++k) mean_rgb[k] += d[k];
          opaque += 1;
        }
      }
  }
  // Transparent texels take the mean foliage colour so that mip-mapping does not darken edges.
  if (opaque > 0)
    for (size_t p = 0; p < atlas.rgba.size(); p += 4)
      if (atlas.rgba[p + 3] == 0)
        for (int k = 0; k < 3; ++k) atlas.rgba[p + k] = uint8_t(mean_rgb[k] / opaque);
  const uint32_t atlas_material = uint32_t(m.materials.size());
  Material bm{"billboards"};
  bm.base_color_texture = int(m.textures.size());
  bm.alpha_mask = true;
  bm.alpha_cutoff = 0.5f;
  bm.double_sided = true;
  m.materials.push_back(bm);
  m.textures.push_back(std::move(atlas));
  for (const Tile& t : tiles) {
    const Point3 n = t.q.normal();
    const uint32_t base = uint32_t(m.vertex_count());
    const Point3 corners[4] = {t.q.corner,
                               {t.q.corner[0] + t.q.u[0], t.q.corner[1] + t.q.u[1], t.q.corner[2] + t.q.u[2]},
                               {t.q.corner[0] + t.q.u[0] + t.q.v[0], t.q.corner[1] + t.q.u[1] + t.q.v[1], t.q.corner[2] + t.q.u[2] + t.q.v[2]},
                               {t.q.corner[0] + t.q.v[0], t.q.corner[1] + t.q.v[1], t.q.corner[2] + t.q.v[2]}};
    // Image x runs along u, image rows from the v end (top) to the corner (bottom).
    const float u0 = float(t.x) / atlas_w, u1 = float(t.x + t.w) / atlas_w;
    const float v_top = float(t.y) / atlas_h, v_bottom = float(t.y + t.h) / atlas_h;
    const float uv[8] = {u0, v_bottom, u1, v_bottom, u1, v_top, u0, v_top};
    for (int k = 0; k < 4; ++k) {
      m.positions.insert(m.positions.end(), {float(corners[k][0]), float(corners[k][1]), float(corners[k][2])});
      m.normals.insert(m.normals.end(), {float(n[0]), float(n[1]), float(n[2])});
      m.uvs.insert(m.uvs.end(), {uv[2 * k], uv[2 * k + 1]});
    }
    m.triangles.insert(m.triangles.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    m.element_ids.insert(m.element_ids.end(), {2, 2});
    m.material_ids.insert(m.material_ids.end(), {atlas_material, atlas_material});
  }
  check_consistent(m);

  st.billboards = tiles.size();
  st.subgraphs = r.billboarded.size();
  double qsum = 0;
  for (const auto& bb : r.billboarded) {
    ++st.by_generator[size_t(bb.second.set.generator)];
    qsum += bb.second.quality;
  }
  st.mean_quality = r.billboarded.empty() ? 0 : qsum / double(r.billboarded.size());
  st.atlas_width = atlas_w;
  st.atlas_height = atlas_h;
  st.triangles = m.triangle_count();
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.stats = st;
  return out;
}

std::string lod_stats_json(const LodStats& s, int indent) {
  nlohmann::ordered_json j;
  j["triangles"] = s.triangles;
  j["triangle_rule"] = "a billboard quad counts as 2 triangles";
  j["billboards"] = s.billboards;
  j["subgraphs_by_generator"] = {{"basic_cross", s.by_generator[0]}, {"plane_fit", s.by_generator[1]},
                                 {"plane_fit_strip", s.by_generator[2]}};
  j["wood_triangles"] = s.wood_triangles;
  j["polygonal_leaf_triangles"] = s.leaf_triangles;
  j["atlas"] = {{"width", s.atlas_width}, {"height", s.atlas_height}};
  j["epsilon"] = s.epsilon;
  j["quality_threshold"] = s.quality_threshold;
  j["mean_quality"] = s.mean_quality;
  j["seconds"] = s.seconds;
  return j.dump(indent);
}

}  // namespace formwerk::lod
