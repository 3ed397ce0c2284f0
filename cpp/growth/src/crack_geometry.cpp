// Displaced crack geometry for display and export (thesis Sec. 6.5, last paragraph). See cracks.h.
#include <algorithm>
#include <cmath>
#include <queue>
#include <unordered_map>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/union_find.h"
#include "formwerk/growth/cracks.h"
#include "geometry.h"

namespace formwerk::growth {

namespace {

uint64_t edge_key(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

// Seeded smooth value noise in [0, 1] (trilinear with smoothstep over a hashed integer lattice).
double value_noise(const Vec3& p, uint64_t seed) {
  auto hash = [seed](int64_t x, int64_t y, int64_t z) {
    uint64_t h = seed * 0x9E3779B97F4A7C15ull;
    h ^= uint64_t(x) * 0xBF58476D1CE4E5B9ull;
    h = (h ^ (h >> 31)) * 0x94D049BB133111EBull;
    h ^= uint64_t(y) * 0xD6E8FEB86659FD93ull;
    h = (h ^ (h >> 29)) * 0xBF58476D1CE4E5B9ull;
    h ^= uint64_t(z) * 0x94D049BB133111EBull;
    h = (h ^ (h >> 32)) * 0xD6E8FEB86659FD93ull;
    return double(h >> 11) * (1.0 / 9007199254740992.0);
  };
  const double fx = std::floor(p[0]), fy = std::floor(p[1]), fz = std::floor(p[2]);
  const int64_t x = int64_t(fx), y = int64_t(fy), z = int64_t(fz);
  auto s = [](double t) { return t * t * (3 - 2 * t); };
  const double tx = s(p[0] - fx), ty = s(p[1] - fy), tz = s(p[2] - fz);
  double r = 0;
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx)
        r += (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty) * (dz ? tz : 1 - tz) * hash(x + dx, y + dy, z + dz);
  return r;
}

struct Work {
  std::vector<Vec3> pos;
  std::vector<std::array<float, 2>> uv;
  std::vector<float> attr;
  std::vector<std::array<uint32_t, 3>> tris;
  std::vector<uint32_t> material;
  std::unordered_map<uint64_t, uint8_t> crack;  // crack edges
  bool has_uv = false, has_attr = false;
};

// One level of red-green refinement: triangles with a vertex on a crack are split 1-to-4, their
// neighbours 1-to-2 or 1-to-3 so the mesh stays conforming.
void refine(Work& w) {
  std::vector<uint8_t> on_crack(w.pos.size(), 0);
  for (const auto& kv : w.crack) on_crack[uint32_t(kv.first >> 32)] = on_crack[uint32_t(kv.first & 0xffffffffu)] = 1;
  std::unordered_map<uint64_t, uint32_t> mid;
  auto midpoint = [&](uint32_t a, uint32_t b) {
    const uint64_t k = edge_key(a, b);
    auto it = mid.find(k);
    if (it != mid.end()) return it->second;
    const uint32_t m = uint32_t(w.pos.size());
    w.pos.push_back(lerp(w.pos[a], w.pos[b], 0.5));
    if (w.has_uv) w.uv.push_back({0.5f * (w.uv[a][0] + w.uv[b][0]), 0.5f * (w.uv[a][1] + w.uv[b][1])});
    if (w.has_attr) w.attr.push_back(0.5f * (w.attr[a] + w.attr[b]));
    mid.emplace(k, m);
    return m;
  };
  for (const auto& t : w.tris)
    if (on_crack[t[0]] || on_crack[t[1]] || on_crack[t[2]])
      for (int k = 0; k < 3; ++k) midpoint(t[size_t(k)], t[size_t((k + 1) % 3)]);
  std::vector<std::array<uint32_t, 3>> out;
  std::vector<uint32_t> out_mat;
  out.reserve(w.tris.size() * 2);
  for (size_t i = 0; i < w.tris.size(); ++i) {
    const auto& t = w.tris[i];
    int32_t m[3];
    int count = 0;
    for (int k = 0; k < 3; ++k) {
      auto it = mid.find(edge_key(t[size_t(k)], t[size_t((k + 1) % 3)]));
      m[k] = it == mid.end() ? -1 : int32_t(it->second);
      count += m[k] >= 0;
    }
    const uint32_t mat = w.material.empty() ? 0 : w.material[i];
    auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
      out.push_back({a, b, c});
      out_mat.push_back(mat);
    };
    if (count == 0) {
      emit(t[0], t[1], t[2]);
    } else if (count == 3) {
      const uint32_t ab = uint32_t(m[0]), bc = uint32_t(m[1]), ca = uint32_t(m[2]);
      emit(t[0], ab, ca);
      emit(ab, t[1], bc);
      emit(ca, bc, t[2]);
      emit(ab, bc, ca);
    } else {
      // Rotate so the first split edge is (a, b) (and, with two, the second is (b, c) if possible).
      int r = 0;
      for (; r < 3; ++r) {
        const bool first = m[r] >= 0, second = m[(r + 1) % 3] >= 0;
        if (first && (count == 1 || second)) break;
      }
      const uint32_t a = t[size_t(r)], b = t[size_t((r + 1) % 3)], c = t[size_t((r + 2) % 3)];
      const uint32_t mab = uint32_t(m[r]);
      if (count == 1) {
        emit(a, mab, c);
        emit(mab, b, c);
      } else {
        const uint32_t mbc = uint32_t(m[(r + 1) % 3]);
        emit(mab, b, mbc);
        emit(a, mab, mbc);
        emit(a, mbc, c);
      }
    }
  }
  w.tris.swap(out);
  w.material.swap(out_mat);
  // Split crack edges stay crack edges.
  std::unordered_map<uint64_t, uint8_t> cracks;
  for (const auto& kv : w.crack) {
    const uint32_t a = uint32_t(kv.first >> 32), b = uint32_t(kv.first & 0xffffffffu);
    auto it = mid.find(kv.first);
    if (it == mid.end()) {
      cracks.emplace(kv.first, 1);
    } else {
      cracks.emplace(edge_key(a, it->second), 1);
      cracks.emplace(edge_key(it->second, b), 1);
    }
  }
  w.crack.swap(cracks);
}

}  // namespace

