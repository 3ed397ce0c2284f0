// The deformable simplicial complex: construction, queries and the invariant checker. The local
// operations and the motion live in operations.cpp.
#include "formwerk/growth/complex.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <unordered_map>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/tetrahedralize.h"
#include "geometry.h"

namespace formwerk::growth {

namespace {

// The 1st, 5th and 50th percentile of the values (zeros when there are none); reorders them.
std::array<double, 3> percentiles(std::vector<float>& v) {
  std::array<double, 3> out{0, 0, 0};
  if (v.empty()) return out;
  const double at[3] = {0.01, 0.05, 0.5};
  for (int k = 0; k < 3; ++k) {
    const auto nth = v.begin() + std::ptrdiff_t(at[k] * double(v.size() - 1));
    std::nth_element(v.begin(), nth, v.end());
    out[size_t(k)] = *nth;
  }
  return out;
}
// A model much coarser than the target edge length is refined (1-to-4 midpoint subdivision, which
// keeps its shape exactly and interpolates its UVs) until no edge is longer than max_edge.
Mesh subdivided(const Mesh& in, double max_edge) {
  Mesh m;
  m.positions = in.positions;
  m.triangles = in.triangles;
  if (in.uvs.size() == 2 * in.vertex_count()) m.uvs = in.uvs;
  const std::vector<uint32_t> w = exact_weld_map(m);
  for (uint32_t& v : m.triangles) v = w[v];
  for (int level = 0; level < 8; ++level) {
    double longest = 0;
    for (size_t t = 0; t < m.triangle_count(); ++t)
      for (int i = 0; i < 3; ++i) {
        auto a = m.vertex(m.triangles[3 * t + size_t(i)]), b = m.vertex(m.triangles[3 * t + size_t((i + 1) % 3)]);
        longest = std::max(longest, std::sqrt(double(a[0] - b[0]) * (a[0] - b[0]) + double(a[1] - b[1]) * (a[1] - b[1]) +
                                              double(a[2] - b[2]) * (a[2] - b[2])));
      }
    if (longest <= max_edge || m.triangle_count() * 4 > 400000) break;
    std::unordered_map<uint64_t, uint32_t> mid;
    std::vector<uint32_t> tris;
    tris.reserve(m.triangles.size() * 4);
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const uint32_t id = uint32_t(m.vertex_count());
      for (int k = 0; k < 3; ++k) m.positions.push_back(0.5f * (m.positions[3 * a + size_t(k)] + m.positions[3 * b + size_t(k)]));
      if (!m.uvs.empty())
        for (int k = 0; k < 2; ++k) m.uvs.push_back(0.5f * (m.uvs[2 * a + size_t(k)] + m.uvs[2 * b + size_t(k)]));
      mid.emplace(key, id);
      return id;
    };
    for (size_t t = 0; t < m.triangle_count(); ++t) {
      const uint32_t a = m.triangles[3 * t], b = m.triangles[3 * t + 1], c = m.triangles[3 * t + 2];
      const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      tris.insert(tris.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
    }
    m.triangles.swap(tris);
  }
  return m;
}
// CAD exports are often slivers (a part's long faces as fans of 1-degree triangles). TetGen's
// boundary recovery on such a surface is slow and can crash: true when more than 5% of the
// triangles are thinner than a tenth of their longest edge.
bool poorly_shaped(const Mesh& m) {
  size_t thin = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const auto a = m.vertex(m.triangles[3 * t]), b = m.vertex(m.triangles[3 * t + 1]), c = m.vertex(m.triangles[3 * t + 2]);
    auto sq = [](const std::array<float, 3>& p, const std::array<float, 3>& q) {
      return double(p[0] - q[0]) * (p[0] - q[0]) + double(p[1] - q[1]) * (p[1] - q[1]) + double(p[2] - q[2]) * (p[2] - q[2]);
    };
    const double longest = std::max({sq(a, b), sq(b, c), sq(c, a)});
    const double area = triangle_area(m, t);
    if (longest > 20 * area) ++thin;
  }
  return thin * 20 > m.triangle_count();
}
}  // namespace

