#include "formwerk/core/repair.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <unordered_map>
#include <unordered_set>

#include "formwerk/core/error.h"
#include "formwerk/core/union_find.h"

namespace formwerk {

namespace {

struct PositionHash {
  const Mesh* m;
  size_t operator()(uint32_t v) const {
    uint32_t a[3];
    for (int k = 0; k < 3; ++k) {
      float x = m->positions[3 * v + k] + 0.0f;  // -0 and +0 compare equal, so they must hash equal
      std::memcpy(&a[k], &x, 4);
    }
    return size_t(a[0]) * 73856093u ^ size_t(a[1]) * 19349663u ^ size_t(a[2]) * 83492791u;
  }
};
struct PositionEq {
  const Mesh* m;
  bool operator()(uint32_t a, uint32_t b) const {
    const float* p = &m->positions[3 * a];
    const float* q = &m->positions[3 * b];
    return p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
  }
};

bool zero_area(const Mesh& m, const uint32_t* f) {
  const Vec3 n = triangle_normal(m, f[0], f[1], f[2]);
  return n[0] == 0 && n[1] == 0 && n[2] == 0;
}

uint64_t edge_key(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

}  // namespace

std::vector<uint32_t> exact_weld_map(const Mesh& mesh) {
  const size_t nv = mesh.vertex_count();
  std::vector<uint32_t> map(nv);
  std::unordered_map<uint32_t, uint32_t, PositionHash, PositionEq> first(nv, PositionHash{&mesh}, PositionEq{&mesh});
  for (uint32_t v = 0; v < nv; ++v) map[v] = first.emplace(v, v).first->second;
  return map;
}

ValidationReport validate(const Mesh& mesh) {
  check_consistent(mesh);
  ValidationReport r;
  r.vertices = mesh.vertex_count();
  r.triangles = mesh.triangle_count();
  const std::vector<uint32_t> w = exact_weld_map(mesh);
  const size_t nt = mesh.triangle_count();

  struct EdgeInfo {
    uint32_t count = 0;
    uint32_t t0 = 0, t1 = 0;
    bool forward0 = false, forward1 = false;
  };
  std::unordered_map<uint64_t, EdgeInfo> edges;
  edges.reserve(nt * 2);
  std::vector<bool> good(nt, true);
  for (size_t t = 0; t < nt; ++t) {
    uint32_t f[3] = {w[mesh.triangles[3 * t]], w[mesh.triangles[3 * t + 1]], w[mesh.triangles[3 * t + 2]]};
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || zero_area(mesh, f)) {
      ++r.degenerate_triangles;
      good[t] = false;
      continue;
    }
    for (int i = 0; i < 3; ++i) {
      uint32_t a = f[i], b = f[(i + 1) % 3];
      EdgeInfo& e = edges[edge_key(a, b)];
      if (e.count == 0) e.t0 = uint32_t(t), e.forward0 = a < b;
      else if (e.count == 1) e.t1 = uint32_t(t), e.forward1 = a < b;
      ++e.count;
    }
  }
  UnionFind boundary(mesh.vertex_count());
  std::unordered_set<uint32_t> boundary_vertices;
  // Corner union-find: corners (t, i) around one vertex joined across manifold edges.
  UnionFind corners(3 * nt);
  auto corner_of = [&](uint32_t t, uint32_t v) -> uint32_t {
    for (uint32_t i = 0; i < 3; ++i)
      if (w[mesh.triangles[3 * t + i]] == v) return 3 * t + i;
    return 3 * t;
  };
  for (const auto& [key, e] : edges) {
    uint32_t a = uint32_t(key >> 32), b = uint32_t(key & 0xffffffffu);
    if (e.count == 1) {
      ++r.boundary_edges;
      boundary.unite(a, b);
      boundary_vertices.insert(a);
      boundary_vertices.insert(b);
    } else if (e.count > 2) {
      ++r.non_manifold_edges;
    } else {
      if (e.forward0 == e.forward1) ++r.inconsistent_edges;
      corners.unite(corner_of(e.t0, a), corner_of(e.t1, a));
      corners.unite(corner_of(e.t0, b), corner_of(e.t1, b));
    }
  }
  std::unordered_set<uint32_t> loops;
  for (uint32_t v : boundary_vertices) loops.insert(boundary.find(v));
  r.boundary_loops = loops.size();