Mesh crack_geometry(const Mesh& surface, const std::vector<std::array<uint32_t, 2>>& crack_edges,
                    const CrackGeometryOptions& o, std::vector<float>* crack_depth, const std::vector<float>* attribute,
                    std::vector<float>* attribute_out) {
  check_consistent(surface);
  if (!(o.width >= 0) || !std::isfinite(o.width)) throw Error("crack geometry: the width must be >= 0");
  if (!(o.depth >= 0) || !(o.depth <= 10)) throw Error("crack geometry: the depth must be in [0, 10] (times the width)");
  if (!(o.noise >= 0 && o.noise <= 1)) throw Error("crack geometry: the noise must be in [0, 1]");
  if (o.refine_levels < 0 || o.refine_levels > 3) throw Error("crack geometry: refine levels must be in [0, 3]");
  const size_t n = surface.vertex_count();
  for (const auto& e : crack_edges)
    if (e[0] >= n || e[1] >= n || e[0] == e[1]) throw Error("crack geometry: a crack edge's vertex index is out of range");
  Work w;
  w.has_uv = surface.uvs.size() == 2 * n && n > 0;
  w.pos.resize(n);
  for (size_t i = 0; i < n; ++i) w.pos[i] = {surface.positions[3 * i], surface.positions[3 * i + 1], surface.positions[3 * i + 2]};
  if (w.has_uv) {
    w.uv.resize(n);
    for (size_t i = 0; i < n; ++i) w.uv[i] = {surface.uvs[2 * i], surface.uvs[2 * i + 1]};
  }
  if (attribute && attribute->size() != n) throw Error("crack geometry: the attribute needs one value per vertex");
  w.has_attr = attribute && attribute_out;
  if (w.has_attr) w.attr = *attribute;
  w.tris.resize(surface.triangle_count());
  for (size_t t = 0; t < w.tris.size(); ++t)
    for (int k = 0; k < 3; ++k) w.tris[t][size_t(k)] = surface.triangles[3 * t + size_t(k)];
  if (!surface.material_ids.empty()) w.material = surface.material_ids;
  const double h = std::max(1e-12, mean_edge_length(surface));
  const double width = o.width > 0 ? o.width : 1.2 * h;
  for (const auto& e : crack_edges) w.crack.emplace(edge_key(e[0], e[1]), 1);
  if (!w.crack.empty())
    for (int l = 0; l < o.refine_levels; ++l) refine(w);
  const size_t nv = w.pos.size();

  // Smooth vertex normals of the refined mesh.
  std::vector<Vec3> normal(nv, Vec3{0, 0, 0});
  for (const auto& t : w.tris) {
    const Vec3 fn = cross(sub(w.pos[t[1]], w.pos[t[0]]), sub(w.pos[t[2]], w.pos[t[0]]));
    for (uint32_t v : t) add_to(normal[v], fn);
  }
  for (Vec3& nn : normal) {
    const double l = norm(nn);
    nn = l > 0 ? scale(nn, 1 / l) : Vec3{0, 0, 0};
  }

  // Width per crack vertex: distance along the crack to the nearest endpoint of its component.
  std::unordered_map<uint32_t, std::vector<uint32_t>> nb;
  for (const auto& kv : w.crack) {
    const uint32_t a = uint32_t(kv.first >> 32), b = uint32_t(kv.first & 0xffffffffu);
    nb[a].push_back(b);
    nb[b].push_back(a);
  }
  std::vector<double> dist(nv, 1e300);
  using QI = std::pair<double, uint32_t>;
  std::priority_queue<QI, std::vector<QI>, std::greater<QI>> pq;
  std::vector<uint32_t> crack_vertices;
  for (const auto& kv : nb) crack_vertices.push_back(kv.first);
  std::sort(crack_vertices.begin(), crack_vertices.end());
  for (uint32_t v : crack_vertices)
    if (nb[v].size() == 1) dist[v] = 0, pq.push({0, v});
  while (!pq.empty()) {
    const auto [d, v] = pq.top();
    pq.pop();
    if (d > dist[v]) continue;
    for (uint32_t u : nb[v]) {
      const double nd = d + norm(sub(w.pos[u], w.pos[v]));
      if (nd < dist[u]) dist[u] = nd, pq.push({nd, u});
    }
  }
  UnionFind uf(nv);
  for (const auto& kv : w.crack) uf.unite(uint32_t(kv.first >> 32), uint32_t(kv.first & 0xffffffffu));
  std::unordered_map<uint32_t, double> comp_max;
  for (uint32_t v : crack_vertices)
    if (dist[v] < 1e299) {
      double& m = comp_max[uf.find(v)];
      m = std::max(m, dist[v]);
    }
  std::vector<double> wv(nv, 0), dv(nv, 0);
  for (uint32_t v : crack_vertices) {
    auto it = comp_max.find(uf.find(v));
    const double dref = std::max(it == comp_max.end() ? 0.0 : it->second, 4 * h);
    const double d = dist[v] < 1e299 ? dist[v] : dref;  // a closed loop has no ends: fully open
    const double nw = 1 + o.noise * (2 * value_noise(scale(w.pos[v], 1 / (4 * h)), o.seed) - 1);
    const double nd = 1 + o.noise * (2 * value_noise(scale(w.pos[v], 1 / (3 * h)), o.seed ^ 0x5bd1e995u) - 1);
    wv[v] = width * std::sqrt(std::min(1.0, d / dref)) * nw;
    dv[v] = o.depth * wv[v] * nd;
  }

  // Crack segments in a uniform grid (cell = the widest opening).
  struct Seg {
    uint32_t a, b;
  };
  std::vector<Seg> segs;
  for (const auto& kv : w.crack) segs.push_back({uint32_t(kv.first >> 32), uint32_t(kv.first & 0xffffffffu)});
  std::sort(segs.begin(), segs.end(), [](const Seg& x, const Seg& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  const double cell = std::max(width * (1 + o.noise), 1e-12);
  auto cell_of = [cell](const Vec3& p) {
    return std::array<int64_t, 3>{int64_t(std::floor(p[0] / cell)), int64_t(std::floor(p[1] / cell)), int64_t(std::floor(p[2] / cell))};
  };
  auto cell_key = [](int64_t x, int64_t y, int64_t z) {
    return (uint64_t(x & 0x1fffff) << 42) | (uint64_t(y & 0x1fffff) << 21) | uint64_t(z & 0x1fffff);
  };
  std::unordered_map<uint64_t, std::vector<uint32_t>> grid;
  for (uint32_t i = 0; i < segs.size(); ++i) {
    const Vec3 &pa = w.pos[segs[i].a], &pb = w.pos[segs[i].b];
    const auto ca = cell_of(pa), cb = cell_of(pb);
    for (int64_t x = std::min(ca[0], cb[0]); x <= std::max(ca[0], cb[0]); ++x)
      for (int64_t y = std::min(ca[1], cb[1]); y <= std::max(ca[1], cb[1]); ++y)
        for (int64_t z = std::min(ca[2], cb[2]); z <= std::max(ca[2], cb[2]); ++z) grid[cell_key(x, y, z)].push_back(i);
  }
  std::vector<double> depth(nv, 0);
  if (!segs.empty())
    for (uint32_t v = 0; v < nv; ++v) {
      const Vec3& p = w.pos[v];
      const auto c = cell_of(p);
      double best = 0;
      for (int64_t dx = -1; dx <= 1; ++dx)
        for (int64_t dy = -1; dy <= 1; ++dy)
          for (int64_t dz = -1; dz <= 1; ++dz) {
            auto it = grid.find(cell_key(c[0] + dx, c[1] + dy, c[2] + dz));
            if (it == grid.end()) continue;
            for (uint32_t si : it->second) {
              const Seg& s = segs[si];
              const Vec3 ab = sub(w.pos[s.b], w.pos[s.a]);
              const double l2 = dot(ab, ab);
              const double t = l2 > 0 ? std::clamp(dot(sub(p, w.pos[s.a]), ab) / l2, 0.0, 1.0) : 0;
              const double d = norm(sub(p, add(w.pos[s.a], scale(ab, t))));
              const double ww = (1 - t) * wv[s.a] + t * wv[s.b];
              if (!(ww > 0) || d >= 0.5 * ww) continue;
              // Only the sheet the crack lies on (not the far side of a thin part).
              const Vec3 sn = add(normal[s.a], normal[s.b]);
              if (dot(sn, normal[v]) < 0.5 * norm(sn)) continue;
              const double dd = ((1 - t) * dv[s.a] + t * dv[s.b]) * (1 - d / (0.5 * ww));
              best = std::max(best, dd);
            }
          }
      depth[v] = best;
    }

  // No deeper than half the local radius of curvature (the largest dihedral angle per edge length at
  // the vertex), so the displaced surface stays regular on sharp features.
  {
    std::unordered_map<uint64_t, std::pair<uint32_t, uint32_t>> edge_faces;
    edge_faces.reserve(w.tris.size() * 2);
    for (uint32_t t = 0; t < w.tris.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        auto [it, fresh] = edge_faces.emplace(edge_key(w.tris[t][size_t(k)], w.tris[t][size_t((k + 1) % 3)]), std::make_pair(t, UINT32_MAX));
        if (!fresh) it->second.second = t;
      }
    std::vector<double> kappa(nv, 0);
    for (const auto& kv : edge_faces) {
      if (kv.second.second == UINT32_MAX) continue;
      const auto& t1 = w.tris[kv.second.first];
      const auto& t2 = w.tris[kv.second.second];
      const Vec3 n1 = cross(sub(w.pos[t1[1]], w.pos[t1[0]]), sub(w.pos[t1[2]], w.pos[t1[0]]));
      const Vec3 n2 = cross(sub(w.pos[t2[1]], w.pos[t2[0]]), sub(w.pos[t2[2]], w.pos[t2[0]]));
      const double l1 = norm(n1), l2 = norm(n2);
      if (!(l1 > 0 && l2 > 0)) continue;
      const double beta = std::acos(std::clamp(dot(n1, n2) / (l1 * l2), -1.0, 1.0));
      const uint32_t a = uint32_t(kv.first >> 32), b = uint32_t(kv.first & 0xffffffffu);
      const double le = norm(sub(w.pos[a], w.pos[b]));
      if (!(le > 0)) continue;
      kappa[a] = std::max(kappa[a], beta / le);
      kappa[b] = std::max(kappa[b], beta / le);
    }
    for (uint32_t v = 0; v < nv; ++v)
      if (kappa[v] > 0) depth[v] = std::min(depth[v], 0.5 / kappa[v]);
  }
  // Keep every triangle facing as before: where the displacement tilts one by more than about 70 degrees
  // (two cracks a triangle apart, whose profiles meet in a sharp ridge), its corners' depths shrink.
  std::vector<Vec3> moved(nv);
  for (int round = 0; round < 12; ++round) {
    for (uint32_t v = 0; v < nv; ++v) moved[v] = sub(w.pos[v], scale(normal[v], depth[v]));
    bool any = false;
    for (const auto& t : w.tris) {
      if (depth[t[0]] == 0 && depth[t[1]] == 0 && depth[t[2]] == 0) continue;
      const Vec3 n0 = cross(sub(w.pos[t[1]], w.pos[t[0]]), sub(w.pos[t[2]], w.pos[t[0]]));
      const Vec3 n1 = cross(sub(moved[t[1]], moved[t[0]]), sub(moved[t[2]], moved[t[0]]));
      if (dot(n0, n1) > 0.34 * norm(n0) * norm(n1)) continue;
      for (uint32_t v : t) depth[v] *= 0.6;
      any = true;
    }
    if (!any) break;
    if (round == 11)
      for (const auto& t : w.tris) {  // give up on what is left: flat there
        const Vec3 n0 = cross(sub(w.pos[t[1]], w.pos[t[0]]), sub(w.pos[t[2]], w.pos[t[0]]));
        const Vec3 n1 = cross(sub(moved[t[1]], moved[t[0]]), sub(moved[t[2]], moved[t[0]]));
        if (dot(n0, n1) <= 0.34 * norm(n0) * norm(n1))
          for (uint32_t v : t) depth[v] = 0;
      }
  }
  Mesh out;
  out.positions.resize(nv * 3);
  auto place = [&]() {
    for (uint32_t v = 0; v < nv; ++v) {
      const Vec3 p = sub(w.pos[v], scale(normal[v], depth[v]));
      for (int k = 0; k < 3; ++k) out.positions[3 * v + uint32_t(k)] = float(p[size_t(k)]);
    }
  };
  place();
  out.triangles.reserve(w.tris.size() * 3);
  for (const auto& t : w.tris) out.triangles.insert(out.triangles.end(), t.begin(), t.end());
  // Where the displaced surface still meets itself (a crack close to another sheet), the crack is made
  // shallower there, then flat; a surface that intersected itself before keeps those intersections.
  if (o.check_intersections && !segs.empty()) {
    // Only the triangles near displaced vertices can meet something new: those with a vertex within
    // three rings of one (a displacement is at most about an edge length).
    std::vector<uint8_t> near(nv, 0);
    for (uint32_t v = 0; v < nv; ++v) near[v] = depth[v] > 0;
    for (int ring = 0; ring < 3; ++ring) {
      std::vector<uint8_t> next = near;
      for (const auto& t : w.tris)
        if (near[t[0]] || near[t[1]] || near[t[2]]) next[t[0]] = next[t[1]] = next[t[2]] = 1;
      near.swap(next);
    }
    std::vector<uint32_t> faces;
    for (uint32_t f = 0; f < w.tris.size(); ++f)
      if (near[w.tris[f][0]] || near[w.tris[f][1]] || near[w.tris[f][2]]) faces.push_back(f);
    Mesh flat = out;  // the refined surface before displacement
    for (uint32_t v = 0; v < nv; ++v)
      for (int k = 0; k < 3; ++k) flat.positions[3 * v + uint32_t(k)] = float(w.pos[v][size_t(k)]);
    size_t before = SIZE_MAX;  // intersections the surface had before displacement (found only if needed)
    for (int round = 0; round < 6; ++round) {
      const auto pairs = self_intersecting_pairs(out, &faces);
      if (pairs.empty()) break;
      if (before == SIZE_MAX) before = self_intersecting_pairs(flat, &faces).size();
      if (pairs.size() <= before) break;
      for (const auto& pr : pairs)
        for (uint32_t f : {pr.first, pr.second})
          for (uint32_t v : w.tris[f]) depth[v] = round < 5 ? 0.5 * depth[v] : 0;
      place();
    }
  }
  if (w.has_uv) {
    out.uvs.resize(nv * 2);
    for (uint32_t v = 0; v < nv; ++v) out.uvs[2 * v] = w.uv[v][0], out.uvs[2 * v + 1] = w.uv[v][1];
  }
  if (!surface.material_ids.empty()) out.material_ids = w.material;
  out.materials = surface.materials;
  out.textures = surface.textures;
  out.normals = compute_vertex_normals(out);
  if (crack_depth) {
    crack_depth->assign(nv, 0.f);
    for (uint32_t v = 0; v < nv; ++v) (*crack_depth)[v] = float(depth[v]);
  }
  if (w.has_attr) *attribute_out = std::move(w.attr);
  return out;
}

}  // namespace formwerk::growth