DeformableComplex::DeformableComplex(const Mesh& model, const std::vector<Mesh>& obstacles, const ComplexOptions& o)
    : options_(o) {
  if (!(o.min_quality > 0 && o.min_quality < 0.5)) throw Error("minimum tet quality must be in (0, 0.5)");
  if (!(o.sliver_quality >= o.min_quality && o.sliver_quality < 1)) throw Error("sliver quality must be in [minimum quality, 1)");
  if (!(o.contact_gap > 0 && o.contact_gap < 1)) throw Error("contact gap must be in (0, 1) edge lengths");
  if (!(o.ahead_split == 0 || (o.ahead_split >= 1 && o.ahead_split <= 100)))
    throw Error("the split length ahead of the front must be 0 (off) or in [1, 100] interface split lengths");
  std::vector<DomainSurface> surfaces;
  check_consistent(model);
  const double target = o.edge_length > 0 ? o.edge_length : mean_edge_length(model);
  // A model much coarser than the target length (a 12-triangle box) is refined first (exactly). A
  // closed model of slivers without UVs (a CAD part) is remeshed isotropically at the target length
  // instead, its sharp edges and corners kept, as obstacles are.
  // Thin features may need a finer length than the mean edge for the remeshed surface to stay
  // free of self-intersections; if none works the model is subdivided as usual.
  Mesh refined;
  if (model.uvs.empty() && validate(model).closed && poorly_shaped(model)) {
    for (double f : {1.0, 0.5, 0.25}) {
      RemeshOptions ro;
      ro.edge_length = f * target;
      Mesh m = isotropic_remeshed(model, ro);
      if (!self_intersects(m)) {
        refined = std::move(m);
        break;
      }
    }
  }
  if (refined.triangles.empty()) refined = subdivided(model, 3 * target);
  const Mesh& wood = refined.triangle_count() > 0 && refined.triangle_count() != model.triangle_count() ? refined : model;
  surfaces.push_back({wood, kWood});
  for (const Mesh& m : obstacles) check_consistent(m);
  DomainOptions dopt;
  dopt.padding = o.padding;
  dopt.edge_length = o.edge_length;
  // Obstacles are remeshed isotropically at 1.5 edge lengths (their sharp edges and corners kept),
  // so that the air next to them is meshed finely enough for the front to approach them through
  // flips. (Uniform subdivision made needles of a post's long faces, and TetGen four times the tets.)
  // TetGen's boundary recovery fails on some configurations (a sign plate beside a trunk at exactly
  // 1.5): then the obstacles are remeshed at the next length and TetGen runs again.
  TetDomain dom;
  const double obstacle_lengths[] = {1.5, 1.25, 1.75, 1.0};
  for (size_t attempt = 0;; ++attempt) {
    surfaces.resize(1);
    for (const Mesh& m : obstacles) {
      RemeshOptions ro;
      ro.edge_length = obstacle_lengths[attempt] * target;
      try {
        surfaces.push_back({isotropic_remeshed(m, ro), kObstacle});
      } catch (const Error& e) {
        throw Error("obstacle " + std::to_string(surfaces.size()) + ": " + e.what());
      }
    }
    try {
      dom = tetrahedralize_domain(surfaces, dopt);
      break;
    } catch (const TetGenInternalError&) {
      if (obstacles.empty() || attempt + 1 == std::size(obstacle_lengths)) throw;
    }
  }
  edge_length_ = dom.edge_length;

  const size_t nv = dom.tets.point_count(), nt = dom.tets.tet_count();
  pos_.resize(nv);
  for (size_t i = 0; i < nv; ++i) pos_[i] = {dom.tets.points[3 * i], dom.tets.points[3 * i + 1], dom.tets.points[3 * i + 2]};
  checked_at_.assign(nv, Vec3{1e300, 1e300, 1e300});  // every vertex is checked the first time
  slack_.assign(nv, 0.f);
  stuck_.assign(nv, 0);
  vtet_.assign(nv, -1);
  flags_.assign(nv, 0);
  vmark_.assign(nv, 0);
  wmark_.assign(nv, 0);
  topo_.assign(nv, 0);
  // Tets in Morton order of their centroids, so that a star's tets lie close together in memory.
  std::vector<std::pair<uint64_t, uint32_t>> order(nt);
  {
    const double ext = std::max({dom.box_max[0] - dom.box_min[0], dom.box_max[1] - dom.box_min[1], dom.box_max[2] - dom.box_min[2]});
    auto spread = [](uint64_t x) {
      x &= 0x1fffff;
      x = (x | x << 32) & 0x1f00000000ffffull;
      x = (x | x << 16) & 0x1f0000ff0000ffull;
      x = (x | x << 8) & 0x100f00f00f00f00full;
      x = (x | x << 4) & 0x10c30c30c30c30c3ull;
      x = (x | x << 2) & 0x1249249249249249ull;
      return x;
    };
    for (size_t t = 0; t < nt; ++t) {
      uint64_t code = 0;
      for (int k = 0; k < 3; ++k) {
        double c = 0;
        for (int i = 0; i < 4; ++i) c += dom.tets.points[3 * dom.tets.tets[4 * t + size_t(i)] + size_t(k)];
        const double u = std::clamp((c / 4 - dom.box_min[size_t(k)]) / ext, 0.0, 1.0);
        code |= spread(uint64_t(u * 2097151.0)) << k;
      }
      order[t] = {code, uint32_t(t)};
    }
    std::sort(order.begin(), order.end());
  }
  tets_.resize(nt);
  for (size_t t = 0; t < nt; ++t) {
    Tet& T = tets_[t];
    const size_t src = order[t].second;
    for (int i = 0; i < 4; ++i) {
      T.v[i] = int32_t(dom.tets.tets[4 * src + size_t(i)]);
      T.n[i] = -1;
      vtet_[size_t(T.v[i])] = int32_t(t);
    }
    T.label = dom.labels[src];
    T.q = exact_quality(pos_[size_t(T.v[0])], pos_[size_t(T.v[1])], pos_[size_t(T.v[2])], pos_[size_t(T.v[3])]);
    T.dead = 0;
    T.mark = 0;
    T.tried = 0;
  }
  tet_count_ = nt;
  // Adjacency by face matching.
  std::unordered_map<uint64_t, uint64_t> open;  // hashed sorted face -> 4 * tet + face (collisions checked)
  open.reserve(nt * 2);
  std::vector<std::pair<uint64_t, uint64_t>> faces;
  faces.reserve(4 * nt);
  for (size_t t = 0; t < nt; ++t)
    for (int f = 0; f < 4; ++f) {
      std::array<int32_t, 3> k = sorted_face(tets_[t], f);
      uint64_t key = (uint64_t(uint32_t(k[0])) * 0x9E3779B97F4A7C15ull) ^ (uint64_t(uint32_t(k[1])) << 21) ^ (uint64_t(uint32_t(k[2])) << 42) ^
                     (uint64_t(uint32_t(k[2])) >> 22);
      faces.emplace_back(key, 4 * uint64_t(t) + uint64_t(f));
    }
  std::sort(faces.begin(), faces.end());
  for (size_t i = 0; i < faces.size();) {
    size_t j = i;
    while (j < faces.size() && faces[j].first == faces[i].first) ++j;
    // Within one hash bucket, pair faces with equal vertex sets.
    for (size_t a = i; a < j; ++a) {
      uint64_t fa = faces[a].second;
      Tet& A = tets_[fa / 4];
      if (A.n[fa % 4] >= 0) continue;
      std::array<int32_t, 3> ka = sorted_face(A, int(fa % 4));
      for (size_t b = a + 1; b < j; ++b) {
        uint64_t fb = faces[b].second;
        Tet& B = tets_[fb / 4];
        if (B.n[fb % 4] >= 0) continue;
        if (sorted_face(B, int(fb % 4)) == ka) {
          A.n[fa % 4] = int32_t(fb / 4);
          B.n[fb % 4] = int32_t(fa / 4);
          break;
        }
      }
    }
    i = j;
  }
  for (size_t t = 0; t < nt; ++t) {
    const Tet& T = tets_[t];
    if (T.label != kWood) continue;
    for (int f = 0; f < 4; ++f) {
      if (T.n[f] < 0) throw Error("the model touches the domain's box (internal error)");
      if (tets_[size_t(T.n[f])].label == kObstacle)
        throw Error("an obstacle is inside the model or encloses it; obstacles must lie outside the model");
    }
  }
  iface_.resize(nt);
  for (size_t t = 0; t < nt; ++t) iface_[t] = iface_bits(t);
  // Vertex flags.
  for (size_t t = 0; t < nt; ++t) {
    const Tet& T = tets_[t];
    for (int f = 0; f < 4; ++f) {
      const int32_t m = T.n[f];
      const uint8_t other = m < 0 ? 255 : tets_[size_t(m)].label;
      uint8_t flag = 0;
      if (m < 0) flag = kHullFlag;
      else if (T.label == kWood && other == kAir) flag = kInterfaceFlag;
      else if ((T.label == kObstacle) != (other == kObstacle)) flag = kObstacleFlag;
      if (!flag) continue;
      for (int i = 0; i < 3; ++i) flags_[size_t(T.v[kFace[f][i]])] |= flag;
    }
    if (T.label == kObstacle)
      for (int i = 0; i < 4; ++i) flags_[size_t(T.v[i])] |= kObstacleFlag;
  }
  for (size_t v = 0; v < nv; ++v) {
    if (vtet_[v] < 0) flags_[v] |= kDeadFlag;  // an input point TetGen did not use (cannot happen with -Y)
    if ((flags_[v] & kInterfaceFlag) && !(flags_[v] & kDeadFlag)) interface_list_.push_back(uint32_t(v));
  }
  // UVs of the model carried to its welded vertices (a vertex on a UV seam keeps the first corner's).
  if (wood.uvs.size() == 2 * wood.vertex_count() && !wood.uvs.empty() && !dom.vertex_map.empty()) {
    uv_.assign(2 * nv, 0.f);
    const std::vector<uint32_t>& map = dom.vertex_map[0];
    std::vector<bool> set(nv, false);
    for (size_t t = 0; t < wood.triangle_count(); ++t)
      for (int i = 0; i < 3; ++i) {
        uint32_t src = wood.triangles[3 * t + size_t(i)], dst = map[src];
        if (dst == UINT32_MAX || set[dst]) continue;
        set[dst] = true;
        uv_[2 * dst] = wood.uvs[2 * src];
        uv_[2 * dst + 1] = wood.uvs[2 * src + 1];
      }
  }
}