  std::unordered_map<uint32_t, uint32_t> fan_of_vertex;  // vertex -> one corner root
  std::unordered_set<uint32_t> nm_vertices;
  for (size_t t = 0; t < nt; ++t) {
    if (!good[t]) continue;
    for (uint32_t i = 0; i < 3; ++i) {
      uint32_t v = w[mesh.triangles[3 * t + i]];
      uint32_t root = corners.find(uint32_t(3 * t + i));
      auto [it, inserted] = fan_of_vertex.emplace(v, root);
      if (!inserted && it->second != root) nm_vertices.insert(v);
    }
  }
  r.non_manifold_vertices = nm_vertices.size();
  r.manifold = r.non_manifold_edges == 0 && r.non_manifold_vertices == 0;
  r.closed = r.boundary_edges == 0 && r.non_manifold_edges == 0 && nt > r.degenerate_triangles;
  r.oriented = r.manifold && r.inconsistent_edges == 0;
  return r;
}

RepairReport repair(Mesh& mesh, const RepairOptions& options) {
  check_consistent(mesh);
  if (!(options.weld_tolerance >= 0) || !std::isfinite(options.weld_tolerance))
    throw Error("weld tolerance must be a finite number >= 0");
  RepairReport report;
  const size_t nv = mesh.vertex_count();
  auto same_attributes = [&](uint32_t a, uint32_t b) {
    if (!options.keep_attribute_seams) return true;
    for (int k = 0; k < 3 && !mesh.normals.empty(); ++k)
      if (std::fabs(mesh.normals[3 * a + k] - mesh.normals[3 * b + k]) > 1e-6f) return false;
    for (int k = 0; k < 2 && !mesh.uvs.empty(); ++k)
      if (std::fabs(mesh.uvs[2 * a + k] - mesh.uvs[2 * b + k]) > 1e-6f) return false;
    return true;
  };

  // 1. Weld.
  std::vector<uint32_t> rep(nv);
  for (uint32_t v = 0; v < nv; ++v) rep[v] = v;
  if (options.weld_tolerance == 0) {
    std::vector<uint32_t> w = exact_weld_map(mesh);
    // Among vertices at one position, merge only those with matching attributes.
    std::unordered_map<uint32_t, std::vector<uint32_t>> reps;  // position class -> representatives
    for (uint32_t v = 0; v < nv; ++v) {
      auto& list = reps[w[v]];
      bool merged = false;
      for (uint32_t r : list)
        if (same_attributes(r, v)) {
          rep[v] = r;
          merged = true;
          break;
        }
      if (!merged) list.push_back(v);
    }
  } else {
    const double cell = options.weld_tolerance;
    const double tol2 = cell * cell;
    std::unordered_map<uint64_t, std::vector<uint32_t>> grid;
    auto cell_of = [&](double x) { return int64_t(std::floor(x / cell)); };
    auto key = [](int64_t x, int64_t y, int64_t z) {
      return (uint64_t(x & 0x1fffff) << 42) | (uint64_t(y & 0x1fffff) << 21) | uint64_t(z & 0x1fffff);
    };
    for (uint32_t v = 0; v < nv; ++v) {
      const float* p = &mesh.positions[3 * v];
      int64_t cx = cell_of(p[0]), cy = cell_of(p[1]), cz = cell_of(p[2]);
      bool merged = false;
      for (int64_t dx = -1; dx <= 1 && !merged; ++dx)
        for (int64_t dy = -1; dy <= 1 && !merged; ++dy)
          for (int64_t dz = -1; dz <= 1 && !merged; ++dz) {
            auto it = grid.find(key(cx + dx, cy + dy, cz + dz));
            if (it == grid.end()) continue;
            for (uint32_t r : it->second) {
              const float* q = &mesh.positions[3 * r];
              double d2 = 0;
              for (int k = 0; k < 3; ++k) d2 += (double(p[k]) - q[k]) * (double(p[k]) - q[k]);
              if (d2 <= tol2 && same_attributes(r, v)) {
                rep[v] = r;
                merged = true;
                break;
              }
            }
          }
      if (!merged) grid[key(cx, cy, cz)].push_back(v);
    }
  }
  for (uint32_t v = 0; v < nv; ++v)
    if (rep[v] != v) ++report.welded_vertices;
  for (uint32_t& i : mesh.triangles) i = rep[i];

  // 2-3. Degenerate and duplicate triangles.
  std::vector<uint32_t> tris;
  std::vector<uint32_t> eids, mids;
  std::unordered_set<std::string> seen;
  const size_t nt = mesh.triangle_count();
  for (size_t t = 0; t < nt; ++t) {
    const uint32_t* f = &mesh.triangles[3 * t];
    if (options.drop_degenerate && (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || zero_area(mesh, f))) {
      ++report.dropped_degenerate;
      continue;
    }
    if (options.drop_duplicates) {
      uint32_t s[3] = {f[0], f[1], f[2]};
      std::sort(s, s + 3);
      std::string k(reinterpret_cast<const char*>(s), 12);
      if (!seen.insert(k).second) {
        ++report.dropped_duplicates;
        continue;
      }
    }
    tris.insert(tris.end(), f, f + 3);
    if (!mesh.element_ids.empty()) eids.push_back(mesh.element_ids[t]);
    if (!mesh.material_ids.empty()) mids.push_back(mesh.material_ids[t]);
  }
  mesh.triangles = std::move(tris);
  if (!mesh.element_ids.empty()) mesh.element_ids = std::move(eids);
  if (!mesh.material_ids.empty()) mesh.material_ids = std::move(mids);

  // 4. Unused vertices.
  if (options.drop_unused_vertices) {
    std::vector<int64_t> remap(nv, -1);
    for (uint32_t i : mesh.triangles) remap[i] = 0;
    Mesh out;
    size_t next = 0;
    for (uint32_t v = 0; v < nv; ++v) {
      if (remap[v] < 0) {
        ++report.dropped_unused_vertices;
        continue;
      }
      remap[v] = int64_t(next++);
      out.positions.insert(out.positions.end(), &mesh.positions[3 * v], &mesh.positions[3 * v] + 3);
      if (!mesh.normals.empty()) out.normals.insert(out.normals.end(), &mesh.normals[3 * v], &mesh.normals[3 * v] + 3);
      if (!mesh.uvs.empty()) out.uvs.insert(out.uvs.end(), &mesh.uvs[2 * v], &mesh.uvs[2 * v] + 2);
    }
    // Vertices merged away by welding are counted as welded, not as unused.
    report.dropped_unused_vertices -= std::min(report.dropped_unused_vertices, report.welded_vertices);
    for (uint32_t& i : mesh.triangles) i = uint32_t(remap[i]);
    mesh.positions = std::move(out.positions);
    mesh.normals = std::move(out.normals);
    mesh.uvs = std::move(out.uvs);
  }
  report.after = validate(mesh);
  return report;
}

std::vector<uint32_t> triangle_vertices(const Mesh& mesh, const std::vector<uint32_t>& triangles,
                                        const std::vector<uint32_t>* weld) {
  std::vector<uint32_t> v;
  v.reserve(triangles.size() * 3);
  for (uint32_t t : triangles) {
    if (3 * size_t(t) + 2 >= mesh.triangles.size()) throw Error("a triangle index is out of range");
    for (int i = 0; i < 3; ++i) {
      const uint32_t x = mesh.triangles[3 * size_t(t) + i];
      v.push_back(weld ? (*weld)[x] : x);
    }
  }
  if (v.empty()) return v;
  // Sorted and unique: by marking when the index range is small against a sort's cost.
  const auto [lo_it, hi_it] = std::minmax_element(v.begin(), v.end());
  const uint32_t lo = *lo_it, hi = *hi_it;
  const double n = double(v.size());
  if (double(hi - lo) < n * std::log2(n + 1)) {
    std::vector<uint8_t> mark(size_t(hi - lo) + 1, 0);
    for (uint32_t x : v) mark[x - lo] = 1;
    v.clear();
    for (size_t i = 0; i < mark.size(); ++i)
      if (mark[i]) v.push_back(uint32_t(lo + i));
    return v;
  }
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

std::vector<std::vector<uint32_t>> connected_components(const Mesh& mesh, const std::vector<uint32_t>& triangles) {
  const std::vector<uint32_t> w = exact_weld_map(mesh);
  UnionFind uf(mesh.vertex_count());
  for (uint32_t t : triangles) {
    if (3 * size_t(t) + 2 >= mesh.triangles.size()) throw Error("a triangle index is out of range");
    uf.unite(w[mesh.triangles[3 * size_t(t)]], w[mesh.triangles[3 * size_t(t) + 1]]);
    uf.unite(w[mesh.triangles[3 * size_t(t)]], w[mesh.triangles[3 * size_t(t) + 2]]);
  }
  std::unordered_map<uint32_t, size_t> index;
  std::vector<std::vector<uint32_t>> out;
  for (uint32_t t : triangles) {
    auto [it, inserted] = index.emplace(uf.find(w[mesh.triangles[3 * size_t(t)]]), out.size());
    if (inserted) out.emplace_back();
    out[it->second].push_back(t);
  }
  return out;
}

size_t segment_connected_components(Mesh& mesh, const std::string& prefix) {
  check_consistent(mesh);
  const std::vector<uint32_t> w = exact_weld_map(mesh);
  UnionFind uf(mesh.vertex_count());
  const size_t nt = mesh.triangle_count();
  for (size_t t = 0; t < nt; ++t) {
    uf.unite(w[mesh.triangles[3 * t]], w[mesh.triangles[3 * t + 1]]);
    uf.unite(w[mesh.triangles[3 * t]], w[mesh.triangles[3 * t + 2]]);
  }
  std::unordered_map<uint32_t, uint32_t> id_of_root;
  mesh.element_ids.assign(nt, 0);
  mesh.element_names.clear();
  for (size_t t = 0; t < nt; ++t) {
    uint32_t root = uf.find(w[mesh.triangles[3 * t]]);
    auto [it, inserted] = id_of_root.emplace(root, uint32_t(id_of_root.size()));
    if (inserted) mesh.element_names.push_back(prefix + std::to_string(it->second));
    mesh.element_ids[t] = it->second;
  }
  return mesh.element_names.size();
}

TriangleGroups element_or_component_groups(const Mesh& mesh, bool components) {
  std::vector<uint32_t> with_area;
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    if (triangle_area(mesh, t) > 0) with_area.push_back(uint32_t(t));
  TriangleGroups g;
  if (with_area.empty()) return g;
  // In the file's element order (ids ascending), whatever order its triangles come in.
  std::map<uint32_t, std::vector<uint32_t>> by_element;
  for (uint32_t t : with_area) by_element[mesh.element_of(t)].push_back(t);
  if (!components && by_element.size() > 1) {
    for (auto& [e, tris] : by_element) {
      g.triangles.push_back(std::move(tris));
      g.names.push_back(e < mesh.element_names.size() ? mesh.element_names[e] : "element_" + std::to_string(e));
    }
  } else {
    g.triangles = connected_components(mesh, with_area);
    for (size_t i = 0; i < g.triangles.size(); ++i) g.names.push_back("component_" + std::to_string(i));
  }
  return g;
}

}  // namespace formwerk