void DeformableComplex::set_edge_length(double length) {
  if (!(length > 0) || !std::isfinite(length)) throw Error("edge length must be a positive number");
  edge_length_ = length;
}

void DeformableComplex::freeze(uint32_t v) {
  if (v >= flags_.size() || !alive(v)) return;
  if (flags_[v] & kFrozenFlag) return;
  flags_[v] |= kFrozenFlag;
  events_.push_back({ComplexEvent::kFreeze, v, v, v, 0.f});
}

std::vector<ComplexEvent> DeformableComplex::take_events() {
  std::vector<ComplexEvent> out;
  out.swap(events_);
  return out;
}

uint8_t DeformableComplex::iface_bits(size_t t) const {
  const Tet& T = tets_[t];
  if (T.dead || T.label != kWood) return 0;
  uint8_t bits = 0;
  for (int f = 0; f < 4; ++f)
    if (T.n[f] >= 0 && tets_[size_t(T.n[f])].label == kAir) bits |= uint8_t(1 << f);
  return bits;
}

void DeformableComplex::interface_geometry(InterfaceGeometry& g, bool laplacian, bool uv_jacobian) const {
  const size_t n = pos_.size();
  uv_jacobian &= !uv_.empty();
  g.normals.assign(n, Vec3{0, 0, 0});
  if (laplacian) g.laplacian.assign(n, Vec3{0, 0, 0});
  else g.laplacian.clear();
  if (uv_jacobian) g.uv_jacobian.assign(n, {0, 0, 0, 0, 0, 0});
  else g.uv_jacobian.clear();
  if (laplacian || uv_jacobian) face_weight_.assign(2 * n, 0);
  for (size_t t = 0; t < tets_.size(); ++t) {
    const uint8_t bits = iface_[t];
    if (!bits) continue;
    const Tet& T = tets_[t];
    for (int f = 0; f < 4; ++f) {
      if (!(bits & (1 << f))) continue;
      const int32_t abc[3] = {T.v[kFace[f][0]], T.v[kFace[f][1]], T.v[kFace[f][2]]};
      const Vec3 &pa = pos_[size_t(abc[0])], &pb = pos_[size_t(abc[1])], &pc = pos_[size_t(abc[2])];
      const Vec3 e1 = sub(pb, pa), e2 = sub(pc, pa);
      const Vec3 nf = cross(e1, e2);
      for (int32_t v : abc) add_to(g.normals[size_t(v)], nf);
      if (laplacian) {
        add_to(g.laplacian[size_t(abc[0])], sub(scale(add(pb, pc), 0.5), pa));
        add_to(g.laplacian[size_t(abc[1])], sub(scale(add(pc, pa), 0.5), pb));
        add_to(g.laplacian[size_t(abc[2])], sub(scale(add(pa, pb), 0.5), pc));
        for (int32_t v : abc) face_weight_[2 * size_t(v)] += 1;
      }
      if (uv_jacobian) {
        // J = [du1 du2] G^-1 [e1 e2]^T (G the Gram matrix of the edges), weighted by the area.
        const double g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2), det = g11 * g22 - g12 * g12;
        if (!(det > 0)) continue;
        const float* ua = &uv_[2 * size_t(abc[0])];
        const float* ub = &uv_[2 * size_t(abc[1])];
        const float* uc = &uv_[2 * size_t(abc[2])];
        const double w = std::sqrt(det);
        std::array<double, 6> J;
        for (int r = 0; r < 2; ++r) {
          const double du1 = double(ub[r]) - ua[r], du2 = double(uc[r]) - ua[r];
          const double c1 = (g22 * du1 - g12 * du2) / det, c2 = (g11 * du2 - g12 * du1) / det;
          for (int k = 0; k < 3; ++k) J[size_t(3 * r + k)] = w * (c1 * e1[size_t(k)] + c2 * e2[size_t(k)]);
        }
        for (int32_t v : abc) {
          std::array<double, 6>& acc = g.uv_jacobian[size_t(v)];
          for (size_t k = 0; k < 6; ++k) acc[k] += J[k];
          face_weight_[2 * size_t(v) + 1] += w;
        }
      }
    }
  }
  for (uint32_t v : interface_list_) {
    Vec3& nv = g.normals[v];
    const double l = norm(nv);
    if (l > 0) nv = scale(nv, 1.0 / l);
    if (laplacian && face_weight_[2 * v] > 0) g.laplacian[v] = scale(g.laplacian[v], 1.0 / face_weight_[2 * v]);
    if (uv_jacobian && face_weight_[2 * v + 1] > 0)
      for (double& x : g.uv_jacobian[v]) x /= face_weight_[2 * v + 1];
  }
}

void DeformableComplex::interface_normals(std::vector<Vec3>& out) const {
  InterfaceGeometry g;
  interface_geometry(g, false, false);
  out.swap(g.normals);
}

Mesh DeformableComplex::interface_mesh(std::vector<uint32_t>* vertex_ids) const {
  Mesh m;
  std::vector<uint32_t> local(pos_.size(), UINT32_MAX);
  if (vertex_ids) vertex_ids->clear();
  const bool has_uv = !uv_.empty();
  for (const Tet& T : tets_) {
    if (T.dead || T.label != kWood) continue;
    for (int f = 0; f < 4; ++f) {
      if (T.n[f] < 0 || tets_[size_t(T.n[f])].label != kAir) continue;
      for (int i = 0; i < 3; ++i) {
        const uint32_t v = uint32_t(T.v[kFace[f][i]]);
        if (local[v] == UINT32_MAX) {
          local[v] = uint32_t(m.vertex_count());
          for (int k = 0; k < 3; ++k) m.positions.push_back(float(pos_[v][size_t(k)]));
          if (has_uv) m.uvs.insert(m.uvs.end(), {uv_[2 * v], uv_[2 * v + 1]});
          if (vertex_ids) vertex_ids->push_back(v);
        }
        m.triangles.push_back(local[v]);
      }
    }
  }
  return m;
}

Mesh DeformableComplex::obstacle_mesh() const {
  Mesh m;
  std::vector<uint32_t> local(pos_.size(), UINT32_MAX);
  for (const Tet& T : tets_) {
    if (T.dead || T.label != kObstacle) continue;
    for (int f = 0; f < 4; ++f) {
      if (T.n[f] < 0 || tets_[size_t(T.n[f])].label == kObstacle) continue;
      for (int i = 0; i < 3; ++i) {
        const uint32_t v = uint32_t(T.v[kFace[f][i]]);
        if (local[v] == UINT32_MAX) {
          local[v] = uint32_t(m.vertex_count());
          for (int k = 0; k < 3; ++k) m.positions.push_back(float(pos_[v][size_t(k)]));
        }
        m.triangles.push_back(local[v]);
      }
    }
  }
  return m;
}

double DeformableComplex::wood_volume() const {
  double v6 = 0;
  for (const Tet& T : tets_)
    if (!T.dead && T.label == kWood) v6 += det6(pos_[size_t(T.v[0])], pos_[size_t(T.v[1])], pos_[size_t(T.v[2])], pos_[size_t(T.v[3])]);
  return v6 / 6.0;
}

InvariantReport DeformableComplex::check() const {
  InvariantReport r;
  auto fail = [&](const std::string& msg) {
    if (r.ok) r.message = msg;
    r.ok = false;
  };
  std::vector<std::array<int32_t, 4>> keys;
  keys.reserve(tet_count_);
  for (size_t t = 0; t < tets_.size(); ++t) {
    const Tet& T = tets_[t];
    if (T.dead) continue;
    if (orient(pos_[size_t(T.v[0])], pos_[size_t(T.v[1])], pos_[size_t(T.v[2])], pos_[size_t(T.v[3])]) <= 0) {
      ++r.inverted_tets;
      fail("tet " + std::to_string(t) + " is not positively oriented");
    }
    if (T.q != exact_quality(pos_[size_t(T.v[0])], pos_[size_t(T.v[1])], pos_[size_t(T.v[2])], pos_[size_t(T.v[3])])) {
      ++r.stale_qualities;
      fail("tet " + std::to_string(t) + " has a stale cached quality");
    }
    if (t >= iface_.size() || iface_[t] != iface_bits(t)) {
      ++r.stale_qualities;
      fail("tet " + std::to_string(t) + " has stale interface-face bits");
    }
    for (int f = 0; f < 4; ++f) {
      const int32_t m = T.n[f];
      if (m < 0) continue;
      bool back = false;
      if (size_t(m) < tets_.size() && !tets_[size_t(m)].dead)
        for (int g = 0; g < 4; ++g)
          if (tets_[size_t(m)].n[g] == int32_t(t) && sorted_face(tets_[size_t(m)], g) == sorted_face(T, f)) back = true;
      if (!back) {
        ++r.asymmetric_links;
        fail("tet " + std::to_string(t) + " face " + std::to_string(f) + " has an asymmetric neighbour link");
      }
    }
    std::array<int32_t, 4> k{T.v[0], T.v[1], T.v[2], T.v[3]};
    std::sort(k.begin(), k.end());
    if (k[0] == k[1] || k[1] == k[2] || k[2] == k[3]) fail("tet " + std::to_string(t) + " repeats a vertex");
    keys.push_back(k);
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i)
    if (keys[i] == keys[i - 1]) {
      ++r.duplicate_tets;
      fail("duplicate tets");
    }
  for (size_t v = 0; v < pos_.size(); ++v) {
    if (flags_[v] & kDeadFlag) continue;
    const int32_t t = vtet_[v];
    bool ok = t >= 0 && size_t(t) < tets_.size() && !tets_[size_t(t)].dead;
    if (ok) {
      const Tet& T = tets_[size_t(t)];
      ok = T.v[0] == int32_t(v) || T.v[1] == int32_t(v) || T.v[2] == int32_t(v) || T.v[3] == int32_t(v);
    }
    if (!ok) {
      ++r.bad_vertex_links;
      fail("vertex " + std::to_string(v) + " does not point at a tet containing it");
    }
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(pos_[v][size_t(k)])) fail("vertex " + std::to_string(v) + " has a non-finite position");
  }
  // Interface: closed and manifold; flags agree.
  std::unordered_map<uint64_t, int> edges;  // directed edge -> count
  std::vector<uint32_t> face_count(pos_.size(), 0);
  std::vector<std::array<int32_t, 3>> faces;
  for (const Tet& T : tets_) {
    if (T.dead) continue;
    for (int f = 0; f < 4; ++f) {
      const int32_t m = T.n[f];
      if (T.label == kWood && (m < 0 || tets_[size_t(m)].label != kAir)) {
        if (m < 0 || tets_[size_t(m)].label != kWood) fail("a wood tet touches the box or an obstacle");
        continue;
      }
      if (T.label != kWood) continue;
      std::array<int32_t, 3> fv{T.v[kFace[f][0]], T.v[kFace[f][1]], T.v[kFace[f][2]]};
      faces.push_back(fv);
      for (int i = 0; i < 3; ++i) {
        const uint32_t a = uint32_t(fv[size_t(i)]), b = uint32_t(fv[size_t((i + 1) % 3)]);
        ++edges[(uint64_t(a) << 32) | b];
        ++face_count[a];
        if (!(flags_[a] & kInterfaceFlag)) fail("vertex " + std::to_string(a) + " is on the interface but not flagged");
      }
    }
  }
  for (const auto& [key, count] : edges) {
    const uint64_t rev = ((key & 0xffffffffull) << 32) | (key >> 32);
    auto it = edges.find(rev);
    if (count != 1 || it == edges.end() || it->second != 1) {
      ++r.open_interface_edges;
      fail("interface edge " + std::to_string(key >> 32) + "-" + std::to_string(key & 0xffffffffull) + " is not shared by exactly two faces");
    }
  }
  // Fans: each interface vertex's faces form one cycle.
  std::unordered_map<uint64_t, int32_t> next;  // (v, x) -> y for face (v, x, y)
  next.reserve(faces.size() * 3);
  for (const auto& f : faces)
    for (int i = 0; i < 3; ++i)
      next[(uint64_t(uint32_t(f[size_t(i)])) << 32) | uint32_t(f[size_t((i + 1) % 3)])] = f[size_t((i + 2) % 3)];
  std::vector<bool> seen(pos_.size(), false);
  for (const auto& f : faces)
    for (int i = 0; i < 3; ++i) {
      const uint32_t v = uint32_t(f[size_t(i)]);
      if (seen[v]) continue;
      seen[v] = true;
      int32_t x0 = f[size_t((i + 1) % 3)], x = x0;
      uint32_t steps = 0;
      do {
        auto it = next.find((uint64_t(v) << 32) | uint32_t(x));
        if (it == next.end()) break;
        x = it->second;
        ++steps;
      } while (x != x0 && steps <= face_count[v]);
      if (steps != face_count[v]) {
        ++r.non_manifold_interface_vertices;
        fail("interface vertex " + std::to_string(v) + " is not manifold");
      }
    }
  for (size_t v = 0; v < pos_.size(); ++v)
    if ((flags_[v] & kInterfaceFlag) && !(flags_[v] & kDeadFlag) && face_count[v] == 0)
      fail("vertex " + std::to_string(v) + " is flagged interface but has no interface face");
  return r;
}

ComplexStats DeformableComplex::stats() const {
  ComplexStats s;
  s.tets = tet_count_;
  s.min_tet_quality = 1;
  double v6 = 0;
  std::vector<int32_t> parent(pos_.size(), -1);
  auto find = [&](int32_t x) {
    while (parent[size_t(x)] >= 0 && parent[size_t(x)] != x) {
      int32_t p = parent[size_t(x)];
      if (parent[size_t(p)] >= 0) parent[size_t(x)] = parent[size_t(p)];
      x = p;
    }
    return x;
  };
  double min_angle = 180;
  std::vector<float> qualities, angles;
  qualities.reserve(tet_count_);
  std::vector<uint32_t> incident(pos_.size(), 0);
  std::vector<uint8_t> in_wood(pos_.size(), 0);
  const double near_floor = 1.1 * options_.min_quality;
  for (const Tet& T : tets_) {
    if (T.dead) continue;
    for (int k = 0; k < 4; ++k) {
      ++incident[size_t(T.v[k])];
      if (T.label == kWood) in_wood[size_t(T.v[k])] = 1;
    }
    const Vec3 &a = pos_[size_t(T.v[0])], &b = pos_[size_t(T.v[1])], &c = pos_[size_t(T.v[2])], &d = pos_[size_t(T.v[3])];
    if (T.label != kObstacle) {
      const double q = quality(a, b, c, d);
      s.min_tet_quality = std::min(s.min_tet_quality, q);
      qualities.push_back(float(q));
      if (q < near_floor) ++s.tets_near_floor;
    }
    if (orient(a, b, c, d) <= 0) ++s.inverted_tets;
    if (T.label != kWood) continue;
    v6 += det6(a, b, c, d);
    for (int f = 0; f < 4; ++f) {
      if (T.n[f] < 0 || tets_[size_t(T.n[f])].label != kAir) continue;
      ++s.interface_triangles;
      int32_t fv[3] = {T.v[kFace[f][0]], T.v[kFace[f][1]], T.v[kFace[f][2]]};
      double smallest = 180;
      for (int i = 0; i < 3; ++i) {
        if (parent[size_t(fv[i])] < 0) parent[size_t(fv[i])] = fv[i];
        smallest = std::min(smallest, angle_deg(pos_[size_t(fv[i])], pos_[size_t(fv[(i + 1) % 3])], pos_[size_t(fv[(i + 2) % 3])]));
      }
      min_angle = std::min(min_angle, smallest);
      angles.push_back(float(smallest));
      int32_t r0 = find(fv[0]);
      for (int i = 1; i < 3; ++i) {
        int32_t ri = find(fv[i]);
        if (ri != r0) parent[size_t(ri)] = r0;
      }
    }
  }
  for (size_t v = 0; v < pos_.size(); ++v) {
    if (flags_[v] & kDeadFlag) continue;
    ++s.vertices;
    if (!(flags_[v] & (kInterfaceFlag | kHullFlag | kObstacleFlag))) {
      size_t& m = s.max_free_vertex_tets[in_wood[v] ? 1 : 0];
      m = std::max<size_t>(m, incident[v]);
    }
    if (flags_[v] & kInterfaceFlag) {
      ++s.interface_vertices;
      if (flags_[v] & kFrozenFlag) ++s.frozen_vertices;
      if (parent[v] >= 0 && find(int32_t(v)) == int32_t(v)) ++s.components;
    }
  }
  s.wood_volume = v6 / 6.0;
  s.min_interface_angle_deg = s.interface_triangles ? min_angle : 0;
  s.tet_quality_percentiles = percentiles(qualities);
  s.interface_angle_percentiles_deg = percentiles(angles);
  return s;
}

}  // namespace formwerk::growth
