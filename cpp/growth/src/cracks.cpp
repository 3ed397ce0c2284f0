// Bark cracking (thesis Sec. 6.5): stress, relaxation, separation tensor, crack insertion and the
// transfer of stress and cracks through the growth complex's remeshing. See cracks.h.
#include "formwerk/growth/cracks.h"
#include "formwerk/growth/options.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <unordered_map>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "formwerk/core/aabb_tree.h"
#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/union_find.h"
#include "geometry.h"
#include "stress.h"

namespace formwerk::growth {

namespace {

constexpr double kPi = 3.14159265358979323846;

uint64_t pair_key(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

// The options the faces offer are checked against their schema (growth/options.cpp); this is the rest.
void check_options(const CrackOptions& o) {
  check_crack_options(o);
  if (!(o.relaxation_rate > 0 && o.relaxation_rate <= 1)) throw Error("cracks: the relaxation rate must be in (0, 1]");
}

double length(const Vec3& a) { return norm(a); }
Vec3 normalized(const Vec3& a) {
  const double l = norm(a);
  return l > 0 ? scale(a, 1 / l) : Vec3{0, 0, 0};
}

}  // namespace

// ---- Construction ---------------------------------------------------------------------------------

CrackSimulator::CrackSimulator(const Mesh& surface, const CrackOptions& options, std::vector<uint32_t> vertex_ids)
    : options_(options) {
  check_options(options);
  check_consistent(surface);
  const size_t n = surface.vertex_count();
  if (surface.triangle_count() == 0) throw Error("cracks: the surface has no triangles");
  if (!vertex_ids.empty() && vertex_ids.size() != n) throw Error("cracks: one vertex id per vertex is needed");
  if (vertex_ids.empty()) {
    vertex_ids.resize(n);
    std::iota(vertex_ids.begin(), vertex_ids.end(), 0u);
  }
  load(surface, std::move(vertex_ids));
  build_adjacency(true);
  const Bounds b = bounds(surface);
  unit_ = std::max(1e-12, b.diagonal() / 10);
  double sum = 0;
  size_t cnt = 0;
  for (const auto& f : faces_)
    for (int k = 0; k < 3; ++k) sum += length(sub(pos_[f[size_t(k)]], pos_[f[size_t((k + 1) % 3)]])), ++cnt;
  mean_edge_ = cnt ? std::max(1e-12, sum / double(cnt)) : 1;
}

// Positions, ids and triangles from the mesh; no stress, no cracks.
void CrackSimulator::load(const Mesh& surface, std::vector<uint32_t> vertex_ids) {
  const size_t n = surface.vertex_count();
  pos_.resize(n);
  for (size_t i = 0; i < n; ++i) pos_[i] = {surface.positions[3 * i], surface.positions[3 * i + 1], surface.positions[3 * i + 2]};
  ids_ = std::move(vertex_ids);
  for (uint32_t id : ids_) next_id_ = std::max(next_id_, id + 1);
  faces_.resize(surface.triangle_count());
  for (size_t f = 0; f < faces_.size(); ++f)
    for (int k = 0; k < 3; ++k) faces_[f][size_t(k)] = surface.triangles[3 * f + size_t(k)];
  stress_.assign(faces_.size(), Sym3{0, 0, 0, 0, 0, 0});
  crack_.assign(faces_.size(), 0);
}

StressPattern stress_pattern_from_name(const std::string& name) {
  if (name == "none") return StressPattern::kNone;
  if (name == "vertical") return StressPattern::kVertical;
  if (name == "horizontal") return StressPattern::kHorizontal;
  if (name == "mixed") return StressPattern::kMixed;
  throw Error("cracks: the stress pattern must be vertical, horizontal, mixed or none (got '" + name + "')");
}

CrackCoupling::Mapping stress_mapping_from_name(const std::string& name) {
  if (name == "normal") return CrackCoupling::Mapping::kNormalGrowth;
  if (name == "strain") return CrackCoupling::Mapping::kStrain;
  if (name == "tension") return CrackCoupling::Mapping::kTensionOnly;
  throw Error("cracks: the stress mapping must be normal, strain or tension (got '" + name + "')");
}

std::vector<StressStroke> stress_strokes_from_json(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw Error("strokes: not valid JSON");
  const nlohmann::json* list = &j;
  if (j.is_object() && j.contains("strokes")) list = &j["strokes"];
  if (!list->is_array()) throw Error("strokes: expected an array of strokes (or {\"strokes\": [...]})");
  std::vector<StressStroke> out;
  for (const auto& st : *list) {
    if (!st.is_object() || !st.contains("points") || !st["points"].is_array()) throw Error("strokes: every stroke needs a \"points\" array");
    StressStroke s;
    for (const auto& p : st["points"]) {
      if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
        throw Error("strokes: a point must be [x, y, z]");
      s.points.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
    }
    for (const char* key : {"radius", "stress"}) {
      if (!st.contains(key) || st[key].is_null()) continue;
      if (!st[key].is_number()) throw Error(std::string("strokes: \"") + key + "\" must be a number");
      (std::string(key) == "radius" ? s.radius : s.stress) = st[key].get<double>();
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::string crack_stats_json(const CrackStats& s) {
  nlohmann::ordered_json j;
  j["crack_edges"] = s.crack_edges;
  j["crack_components"] = s.crack_components;
  j["crack_length"] = s.crack_length;
  j["max_stress"] = s.max_stress;
  j["total_stress"] = s.total_stress;
  j["new_crack_edges"] = s.new_edges;
  return j.dump();
}

void CrackSimulator::set_options(const CrackOptions& options) {
  check_options(options);
  options_ = options;
}

void CrackSimulator::build_adjacency(bool check_fans) {
  const size_t n = pos_.size();
  adj_.assign(faces_.size(), {-1, -1, -1});
  vface_.assign(n, -1);
  inert_.assign(n, 0);
  // The faces around each vertex (CSR); an edge's twin is found among its head vertex's faces.
  std::vector<uint32_t> start(n + 1, 0), list(faces_.size() * 3);
  for (const auto& f : faces_)
    for (uint32_t v : f) {
      if (v >= n) throw Error("cracks: a triangle's vertex index is out of range");
      ++start[v + 1];
    }
  for (size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (uint32_t f = 0; f < faces_.size(); ++f)
      for (uint32_t v : faces_[f]) list[fill[v]++] = f;
  }
  for (uint32_t f = 0; f < faces_.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = faces_[f][size_t(k)], b = faces_[f][size_t((k + 1) % 3)];
      if (a == b || a == faces_[f][size_t((k + 2) % 3)]) throw Error("cracks: the surface has a degenerate triangle");
      vface_[a] = int32_t(f);
      if (adj_[f][size_t(k)] >= 0 && !check_fans) continue;  // set from the twin's side
      int same = 0;
      for (uint32_t i = start[b]; i < start[b + 1]; ++i) {
        const uint32_t g = list[i];
        const auto& t = faces_[g];
        for (int j = 0; j < 3; ++j) {
          const uint32_t x = t[size_t(j)], y = t[size_t((j + 1) % 3)];
          if (x == b && y == a) {
            if (adj_[f][size_t(k)] >= 0 && adj_[f][size_t(k)] != int32_t(g))
              throw Error("cracks: the surface is not manifold (an edge has more than two triangles)");
            adj_[f][size_t(k)] = int32_t(g);
            adj_[g][size_t(j)] = int32_t(f);
          }
          if (check_fans && x == a && y == b) ++same;
        }
      }
      if (same > 1) throw Error("cracks: the surface is not manifold or not consistently oriented (an edge is used twice in one direction)");
    }
  if (!check_fans) return;
  // Every vertex must have one fan (a manifold vertex).
  std::vector<Corner> fanv;
  for (uint32_t v = 0; v < n; ++v) {
    if (vface_[v] < 0) continue;
    bool closed = false;
    fan(v, fanv, closed);
    if (fanv.size() != start[v + 1] - start[v]) throw Error("cracks: the surface has a non-manifold vertex (several fans of triangles meet there)");
  }
}

Vec3 CrackSimulator::face_normal(uint32_t f, double* area) const {
  const Vec3& a = pos_[faces_[f][0]];
  const Vec3 n = cross(sub(pos_[faces_[f][1]], a), sub(pos_[faces_[f][2]], a));
  const double l = norm(n);
  if (area) *area = 0.5 * l;
  return l > 0 ? scale(n, 1 / l) : Vec3{0, 0, 0};
}

void CrackSimulator::project(uint32_t f) {
  const Vec3 n = face_normal(f, nullptr);
  stress_[f] = project_sym(stress_[f], n);
}

int CrackSimulator::edge_index(uint32_t f, uint32_t a, uint32_t b) const {
  for (int k = 0; k < 3; ++k) {
    const uint32_t x = faces_[f][size_t(k)], y = faces_[f][size_t((k + 1) % 3)];
    if ((x == a && y == b) || (x == b && y == a)) return k;
  }
  return -1;
}

void CrackSimulator::set_crack(uint32_t f, int e) {
  crack_[f] |= uint8_t(1u << e);
  const int32_t g = adj_[f][size_t(e)];
  if (g >= 0) {
    const int j = edge_index(uint32_t(g), faces_[f][size_t(e)], faces_[f][size_t((e + 1) % 3)]);
    if (j >= 0) crack_[size_t(g)] |= uint8_t(1u << j);
  }
}

// The faces around v in order (each step crosses the edge from v to the corner's next vertex), as one
// list: for an open fan it starts at a boundary.
void CrackSimulator::fan(uint32_t v, std::vector<Corner>& out, bool& closed) const {
  out.clear();
  closed = false;
  const int32_t f0 = vface_[v];
  if (f0 < 0) return;
  auto corner_of = [&](uint32_t f) {
    for (int k = 0; k < 3; ++k)
      if (faces_[f][size_t(k)] == v) return k;
    return -1;
  };
  // Walk backwards first (across the edge into v) to find the start of an open fan.
  uint32_t start = uint32_t(f0);
  for (size_t guard = 0; guard < faces_.size(); ++guard) {
    const int c = corner_of(start);
    const int32_t g = adj_[start][size_t((c + 2) % 3)];
    if (g < 0) break;
    if (uint32_t(g) == uint32_t(f0)) {
      closed = true;
      break;
    }
    start = uint32_t(g);
  }
  if (closed) start = uint32_t(f0);
  uint32_t f = start;
  for (size_t guard = 0; guard <= faces_.size(); ++guard) {
    const int c = corner_of(f);
    out.push_back({f, uint8_t(c)});
    const int32_t g = adj_[f][size_t(c)];
    if (g < 0 || uint32_t(g) == start) break;
    f = uint32_t(g);
  }
}

void CrackSimulator::sectors(uint32_t v, std::vector<std::vector<Corner>>& out) const {
  out.clear();
  std::vector<Corner> fv;
  bool closed = false;
  fan(v, fv, closed);
  if (fv.empty()) return;
  // cut[i]: the edge from corner i to corner i + 1 (corner i's outgoing edge) is a crack edge.
  const size_t n = fv.size();
  size_t first = 0;
  if (closed) {
    // Start after a crack edge (if any), so no sector wraps around.
    for (size_t i = 0; i < n; ++i)
      if (is_crack(fv[i].face, fv[i].corner)) {
        first = (i + 1) % n;
        break;
      }
  }
  out.emplace_back();
  for (size_t s = 0; s < n; ++s) {
    const Corner& c = fv[(first + s) % n];
    out.back().push_back(c);
    if (s + 1 < n && is_crack(c.face, c.corner)) out.emplace_back();
  }
}

// Separation stress of one node (the sector's fan) and the crack opening direction (unit).
// The tensile and compressive parts of face f's stress (the split of Sec. "Separation tensor").
std::pair<Sym3, Sym3> CrackSimulator::plus_scratch(uint32_t f) const {
  Sym3 plus, minus;
  split_tensile(stress_[f], face_normal(f, nullptr), plus, minus);
  return {plus, minus};
}

// Corner c of face f: the tensile and compressive forces on its vertex, f = -sigma (n x e) / 2 (e the
// opposite edge; grad(phi) = n x e / 2A), and the opposite edge's length.
void CrackSimulator::corner_forces(uint32_t f, int c, const std::pair<Sym3, Sym3>& parts, CornerForce& out) const {
  const auto& fv = faces_[f];
  const Vec3& p = pos_[fv[size_t(c)]];
  const Vec3& x1 = pos_[fv[size_t((c + 1) % 3)]];
  const Vec3& x2 = pos_[fv[size_t((c + 2) % 3)]];
  const Vec3 e = sub(x2, x1);
  out.link = norm(e);
  Vec3 nn = cross(sub(x1, p), sub(x2, p));
  const double l = norm(nn);
  out.valid = l > 0;
  if (!out.valid) return;
  nn = scale(nn, 1 / l);
  const Vec3 g = scale(cross(nn, e), 0.5);
  out.fp = scale(mul(parts.first, g), -1);
  out.fm = scale(mul(parts.second, g), -1);
}

void CrackSimulator::cache_face(uint32_t f) {
  double area = 0;
  const Vec3 n = face_normal(f, &area);
  Sym3& plus = plus_[f];
  Sym3& minus = minus_[f];
  split_tensile(stress_[f], n, plus, minus);
  const auto& fv = faces_[f];
  for (int c = 0; c < 3; ++c) {
    CornerForce& out = corner_force_[size_t(f) * 3 + size_t(c)];
    const Vec3 e = sub(pos_[fv[size_t((c + 2) % 3)]], pos_[fv[size_t((c + 1) % 3)]]);
    out.link = norm(e);
    out.valid = area > 0;
    const Vec3 g = scale(cross(n, e), 0.5);
    out.fp = scale(mul(plus, g), -1);
    out.fm = scale(mul(minus, g), -1);
  }
}

// The forces of one corner added to a node's sums.
void CrackSimulator::NodeSum::add(const CornerForce& cf) {
  link += cf.link;
  if (!cf.valid) return;
  add_to(Fp, cf.fp);
  add_to(Fm, cf.fm);
  add_m(sum, cf.fp, 1);
  add_m(sum, cf.fm, -1);
}

double CrackSimulator::separation(const std::vector<Corner>& sector, Vec3* opening) const {
  const uint32_t vertex = sector.empty() ? 0 : faces_[sector[0].face][sector[0].corner];
  NodeSum node;
  for (const Corner& c : sector) {
    if (split_valid_) {
      if (!cached_[c.face]) {
        const_cast<CrackSimulator*>(this)->cache_face(c.face);
        const_cast<CrackSimulator*>(this)->cached_[c.face] = 1;
      }
      node.add(corner_force_[size_t(c.face) * 3 + c.corner]);
    } else {
      CornerForce cf;
      corner_forces(c.face, c.corner, plus_scratch(c.face), cf);
      node.add(cf);
    }
  }
  return separation(node, vertex, opening);
}

double CrackSimulator::separation(const NodeSum& node, uint32_t vertex, Vec3* opening) const {
  Sym3 sum = node.sum;
  add_m(sum, node.Fp, -1);
  add_m(sum, node.Fm, 1);
  if (!(node.link > 0)) return 0;
  // Stress added at a crack tip (in stress units; the tensor is 2 x the separation tensor here).
  if (!tips_.empty()) {
    auto tip = tips_.find(ids_[vertex]);
    if (tip != tips_.end())
      for (int k = 0; k < 6; ++k) sum[size_t(k)] += 2 * node.link / (2 * kPi) * tip->second[size_t(k)];
  }
  Eigen::Matrix3d M;
  M << sum[0], sum[3], sum[4], sum[3], sum[1], sum[5], sum[4], sum[5], sum[2];
  M *= 0.5;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(M, opening ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  const double lambda = es.eigenvalues()(2);
  if (opening) {
    const Eigen::Vector3d e = es.eigenvectors().col(2);
    *opening = {e(0), e(1), e(2)};
  }
  return 2 * kPi * lambda / node.link;
}

double CrackSimulator::best_separation(uint32_t v, std::vector<Corner>* sector, Vec3* opening) const {
  std::vector<std::vector<Corner>> secs;
  sectors(v, secs);
  double best = -1e300;
  for (auto& s : secs) {
    Vec3 o;
    const double val = separation(s, &o);
    if (val > best) {
      best = val;
      if (sector) *sector = s;
      if (opening) *opening = o;
    }
  }
  return secs.empty() ? 0 : best;
}

std::vector<double> CrackSimulator::separation_stress() const {
  std::vector<double> out(pos_.size(), 0);
  for (uint32_t v = 0; v < pos_.size(); ++v)
    if (vface_[v] >= 0) out[v] = std::max(0.0, best_separation(v, nullptr, nullptr));
  return out;
}

// ---- Initial stress -------------------------------------------------------------------------------

void CrackSimulator::set_face_stress(size_t face, const Sym3& s) {
  std::fill(wait_.begin(), wait_.end(), uint8_t(0));
  if (face >= faces_.size()) throw Error("cracks: face index out of range");
  for (double x : s)
    if (!std::isfinite(x)) throw Error("cracks: a stress value is not finite");
  stress_[face] = s;
  project(uint32_t(face));
}

void CrackSimulator::apply_pattern(const StressPatternOptions& p) {
  std::fill(wait_.begin(), wait_.end(), uint8_t(0));
  if (p.pattern == StressPattern::kNone) return;
  const double mag = p.stress > 0 ? p.stress : 1.5 * options_.threshold;
  if (!std::isfinite(mag) || mag > 1e6) throw Error("cracks: the pattern stress must be a finite number");
  if (!(p.noise >= 0 && p.noise <= 1)) throw Error("cracks: the pattern noise must be in [0, 1]");
  const Vec3 up = normalized(p.up);
  if (norm(up) == 0) throw Error("cracks: the pattern's up vector must not be zero");
  Random rng(p.seed);
  for (uint32_t f = 0; f < faces_.size(); ++f) {
    const Vec3 n = face_normal(f, nullptr);
    const double jitter = 1 + p.noise * (2 * rng.uniform() - 1);
    Vec3 around = cross(up, n);  // horizontal tangent
    Vec3 along = sub(up, scale(n, dot(up, n)));  // vertical tangent
    const double la = norm(around), lv = norm(along);
    Sym3 s{0, 0, 0, 0, 0, 0};
    // Near the poles (normal along up) the directions are undefined: use a seeded tangent.
    if (la < 0.2 || lv < 0.2) {
      const Vec3 r = normalized(cross(n, Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5}));
      add_outer(s, r, mag * jitter);
    } else {
      around = scale(around, 1 / la);
      along = scale(along, 1 / lv);
      if (p.pattern == StressPattern::kVertical || p.pattern == StressPattern::kMixed) add_outer(s, around, mag * jitter);
      if (p.pattern == StressPattern::kHorizontal) add_outer(s, along, mag * jitter);
      if (p.pattern == StressPattern::kMixed) add_outer(s, along, 0.6 * mag * (1 + p.noise * (2 * rng.uniform() - 1)));
    }
    for (int k = 0; k < 6; ++k) stress_[f][size_t(k)] += s[size_t(k)];
    project(f);
  }
}

void CrackSimulator::apply_strokes(const std::vector<StressStroke>& strokes) {
  std::fill(wait_.begin(), wait_.end(), uint8_t(0));
  for (const StressStroke& st : strokes) {
    if (st.points.size() < 2) throw Error("cracks: a stress stroke needs at least two points");
    for (const Vec3& p : st.points)
      for (double x : p)
        if (!std::isfinite(x)) throw Error("cracks: a stroke point is not finite");
    if (!(st.radius >= 0) || !std::isfinite(st.radius)) throw Error("cracks: a stroke radius must be >= 0");
    if (!(st.stress >= 0) || !std::isfinite(st.stress)) throw Error("cracks: a stroke's stress must be >= 0");
    const double r = st.radius > 0 ? st.radius : 2 * mean_edge_;
    const double mag = st.stress > 0 ? st.stress : 2 * options_.threshold;
    for (uint32_t f = 0; f < faces_.size(); ++f) {
      const Vec3 c = scale(add(add(pos_[faces_[f][0]], pos_[faces_[f][1]]), pos_[faces_[f][2]]), 1.0 / 3);
      double best = 1e300;
      Vec3 dir{0, 0, 0};
      for (size_t i = 0; i + 1 < st.points.size(); ++i) {
        const Vec3 ab = sub(st.points[i + 1], st.points[i]);
        const double l2 = dot(ab, ab);
        if (!(l2 > 0)) continue;
        const double t = std::clamp(dot(sub(c, st.points[i]), ab) / l2, 0.0, 1.0);
        const double d = norm(sub(c, add(st.points[i], scale(ab, t))));
        if (d < best) best = d, dir = ab;
      }
      if (best > r) continue;
      const Vec3 n = face_normal(f, nullptr);
      const Vec3 across = normalized(cross(n, dir));  // in-plane, orthogonal to the stroke
      if (norm(across) == 0) continue;
      Sym3 s{0, 0, 0, 0, 0, 0};
      add_outer(s, across, mag);
      stress_[f] = s;
    }
  }
}

std::vector<Sym3> CrackSimulator::face_curvature(bool absolute) const {
  std::vector<Vec3> normal(faces_.size());
  std::vector<double> farea(faces_.size());
  for (uint32_t f = 0; f < faces_.size(); ++f) normal[f] = face_normal(f, &farea[f]);
  // Cohen-Steiner and Morvan per vertex over its one-ring: sum over the edges at v of beta |e| / 2 e e^T
  // over the vertex's barycentric area; a face takes the mean of its three vertices' tensors, with the
  // principal directions swapped back (the tensor's largest eigenvector is the minimum curvature's).
  std::vector<Sym3> T(pos_.size(), Sym3{0, 0, 0, 0, 0, 0});
  std::vector<double> area(pos_.size(), 0);
  for (uint32_t f = 0; f < faces_.size(); ++f) {
    const double a = farea[f];
    const Vec3& nf = normal[f];
    for (int k = 0; k < 3; ++k) area[faces_[f][size_t(k)]] += a / 3;
    for (int k = 0; k < 3; ++k) {
      const int32_t g = adj_[f][size_t(k)];
      if (g < 0 || uint32_t(g) < f) continue;  // each interior edge once
      const uint32_t va = faces_[f][size_t(k)], vb = faces_[f][size_t((k + 1) % 3)];
      const Vec3& ng = normal[size_t(g)];
      uint32_t opp = 0;
      for (uint32_t w : faces_[size_t(g)])
        if (w != va && w != vb) opp = w;
      const double c = std::clamp(dot(nf, ng), -1.0, 1.0);
      const double beta = std::acos(c) * (dot(nf, sub(pos_[opp], pos_[va])) <= 0 ? 1 : -1);
      const Vec3 e = sub(pos_[vb], pos_[va]);
      const double le = norm(e);
      if (!(le > 0)) continue;
      const Vec3 u = scale(e, 1 / le);
      // |e intersected with the ring of va| = |e| / 2, likewise for vb.
      add_outer(T[va], u, 0.5 * beta * le);
      add_outer(T[vb], u, 0.5 * beta * le);
    }
  }
  for (uint32_t v = 0; v < pos_.size(); ++v) area[v] = area[v] > 0 ? 1 / (3 * area[v]) : 0;
  std::vector<Sym3> out(faces_.size());
  for (uint32_t f = 0; f < faces_.size(); ++f) {
    Sym3 t{0, 0, 0, 0, 0, 0};
    for (uint32_t v : faces_[f])
      for (int k = 0; k < 6; ++k) t[size_t(k)] += T[v][size_t(k)] * area[v];
    out[f] = curvature_from_csm(t, normal[f], absolute);
  }
  return out;
}

void CrackSimulator::add_curvature_stress(double weight) {
  std::fill(wait_.begin(), wait_.end(), uint8_t(0));
  if (!(weight >= 0) || !std::isfinite(weight)) throw Error("cracks: the curvature weight must be >= 0");
  if (weight == 0) return;
  const std::vector<Sym3> K = face_curvature(true);
  for (uint32_t f = 0; f < faces_.size(); ++f) {
    for (int i = 0; i < 6; ++i) stress_[f][size_t(i)] += weight * unit_ * K[f][size_t(i)];
    project(f);
  }
}

// ---- Relaxation -----------------------------------------------------------------------------------

void CrackSimulator::relax(int steps) {
  if (steps <= 0) return;
  // The nodes: each corner's node is its vertex, except at vertices on cracks, whose fans split into
  // sectors (the first keeps the vertex's number, the others are numbered after the vertices).
  const size_t nc = faces_.size() * 3;
  std::vector<uint32_t>& node = scratch_node_;
  node.resize(nc);
  for (uint32_t f = 0; f < faces_.size(); ++f)
    for (int k = 0; k < 3; ++k) node[f * 3 + uint32_t(k)] = faces_[f][size_t(k)];
  mark_crack_vertices(scratch_on_crack_);
  uint32_t nodes = uint32_t(pos_.size());
  std::vector<std::vector<Corner>> secs;
  for (uint32_t v = 0; v < pos_.size(); ++v) {
    if (!scratch_on_crack_[v]) continue;
    sectors(v, secs);
    for (size_t i = 1; i < secs.size(); ++i, ++nodes)
      for (const Corner& c : secs[i]) node[c.face * 3 + c.corner] = nodes;
  }
  // Per face: unit normal, area and the gradients of the hat functions.
  struct FaceGeo {
    Vec3 n;
    double area;
    Vec3 g[3];
  };
  std::vector<FaceGeo> geo(faces_.size());
  for (uint32_t f = 0; f < faces_.size(); ++f) {
    FaceGeo& fg = geo[f];
    fg.n = face_normal(f, &fg.area);
    for (int i = 0; i < 3; ++i) {
      const Vec3 e = sub(pos_[faces_[f][size_t((i + 2) % 3)]], pos_[faces_[f][size_t((i + 1) % 3)]]);
      fg.g[i] = fg.area > 0 ? scale(cross(fg.n, e), 0.5 / fg.area) : Vec3{0, 0, 0};
    }
  }
  std::vector<Vec3> force(nodes), normal(nodes), u(nodes);
  std::vector<double> stiff(nodes);
  for (int s = 0; s < steps; ++s) {
    std::fill(force.begin(), force.end(), Vec3{0, 0, 0});
    std::fill(normal.begin(), normal.end(), Vec3{0, 0, 0});
    std::fill(stiff.begin(), stiff.end(), 0.0);
    for (uint32_t f = 0; f < faces_.size(); ++f) {
      const FaceGeo& fg = geo[f];
      if (!(fg.area > 0)) continue;
      for (int i = 0; i < 3; ++i) {
        const uint32_t nd = node[f * 3 + uint32_t(i)];
        add_to(force[nd], scale(mul(stress_[f], fg.g[i]), -fg.area));
        add_to(normal[nd], scale(fg.n, fg.area));
        stiff[nd] += fg.area * dot(fg.g[i], fg.g[i]);
      }
    }
    for (uint32_t nd = 0; nd < nodes; ++nd) {
      if (!(stiff[nd] > 0)) {
        u[nd] = {0, 0, 0};
        continue;
      }
      const Vec3 nn = normalized(normal[nd]);
      Vec3 d = scale(force[nd], options_.relaxation_rate / stiff[nd]);
      u[nd] = sub(d, scale(nn, dot(d, nn)));  // bark bonded to the wood: tangential only
    }
    for (uint32_t f = 0; f < faces_.size(); ++f) {
      const FaceGeo& fg = geo[f];
      if (!(fg.area > 0)) continue;
      Sym3 strain{0, 0, 0, 0, 0, 0};
      for (int i = 0; i < 3; ++i) add_sym_outer(strain, u[node[f * 3 + uint32_t(i)]], fg.g[i]);
      strain = project_sym(strain, fg.n);
      for (int k = 0; k < 6; ++k) stress_[f][size_t(k)] += strain[size_t(k)];
    }
  }
}

// ---- Cracking -------------------------------------------------------------------------------------

// Splits edge `edge` of `face` at parameter t (from its first to its second vertex): both triangles
// on the edge become two each; the children keep the parent's stress; crack bits are kept.
bool CrackSimulator::split_edge(uint32_t f1, int k, double t, uint32_t* new_vertex, const uint32_t* given_id) {
  const uint32_t a = faces_[f1][size_t(k)], b = faces_[f1][size_t((k + 1) % 3)], x = faces_[f1][size_t((k + 2) % 3)];
  uint32_t id = 0;
  if (given_id) {
    id = *given_id;
  } else if (splitter_) {
    if (!splitter_(ids_[a], ids_[b], t, &id)) return false;
  } else {
    id = next_id_;
  }
  next_id_ = std::max(next_id_, id + 1);
  const uint32_t m = uint32_t(pos_.size());
  pos_.push_back(lerp(pos_[a], pos_[b], t));
  if (prev_.size() + 1 == pos_.size()) prev_.push_back(lerp(prev_[a], prev_[b], t));  // while following events
  ids_.push_back(id);
  if (id < index_of_.size()) index_of_[id] = m;
  vface_.push_back(int32_t(f1));
  inert_.push_back(0);
  const int32_t f2 = adj_[f1][size_t(k)];
  const bool crack_ab = is_crack(f1, k);
  const int32_t n1 = adj_[f1][size_t((k + 1) % 3)], n2 = adj_[f1][size_t((k + 2) % 3)];
  const bool c_bx = is_crack(f1, (k + 1) % 3), c_xa = is_crack(f1, (k + 2) % 3);
  const uint32_t g1 = uint32_t(faces_.size());
  const uint32_t g2 = f2 >= 0 ? g1 + 1 : UINT32_MAX;
  auto bit = [](bool c, int e) { return uint8_t(c ? (1u << e) : 0u); };
  auto repoint = [&](int32_t nb, uint32_t from, uint32_t to) {
    if (nb < 0) return;
    for (int j = 0; j < 3; ++j)
      if (adj_[size_t(nb)][size_t(j)] == int32_t(from)) {
        // Only the edge shared with `to`'s vertices: both faces share exactly one edge here.
        adj_[size_t(nb)][size_t(j)] = int32_t(to);
        return;
      }
  };
  // f1 = (a, m, x): edges (a,m) -> g2, (m,x) -> g1, (x,a) -> n2.
  // g1 = (m, b, x): edges (m,b) -> f2, (b,x) -> n1, (x,m) -> f1.
  faces_[f1] = {a, m, x};
  adj_[f1] = {g2 == UINT32_MAX ? -1 : int32_t(g2), int32_t(g1), n2};
  crack_[f1] = uint8_t(bit(crack_ab, 0) | bit(c_xa, 2));
  faces_.push_back({m, b, x});
  adj_.push_back({f2, n1, int32_t(f1)});
  crack_.push_back(uint8_t(bit(crack_ab, 0) | bit(c_bx, 1)));
  stress_.push_back(stress_[f1]);
  if (split_valid_) {
    plus_.push_back(plus_[f1]), minus_.push_back(minus_[f1]);
    corner_force_.resize(faces_.size() * 3);
    cached_.resize(faces_.size(), 0);
    cache_face(f1);
    cache_face(g1);
    cached_[f1] = cached_[g1] = 1;
  }
  repoint(n1, f1, g1);
  if (vface_[b] == int32_t(f1)) vface_[b] = int32_t(g1);
  if (f2 >= 0) {
    int j = 0;
    for (; j < 3; ++j)
      if (faces_[size_t(f2)][size_t(j)] == b && faces_[size_t(f2)][size_t((j + 1) % 3)] == a) break;
    const uint32_t y = faces_[size_t(f2)][size_t((j + 2) % 3)];
    const int32_t n3 = adj_[size_t(f2)][size_t((j + 2) % 3)], n4 = adj_[size_t(f2)][size_t((j + 1) % 3)];
    const bool c_yb = is_crack(uint32_t(f2), (j + 2) % 3), c_ay = is_crack(uint32_t(f2), (j + 1) % 3);
    // f2 = (b, m, y): (b,m) -> g1, (m,y) -> g2, (y,b) -> n3.  g2 = (m, a, y): (m,a) -> f1, (a,y) -> n4, (y,m) -> f2.
    faces_[size_t(f2)] = {b, m, y};
    adj_[size_t(f2)] = {int32_t(g1), int32_t(g2), n3};
    crack_[size_t(f2)] = uint8_t(bit(crack_ab, 0) | bit(c_yb, 2));
    faces_.push_back({m, a, y});
    adj_.push_back({int32_t(f1), n4, f2});
    crack_.push_back(uint8_t(bit(crack_ab, 0) | bit(c_ay, 1)));
    stress_.push_back(stress_[size_t(f2)]);
    if (split_valid_) {
      plus_.push_back(plus_[size_t(f2)]), minus_.push_back(minus_[size_t(f2)]);
      corner_force_.resize(faces_.size() * 3);
      cached_.resize(faces_.size(), 0);
      cache_face(uint32_t(f2));
      cache_face(g2);
      cached_[size_t(f2)] = cached_[g2] = 1;
    }
    repoint(n4, uint32_t(f2), g2);
    if (vface_[a] == f2) vface_[a] = int32_t(g2);
  }
  wake(a);
  wake(b);
  wake(x);
  wake(m);
  *new_vertex = m;
  return true;
}

void CrackSimulator::wake(uint32_t v) {
  if (v < ids_.size() && ids_[v] < wait_.size()) wait_[ids_[v]] = 0;
}

void CrackSimulator::add_tip_stress(uint32_t v, const Vec3& opening, double amount) {
  if (!(amount > 0)) return;
  Sym3& t = tips_[ids_[v]];
  add_outer(t, opening, amount);
}

// Cracks the node (v, sector) along the plane through v with normal `opening`: one new crack edge in
// each of the two directions that lie inside the sector, snapped onto an existing edge or splitting the
// edge it crosses. Returns the number of new crack edges; `tips` receives the far ends of the new edges.
size_t CrackSimulator::crack_at(uint32_t v, double value, const std::vector<Corner>& sector, const Vec3& opening,
                                std::vector<uint32_t>& tips, size_t& split_count) {
  Vec3 N{0, 0, 0};
  for (const Corner& c : sector) {
    double a = 0;
    const Vec3 n = face_normal(c.face, &a);
    add_to(N, scale(n, a));
  }
  N = normalized(N);
  Vec3 o = sub(opening, scale(N, dot(opening, N)));
  if (norm(o) < 1e-9) return 0;
  o = normalized(o);
  const Vec3 d = cross(N, o);
  const double snap_fraction = options_.snap_angle / kPi;
  // Both directions are found first: the first split changes the fan.
  struct Plan {
    uint32_t face;
    int corner;
    int action;  // 0 snap onto edge (v, x1), 1 snap onto (v, x2), 2 split x1-x2
    double t;
    uint32_t x1, x2;
  };
  std::vector<Plan> plans;
  for (int sgn = -1; sgn <= 1; sgn += 2) {
    const Vec3 w = scale(d, sgn);
    int best = -1;
    double best_score = -1e300;
    for (size_t i = 0; i < sector.size(); ++i) {
      const Corner& c = sector[i];
      const auto& fv = faces_[c.face];
      const Vec3& p = pos_[v];
      const Vec3 a = sub(pos_[fv[(c.corner + 1) % 3]], p), b = sub(pos_[fv[(c.corner + 2) % 3]], p);
      const Vec3 nf = face_normal(c.face, nullptr);
      const Vec3 wf = sub(w, scale(nf, dot(w, nf)));
      const double A1 = dot(cross(a, wf), nf), A2 = dot(cross(wf, b), nf);
      // Inside the wedge: both positive; otherwise score by how far outside (to pick the nearest).
      const double score = std::min(A1 / (norm(a) + 1e-300), A2 / (norm(b) + 1e-300)) + (dot(wf, add(normalized(a), normalized(b))) > 0 ? 0 : -1e3);
      if (score > best_score) best_score = score, best = int(i);
    }
    if (best < 0 || best_score < -1e-9 * mean_edge_) continue;  // the direction points out of the sector
    const Corner& c = sector[size_t(best)];
    const auto& fv = faces_[c.face];
    const uint32_t x1 = fv[(c.corner + 1) % 3], x2 = fv[(c.corner + 2) % 3];
    const Vec3 a = sub(pos_[x1], pos_[v]), b = sub(pos_[x2], pos_[v]);
    const Vec3 nf = face_normal(c.face, nullptr);
    const Vec3 wf = normalized(sub(w, scale(nf, dot(w, nf))));
    const double A1 = std::max(0.0, dot(cross(a, wf), nf)), A2 = std::max(0.0, dot(cross(wf, b), nf));
    const double t = A1 + A2 > 0 ? A1 / (A1 + A2) : 0.5;
    const double ta = std::acos(std::clamp(dot(normalized(a), wf), -1.0, 1.0));
    const double tb = std::acos(std::clamp(dot(normalized(b), wf), -1.0, 1.0));
    const double lim = snap_fraction * (ta + tb) / 2;
    int action = 2;
    if ((ta <= lim || t < 0.2) && (ta <= tb)) action = 0;
    else if (tb <= lim || t > 0.8) action = 1;
    else if (ta <= lim || t < 0.2) action = 0;
    plans.push_back({c.face, c.corner, action, t, x1, x2});
  }
  std::vector<uint32_t> new_ends;
  for (const Plan& pl : plans) {
    uint32_t q = UINT32_MAX;
    if (pl.action == 2) {
      // The face may have changed with the other direction's split: find the edge (x1, x2) again.
      int32_t face = -1;
      int e = -1;
      std::vector<Corner> fv;
      bool closed = false;
      fan(v, fv, closed);
      for (const Corner& c : fv) {
        const int k = (c.corner + 1) % 3;
        if (faces_[c.face][size_t(k)] == pl.x1 && faces_[c.face][size_t((k + 1) % 3)] == pl.x2) face = int32_t(c.face), e = k;
      }
      uint32_t m = 0;
      if (face >= 0 && split_edge(uint32_t(face), e, pl.t, &m)) {
        ++split_count;
        q = m;
      } else {
        q = pl.t < 0.5 ? pl.x1 : pl.x2;  // the split was refused: snap instead
      }
    } else {
      q = pl.action == 0 ? pl.x1 : pl.x2;
    }
    // Mark (v, q) as a crack edge unless it is one.
    std::vector<Corner> fv;
    bool closed = false;
    fan(v, fv, closed);
    bool done = false;
    for (const Corner& c : fv) {
      if (faces_[c.face][size_t((c.corner + 1) % 3)] != q) continue;
      if (!is_crack(c.face, c.corner)) {
        set_crack(c.face, c.corner);
        new_ends.push_back(q);
      }
      done = true;
      break;
    }
    if (!done) {
      // q is reachable only across the corner's other edge (an open fan's last corner).
      for (const Corner& c : fv) {
        const int k = (c.corner + 2) % 3;
        if (faces_[c.face][size_t(k)] != q) continue;
        if (!is_crack(c.face, k)) {
          set_crack(c.face, k);
            new_ends.push_back(q);
        }
        break;
      }
    }
  }
  if (!new_ends.empty()) newly_cracked_.push_back(ids_[v]);
  for (uint32_t q : new_ends) {
    newly_cracked_.push_back(ids_[q]);
    // A tip: exactly one crack edge at q.
    std::vector<Corner> fv;
    bool closed = false;
    fan(q, fv, closed);
    int count = 0;
    for (const Corner& c : fv) count += is_crack(c.face, c.corner) ? 1 : 0;
    if (!closed && !fv.empty()) count += is_crack(fv.back().face, (fv.back().corner + 2) % 3) ? 1 : 0;
    inert_[q] = 0;
    wake(q);
    if (count == 1) {
      add_tip_stress(q, o, options_.tip_stress * std::max(0.0, value));
      tips.push_back(q);
    }
  }
  return new_ends.size();
}

// 1 for each vertex on a crack edge (its fan may hold several nodes).
void CrackSimulator::mark_crack_vertices(std::vector<uint8_t>& out) const {
  out.assign(pos_.size(), 0);
  for (uint32_t f = 0; f < faces_.size(); ++f) {
    if (!crack_[f]) continue;
    for (int k = 0; k < 3; ++k)
      if (is_crack(f, k)) out[faces_[f][size_t(k)]] = out[faces_[f][size_t((k + 1) % 3)]] = 1;
  }
}

CrackStats CrackSimulator::iterate() {
  struct Item {
    double value;
    uint32_t v;
    bool operator<(const Item& o) const { return value < o.value || (value == o.value && v > o.v); }
  };
  std::priority_queue<Item> queue;
  std::vector<Item> above;  // the nodes evaluated above the threshold
  const double tau = options_.threshold;
  // Tensile and compressive parts per face, kept while the stress does not change (cracking copies
  // a split face's stress to its children; relaxation comes last).
  plus_.resize(faces_.size());
  minus_.resize(faces_.size());
  // A node's separation stress is at most pi / 2 times the largest sum of its faces' absolute principal
  // stresses (|f_i| <= |s| |e_i| / 2 for each force), plus its tip stress: nodes below the threshold by
  // that bound are not evaluated.
  std::vector<float> bound(pos_.size(), 0.f);
  corner_force_.resize(faces_.size() * 3);
  cached_.assign(faces_.size(), 0);  // the forces are computed when a node first needs them
  for (uint32_t f = 0; f < faces_.size(); ++f) {
    // |l1| + |l2| of the tangential stress from its invariants: trace l1 + l2, l1^2 + l2^2.
    const Sym3& S = stress_[f];
    const double tr = S[0] + S[1] + S[2];
    const double fro2 = S[0] * S[0] + S[1] * S[1] + S[2] * S[2] + 2 * (S[3] * S[3] + S[4] * S[4] + S[5] * S[5]);
    const double q = 0.5 * kPi * std::sqrt(fro2 + std::fabs(tr * tr - fro2));
    for (uint32_t v : faces_[f]) bound[v] = std::max(bound[v], float(q));
  }
  split_valid_ = true;
  double max_stress = 0;
  if (wait_.size() < next_id_) wait_.resize(next_id_, 0);
  // The nodes to evaluate; a vertex on no crack edge is one node (its whole fan), whose sums are
  // gathered face by face below; the sectors of a vertex on a crack are evaluated one by one.
  const size_t nv = pos_.size();
  std::vector<uint8_t>& need = scratch_need_;
  need.assign(nv, 0);
  for (uint32_t v = 0; v < nv; ++v) {
    if (vface_[v] < 0) continue;
    const bool tip = !tips_.empty() && tips_.count(ids_[v]);
    if (double(bound[v]) * 1.0001 < tau && !tip) continue;  // cannot reach the threshold
    // A node well below the threshold at its last evaluation waits a few iterations (stress changes
    // little per iteration; a change to its fan or stress set by the user wakes it).
    uint8_t& wait = wait_[ids_[v]];
    if (wait > 0 && !tip) {
      --wait;
      continue;
    }
    need[v] = 1;
  }
  mark_crack_vertices(scratch_on_crack_);
  const std::vector<uint8_t>& on_crack = scratch_on_crack_;
  std::vector<NodeSum>& sums = scratch_sums_;
  sums.assign(nv, NodeSum{});
  for (uint32_t f = 0; f < faces_.size(); ++f) {
    const auto& fv = faces_[f];
    if (!(need[fv[0]] | need[fv[1]] | need[fv[2]])) continue;
    cache_face(f);
    cached_[f] = 1;
    for (int c = 0; c < 3; ++c)
      if (need[fv[size_t(c)]] && !on_crack[fv[size_t(c)]]) sums[fv[size_t(c)]].add(corner_force_[size_t(f) * 3 + size_t(c)]);
  }
  for (uint32_t v = 0; v < nv; ++v) {
    if (!need[v]) continue;
    const double s = on_crack[v] ? best_separation(v, nullptr, nullptr) : separation(sums[v], v, nullptr);
    wait_[ids_[v]] = s < 0.5 * tau ? 3 : (s < 0.75 * tau ? 1 : 0);
    if (s > tau) {
      above.push_back({s, v});
      if (!inert_[v]) queue.push({s, v});
    } else {
      max_stress = std::max(max_stress, s);
    }
  }
  size_t inserted = 0, splits = 0;
  const size_t cpi = size_t(options_.cracks_per_iteration);
  std::vector<Corner> sector;
  std::vector<uint32_t> tips;
  while (!queue.empty() && inserted < cpi) {
    const Item it = queue.top();
    queue.pop();
    Vec3 opening;
    const double s = best_separation(it.v, &sector, &opening);
    if (!(s > tau) || inert_[it.v]) continue;
    if (s < it.value - 1e-12 * std::fabs(it.value) && !queue.empty() && s < queue.top().value) {
      queue.push({s, it.v});  // it weakened since it was queued: wait its turn
      continue;
    }
    tips.clear();
    const size_t added = crack_at(it.v, s, sector, opening, tips, splits);
    if (added == 0) {
      inert_[it.v] = 1;
      continue;
    }
    inserted += added;
    tips_.erase(ids_[it.v]);  // no longer a tip: its extra stress went into the crack
    for (uint32_t q : tips) {
      const double sq = best_separation(q, nullptr, nullptr);
      if (sq > tau) queue.push({sq, q});
    }
  }
  // Nodes above the threshold count unless cracking them changed nothing (inert: every crack
  // direction lies along an existing crack), so that at rest the largest stress is the threshold's.
  for (const Item& a : above)
    if (!inert_[a.v]) max_stress = std::max(max_stress, a.value);
  split_valid_ = false;
  relax(options_.relaxation_steps);
  last_ = stats(false);
  last_.max_stress = max_stress;
  last_.new_edges = inserted;
  last_.split_edges = splits;
  return last_;
}

// ---- Following the complex's events in place ------------------------------------------------------

// Removes face f (swap with the last face; references to the last are redirected).
void CrackSimulator::remove_face(uint32_t f) {
  const uint32_t last = uint32_t(faces_.size() - 1);
  if (f != last) {
    faces_[f] = faces_[last];
    adj_[f] = adj_[last];
    crack_[f] = crack_[last];
    stress_[f] = stress_[last];
    for (int32_t g : adj_[f])
      if (g >= 0)
        for (int32_t& x : adj_[size_t(g)])
          if (x == int32_t(last)) x = int32_t(f);
    for (uint32_t v : faces_[f])
      if (vface_[v] == int32_t(last)) vface_[v] = int32_t(f);
  }
  faces_.pop_back();
  adj_.pop_back();
  crack_.pop_back();
  stress_.pop_back();
}

// Collapses the edge (a, b) into b, as the complex did: the two triangles on it go, their outer
// neighbours become neighbours (a crack on either merged edge stays), a's other triangles take b.
bool CrackSimulator::collapse_edge(uint32_t a, uint32_t b, CrackTransfer& tr) {
  std::vector<Corner> fa;
  bool closed = false;
  fan(a, fa, closed);
  if (!closed || fa.empty()) return false;
  std::vector<uint32_t> on_edge;
  for (const Corner& c : fa)
    for (uint32_t w : faces_[c.face])
      if (w == b) on_edge.push_back(c.face);
  if (on_edge.size() != 2) return false;
  for (uint32_t f : on_edge) {
    const int e = edge_index(f, a, b);
    if (e < 0) return false;
    if (is_crack(f, e)) {
      ++tr.edges_collapsed;
      tr.length_carried -= norm(sub(prev_[a], prev_[b]));
    }
  }
  // Link the outer neighbours of each removed triangle across the merged edge (x, b).
  for (uint32_t f : on_edge) {
    uint32_t x = 0;
    for (uint32_t w : faces_[f])
      if (w != a && w != b) x = w;
    const int ea = edge_index(f, x, a), eb = edge_index(f, x, b);
    const int32_t na = adj_[f][size_t(ea)], nb = adj_[f][size_t(eb)];
    const bool crack = is_crack(f, ea) || is_crack(f, eb);
    if (is_crack(f, ea) && is_crack(f, eb)) ++tr.edges_collapsed;
    for (int32_t n : {na, nb}) {
      if (n < 0) return false;
      for (int k = 0; k < 3; ++k)
        if (adj_[size_t(n)][size_t(k)] == int32_t(f)) {
          adj_[size_t(n)][size_t(k)] = n == na ? nb : na;
          if (crack) crack_[size_t(n)] |= uint8_t(1u << k);
        }
    }
    if (vface_[x] == int32_t(f)) vface_[x] = na;
    if (vface_[b] == int32_t(f)) vface_[b] = nb;
  }
  for (const Corner& c : fa)
    if (c.face != on_edge[0] && c.face != on_edge[1]) faces_[c.face][c.corner] = b;
  for (const Corner& c : fa)
    if (c.face != on_edge[0] && c.face != on_edge[1]) {
      vface_[b] = int32_t(c.face);
      break;
    }
  vface_[a] = -1;
  index_of_[ids_[a]] = UINT32_MAX;
  tips_.erase(ids_[a]);
  remove_face(std::max(on_edge[0], on_edge[1]));
  remove_face(std::min(on_edge[0], on_edge[1]));
  return true;
}

bool CrackSimulator::follow_events(const std::vector<ComplexEvent>& events, const std::function<Vec3(uint32_t)>& position,
                                   const CrackCoupling& coupling, CrackTransfer* out) {
  CrackTransfer tr;
  // An event that does not fit leaves the surface partly updated; update_surface then rebuilds it
  // (re-applying the events to the crack edges changes nothing twice: split edges are gone, collapsed
  // vertices renamed, and positions are still the old ones).
  auto restore = [&] {
    inert_.assign(pos_.size(), 0);
    prev_.clear();
    return false;
  };
  uint32_t max_id = next_id_;
  for (const ComplexEvent& e : events) max_id = std::max({max_id, e.a + 1, e.b + 1, e.c + 1});
  index_of_.assign(max_id, UINT32_MAX);
  for (uint32_t i = 0; i < ids_.size(); ++i)
    if (vface_[i] >= 0) index_of_[ids_[i]] = i;
  prev_ = pos_;
  for (const auto& e : crack_edges_unsorted()) tr.length_before += norm(sub(pos_[e[0]], pos_[e[1]]));
  tr.length_carried = tr.length_before;
  const size_t faces_before = faces_.size();
  for (const ComplexEvent& e : events) {
    if (e.kind == ComplexEvent::kFreeze) continue;
    const uint32_t la = e.a < index_of_.size() ? index_of_[e.a] : UINT32_MAX;
    const uint32_t lb = e.b < index_of_.size() ? index_of_[e.b] : UINT32_MAX;
    // Events away from the surface (air and wood vertices, edges through the wood) leave it as it is.
    if (la == UINT32_MAX) continue;
    if (lb == UINT32_MAX) {
      if (e.kind == ComplexEvent::kCollapse) return restore();  // a surface vertex into one off it: cannot be
      continue;
    }
    if (e.kind == ComplexEvent::kSplit) {
      std::vector<Corner> fa;
      bool closed = false;
      fan(la, fa, closed);
      int32_t face = -1;
      int edge = -1;
      for (const Corner& c : fa) {
        const int k = edge_index(c.face, la, lb);
        if (k >= 0 && faces_[c.face][size_t(k)] == la) face = int32_t(c.face), edge = k;
      }
      if (face < 0) continue;  // both ends on the surface, the edge through the wood or the air
      if (is_crack(uint32_t(face), edge)) {
        ++tr.edges_split;
        newly_cracked_.push_back(e.c);
      }
      uint32_t m = 0;
      inert_.resize(pos_.size(), 0);
      split_edge(uint32_t(face), edge, e.t, &m, &e.c);
    } else if (e.kind == ComplexEvent::kCollapse) {
      inert_.resize(pos_.size(), 0);
      if (!collapse_edge(la, lb, tr)) return restore();
    }
  }
  // New positions; then drop collapsed vertices.
  for (uint32_t v = 0; v < pos_.size(); ++v)
    if (vface_[v] >= 0) pos_[v] = position(ids_[v]);
  bool dead = false;
  for (int32_t f : vface_) dead |= f < 0;
  if (dead) {
    std::vector<uint32_t> remap(pos_.size(), UINT32_MAX);
    uint32_t n = 0;
    for (uint32_t v = 0; v < pos_.size(); ++v)
      if (vface_[v] >= 0) {
        remap[v] = n;
        pos_[n] = pos_[v];
        prev_[n] = prev_[v];
        ids_[n] = ids_[v];
        vface_[n] = vface_[v];
        ++n;
      }
    pos_.resize(n);
    prev_.resize(n);
    ids_.resize(n);
    vface_.resize(n);
    for (auto& f : faces_)
      for (uint32_t& v : f) v = remap[v];
  }
  inert_.assign(pos_.size(), 0);
  tr.faces_interpolated = faces_.size() > faces_before ? faces_.size() - faces_before : 0;
  tr.faces_carried = faces_.size() - tr.faces_interpolated;
  add_growth_stress(prev_, coupling);
  tr.edges_carried = crack_edges_unsorted().size();
  prev_.clear();
  if (out) *out = tr;
  return true;
}

// The coupling's stress increment for every face from its vertices' positions before (`before`, by
// local index) and now, then the curvature stress, then the projection onto each face's plane.
void CrackSimulator::add_growth_stress(const std::vector<Vec3>& before, const CrackCoupling& coupling) {
  const bool tension_only = coupling.mapping == CrackCoupling::Mapping::kTensionOnly;
  std::vector<Sym3> shape;
  if (coupling.gain > 0) {
    if (coupling.mapping == CrackCoupling::Mapping::kNormalGrowth) shape = face_curvature(false);
    for (uint32_t f = 0; f < faces_.size(); ++f) {
      const auto& v = faces_[f];
      double area = 0;
      const Vec3 nn = face_normal(f, &area);
      if (!(area > 0)) continue;
      const Sym3 inc = growth_increment(before[v[0]], before[v[1]], before[v[2]], f, nn, coupling,
                                        shape.empty() ? nullptr : &shape[f], tension_only);
      for (int k = 0; k < 6; ++k) stress_[f][size_t(k)] += inc[size_t(k)];
    }
  }
  if (coupling.curvature > 0) add_curvature_stress(coupling.curvature);
  for (uint32_t f = 0; f < faces_.size(); ++f) project(f);
}

Sym3 CrackSimulator::growth_increment(const Vec3& p0, const Vec3& p1, const Vec3& p2, uint32_t f, const Vec3& nn,
                                      const CrackCoupling& coupling, const Sym3* shape, bool tension_only) const {
  const auto& v = faces_[f];
  Sym3 inc{0, 0, 0, 0, 0, 0};
  if (shape) {
    const Vec3 b0 = scale(add(add(p0, p1), p2), 1.0 / 3);
    const Vec3 b1 = scale(add(add(pos_[v[0]], pos_[v[1]]), pos_[v[2]]), 1.0 / 3);
    const double dn = dot(sub(b1, b0), nn);
    for (int k = 0; k < 6; ++k) inc[size_t(k)] = coupling.gain * dn * (*shape)[size_t(k)];
    return inc;
  }
  const Vec3 d1 = sub(p1, p0), d2 = sub(p2, p0);
  const Vec3 n0 = normalized(cross(d1, d2));
  const Vec3 u0 = normalized(d1), w0 = cross(n0, u0);
  const Vec3 e1 = sub(pos_[v[1]], pos_[v[0]]), e2 = sub(pos_[v[2]], pos_[v[0]]);
  const Vec3 u1 = normalized(e1), w1 = cross(nn, u1);
  // Edge matrices in each frame; F maps the old frame's coordinates to the new frame's.
  const double a11 = dot(d1, u0), a21 = dot(d1, w0), a12 = dot(d2, u0), a22 = dot(d2, w0);
  const double b11 = dot(e1, u1), b21 = dot(e1, w1), b12 = dot(e2, u1), b22 = dot(e2, w1);
  const double det_a = a11 * a22 - a12 * a21, det_b = b11 * b22 - b12 * b21;
  if (!(std::fabs(det_a) > 1e-30 && std::fabs(det_b) > 1e-30)) return inc;
  // F^-1 = A B^-1; the spatial small strain is sym(I - F^-1).
  const double i11 = b22 / det_b, i12 = -b12 / det_b, i21 = -b21 / det_b, i22 = b11 / det_b;
  const double g11 = a11 * i11 + a12 * i21, g12 = a11 * i12 + a12 * i22;
  const double g21 = a21 * i11 + a22 * i21, g22 = a21 * i12 + a22 * i22;
  const double s11 = 1 - g11, s22 = 1 - g22, s12 = -0.5 * (g12 + g21);
  Sym3 E{0, 0, 0, 0, 0, 0};
  add_outer(E, u1, s11);
  add_outer(E, w1, s22);
  add_sym_outer(E, scale(u1, 2 * s12), w1);
  return map_strain(E, nn, tension_only, coupling.gain);
}

// ---- Queries --------------------------------------------------------------------------------------

Mesh CrackSimulator::surface() const {
  Mesh m;
  m.positions.resize(pos_.size() * 3);
  for (size_t i = 0; i < pos_.size(); ++i)
    for (int k = 0; k < 3; ++k) m.positions[3 * i + size_t(k)] = float(pos_[i][size_t(k)]);
  m.triangles.reserve(faces_.size() * 3);
  for (const auto& f : faces_) m.triangles.insert(m.triangles.end(), f.begin(), f.end());
  return m;
}

std::vector<std::array<uint32_t, 2>> CrackSimulator::crack_edges() const {
  std::vector<std::array<uint32_t, 2>> out = crack_edges_unsorted();
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::array<uint32_t, 2>> CrackSimulator::crack_edges_unsorted() const {
  std::vector<std::array<uint32_t, 2>> out;
  for (uint32_t f = 0; f < faces_.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      if (!is_crack(f, k)) continue;
      const int32_t g = adj_[f][size_t(k)];
      if (g >= 0 && uint32_t(g) < f) continue;  // once per edge
      uint32_t a = faces_[f][size_t(k)], b = faces_[f][size_t((k + 1) % 3)];
      if (a > b) std::swap(a, b);
      out.push_back({a, b});
    }
  return out;
}

std::vector<std::array<uint32_t, 2>> CrackSimulator::crack_edge_ids() const {
  std::vector<std::array<uint32_t, 2>> out = crack_edges();
  for (auto& e : out) {
    e = {ids_[e[0]], ids_[e[1]]};
    if (e[0] > e[1]) std::swap(e[0], e[1]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<uint32_t> CrackSimulator::crack_vertex_ids() const {
  std::vector<uint32_t> out;
  for (const auto& e : crack_edges()) out.push_back(ids_[e[0]]), out.push_back(ids_[e[1]]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

CrackStats CrackSimulator::stats() const { return stats(true); }

CrackStats CrackSimulator::stats(bool separation) const {
  CrackStats st;
  const auto edges = crack_edges_unsorted();
  st.crack_edges = edges.size();
  UnionFind uf(pos_.size());
  std::vector<uint8_t> on(pos_.size(), 0);
  for (const auto& e : edges) {
    uf.unite(e[0], e[1]);
    on[e[0]] = on[e[1]] = 1;
    st.crack_length += norm(sub(pos_[e[0]], pos_[e[1]]));
  }
  for (uint32_t v = 0; v < pos_.size(); ++v)
    if (on[v] && uf.find(v) == v) ++st.crack_components;
  for (uint32_t f = 0; f < faces_.size(); ++f) {
    double a = 0;
    face_normal(f, &a);
    st.total_stress += a * frobenius(stress_[f]);
  }
  if (separation)
    for (uint32_t v = 0; v < pos_.size(); ++v)
      if (vface_[v] >= 0 && !(v < inert_.size() && inert_[v])) st.max_stress = std::max(st.max_stress, best_separation(v, nullptr, nullptr));
  st.new_edges = last_.new_edges;
  st.split_edges = last_.split_edges;
  return st;
}

// ---- Following the growth complex -----------------------------------------------------------------

CrackTransfer CrackSimulator::update_surface(const Mesh& surface, const std::vector<uint32_t>& vertex_ids,
                                             const std::vector<ComplexEvent>& events, const CrackCoupling& coupling) {
  if (!(coupling.gain >= 0) || !std::isfinite(coupling.gain)) throw Error("cracks: the growth stress gain must be >= 0");
  if (!(coupling.curvature >= 0) || !std::isfinite(coupling.curvature)) throw Error("cracks: the curvature weight must be >= 0");
  if (vertex_ids.size() != surface.vertex_count()) throw Error("cracks: one vertex id per vertex is needed");
  CrackTransfer tr;
  // The old state, by persistent id (ids are the complex's vertex indices: dense enough for a table).
  uint32_t max_id = 0;
  for (uint32_t id : ids_) max_id = std::max(max_id, id);
  for (uint32_t id : vertex_ids) max_id = std::max(max_id, id);
  if (max_id > 500000000u) throw Error("cracks: vertex ids are too large");
  std::vector<uint32_t> old_of(size_t(max_id) + 1, UINT32_MAX);
  for (uint32_t i = 0; i < ids_.size(); ++i) old_of[ids_[i]] = i;
  const std::vector<uint32_t> old_ids = ids_;
  const std::vector<Vec3> old_pos = pos_;
  const std::vector<std::array<uint32_t, 3>> old_faces = faces_;
  const std::vector<Sym3> old_stress = stress_;
  // Crack edges by id, each with its origin (index among the old edges) through splits and collapses.
  const auto old_edges = crack_edges();
  std::unordered_map<uint64_t, uint32_t> cracks;
  std::vector<double> origin_length(old_edges.size());
  for (uint32_t i = 0; i < old_edges.size(); ++i) {
    cracks[pair_key(ids_[old_edges[i][0]], ids_[old_edges[i][1]])] = i;
    origin_length[i] = norm(sub(pos_[old_edges[i][0]], pos_[old_edges[i][1]]));
    tr.length_before += origin_length[i];
  }
  std::unordered_map<uint32_t, std::array<uint32_t, 2>> split_parent;
  for (const ComplexEvent& e : events) {
    if (e.kind == ComplexEvent::kSplit) {
      split_parent[e.c] = {e.a, e.b};
      auto it = cracks.find(pair_key(e.a, e.b));
      if (it != cracks.end()) {
        const uint32_t o = it->second;
        cracks.erase(it);
        cracks[pair_key(e.a, e.c)] = o;
        cracks[pair_key(e.c, e.b)] = o;
        ++tr.edges_split;
        newly_cracked_.push_back(e.c);
      }
    } else if (e.kind == ComplexEvent::kCollapse) {
      std::vector<std::pair<uint64_t, uint32_t>> moved;
      for (auto it = cracks.begin(); it != cracks.end();) {
        const uint32_t x = uint32_t(it->first >> 32), y = uint32_t(it->first & 0xffffffffu);
        if (x != e.a && y != e.a) {
          ++it;
          continue;
        }
        const uint32_t other = x == e.a ? y : x;
        if (other != e.b) moved.push_back({pair_key(e.b, other), it->second});
        else ++tr.edges_collapsed;
        it = cracks.erase(it);
      }
      for (const auto& m : moved) cracks.emplace(m.first, m.second);
    }
  }
  // The new surface.
  check_consistent(surface);
  load(surface, vertex_ids);
  build_adjacency(false);  // the complex's interface is a closed manifold (its invariant)
  // Old faces around each old vertex (to find predecessors and to interpolate).
  std::vector<uint32_t> vstart(old_pos.size() + 1, 0), vlist;
  for (const auto& f : old_faces)
    for (uint32_t v : f) ++vstart[v + 1];
  for (size_t i = 0; i < old_pos.size(); ++i) vstart[i + 1] += vstart[i];
  vlist.resize(vstart.back());
  {
    std::vector<uint32_t> fill(vstart.begin(), vstart.end() - 1);
    for (uint32_t f = 0; f < old_faces.size(); ++f)
      for (uint32_t v : old_faces[f]) vlist[fill[v]++] = f;
  }
  auto old_vertices_of = [&](uint32_t id, std::vector<uint32_t>& out) {
    std::vector<uint32_t> todo{id};
    for (size_t guard = 0; !todo.empty() && guard < 64; ++guard) {
      const uint32_t x = todo.back();
      todo.pop_back();
      if (x < old_of.size() && old_of[x] != UINT32_MAX) {
        out.push_back(old_of[x]);
        continue;
      }
      auto sp = split_parent.find(x);
      if (sp != split_parent.end()) todo.push_back(sp->second[0]), todo.push_back(sp->second[1]);
    }
  };
  const bool tension_only = coupling.mapping == CrackCoupling::Mapping::kTensionOnly;
  std::vector<Sym3> shape;  // signed curvature tensors of the new faces (normal-growth mapping)
  std::vector<uint8_t> known(faces_.size(), 0);
  std::vector<uint32_t> olds;
  // The old face with the same three vertex ids, or UINT32_MAX.
  auto predecessor = [&](uint32_t a, uint32_t b, uint32_t c) {
    if (a >= old_of.size() || old_of[a] == UINT32_MAX) return UINT32_MAX;
    const uint32_t oa = old_of[a];
    for (uint32_t i = vstart[oa]; i < vstart[oa + 1]; ++i) {
      const auto& t = old_faces[vlist[i]];
      bool hb = false, hc = false;
      for (uint32_t w : t) hb |= old_ids[w] == b, hc |= old_ids[w] == c;
      if (hb && hc) return vlist[i];
    }
    return UINT32_MAX;
  };
  for (uint32_t f = 0; f < faces_.size(); ++f) {
    const auto& v = faces_[f];
    const uint32_t of = predecessor(ids_[v[0]], ids_[v[1]], ids_[v[2]]);
    double area = 0;
    const Vec3 nn = face_normal(f, &area);
    if (of != UINT32_MAX) {
      stress_[f] = old_stress[of];
      known[f] = 1;
      ++tr.faces_carried;
      // The growth increment from the motion of this triangle since the last step.
      if (coupling.gain > 0 && area > 0) {
        Vec3 P0[3];
        for (int k = 0; k < 3; ++k) P0[k] = old_pos[old_of[ids_[v[size_t(k)]]]];
        const bool normal_growth = coupling.mapping == CrackCoupling::Mapping::kNormalGrowth;
        if (normal_growth && shape.empty()) shape = face_curvature(false);
        const Sym3 inc = growth_increment(P0[0], P0[1], P0[2], f, nn, coupling, normal_growth ? &shape[f] : nullptr, tension_only);
        for (int k = 0; k < 6; ++k) stress_[f][size_t(k)] += inc[size_t(k)];
      }
    } else {
      // No predecessor: the area-weighted stress of the old faces at this face's vertices (or at the
      // vertices they were split from).
      olds.clear();
      for (uint32_t w : v) old_vertices_of(ids_[w], olds);
      std::sort(olds.begin(), olds.end());
      olds.erase(std::unique(olds.begin(), olds.end()), olds.end());
      Sym3 acc{0, 0, 0, 0, 0, 0};
      double wsum = 0;
      std::vector<uint32_t> seen;
      for (uint32_t ov : olds)
        for (uint32_t i = vstart[ov]; i < vstart[ov + 1]; ++i) {
          const uint32_t near = vlist[i];
          if (std::find(seen.begin(), seen.end(), near) != seen.end()) continue;
          seen.push_back(near);
          const auto& ofv = old_faces[near];
          const double oa = 0.5 * norm(cross(sub(old_pos[ofv[1]], old_pos[ofv[0]]), sub(old_pos[ofv[2]], old_pos[ofv[0]])));
          for (int k = 0; k < 6; ++k) acc[size_t(k)] += oa * old_stress[near][size_t(k)];
          wsum += oa;
        }
      if (wsum > 0) {
        for (int k = 0; k < 6; ++k) stress_[f][size_t(k)] = acc[size_t(k)] / wsum;
        known[f] = 1;
      }
      ++tr.faces_interpolated;
    }
  }
  // Faces still without stress take their known neighbours' mean (a few rounds).
  for (int round = 0; round < 8; ++round) {
    bool any = false;
    for (uint32_t f = 0; f < faces_.size(); ++f) {
      if (known[f]) continue;
      Sym3 acc{0, 0, 0, 0, 0, 0};
      int cnt = 0;
      for (int32_t g : adj_[f])
        if (g >= 0 && known[size_t(g)] == 1) {
          for (int k = 0; k < 6; ++k) acc[size_t(k)] += stress_[size_t(g)][size_t(k)];
          ++cnt;
        }
      if (cnt) {
        for (int k = 0; k < 6; ++k) stress_[f][size_t(k)] = acc[size_t(k)] / cnt;
        known[f] = 2;
        any = true;
      }
    }
    for (auto& k : known)
      if (k == 2) k = 1;
    if (!any) break;
  }
  if (coupling.curvature > 0) add_curvature_stress(coupling.curvature);
  for (uint32_t f = 0; f < faces_.size(); ++f) project(f);
  // Crack edges onto the new surface.
  std::vector<uint8_t> carried(old_edges.size(), 0);
  size_t found = 0;
  std::vector<uint8_t> on_crack(pos_.size(), 0);  // only edges between two crack vertices are looked up
  {
    std::vector<uint8_t> id_on(old_of.size(), 0);
    for (const auto& kv : cracks) {
      const uint32_t x = uint32_t(kv.first >> 32), y = uint32_t(kv.first & 0xffffffffu);
      if (x < id_on.size()) id_on[x] = 1;
      if (y < id_on.size()) id_on[y] = 1;
    }
    for (uint32_t v = 0; v < pos_.size(); ++v) on_crack[v] = ids_[v] < id_on.size() && id_on[ids_[v]];
  }
  for (uint32_t f = 0; f < faces_.size() && !cracks.empty(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = faces_[f][size_t(k)], b = faces_[f][size_t((k + 1) % 3)];
      if (!on_crack[a] || !on_crack[b]) continue;
      auto it = cracks.find(pair_key(ids_[a], ids_[b]));
      if (it == cracks.end()) continue;
      crack_[f] |= uint8_t(1u << k);
      const int32_t g = adj_[f][size_t(k)];
      if (g < 0 || uint32_t(g) > f) {
        ++found;
        carried[it->second] = 1;
      }
    }
  tr.edges_lost = cracks.size() > found ? cracks.size() - found : 0;
  for (size_t i = 0; i < carried.size(); ++i)
    if (carried[i]) tr.length_carried += origin_length[i];
  tr.edges_carried = found;
  return tr;
}

std::vector<std::vector<uint32_t>> crack_polylines(const std::vector<std::array<uint32_t, 2>>& edges) {
  std::unordered_map<uint32_t, std::vector<uint32_t>> nb;
  for (uint32_t i = 0; i < edges.size(); ++i) nb[edges[i][0]].push_back(i), nb[edges[i][1]].push_back(i);
  std::vector<uint8_t> used(edges.size(), 0);
  std::vector<std::vector<uint32_t>> out;
  auto walk = [&](uint32_t start, uint32_t e0) {
    std::vector<uint32_t> line{start};
    uint32_t v = start, e = e0;
    while (true) {
      used[e] = 1;
      v = edges[e][0] == v ? edges[e][1] : edges[e][0];
      line.push_back(v);
      const auto& ne = nb[v];
      if (ne.size() != 2) break;  // an end or a junction
      const uint32_t next = used[ne[0]] ? ne[1] : ne[0];
      if (used[next]) break;  // a loop closed
      e = next;
    }
    out.push_back(std::move(line));
  };
  // Start at ends and junctions first, then the remaining loops. Sorted for determinism.
  std::vector<uint32_t> verts;
  for (const auto& kv : nb) verts.push_back(kv.first);
  std::sort(verts.begin(), verts.end());
  for (uint32_t v : verts)
    if (nb[v].size() != 2)
      for (uint32_t e : nb[v])
        if (!used[e]) walk(v, e);
  for (uint32_t i = 0; i < edges.size(); ++i)
    if (!used[i]) walk(edges[i][0], i);
  return out;
}

double crack_length_matched(const std::vector<std::vector<Vec3>>& before, const std::vector<std::vector<Vec3>>& after,
                            double tolerance) {
  if (!(tolerance > 0) || !std::isfinite(tolerance)) throw Error("cracks: the matching tolerance must be > 0");
  std::vector<std::array<SegmentTree::Point, 2>> segments;
  for (const auto& line : after)
    for (size_t i = 0; i + 1 < line.size(); ++i) segments.push_back({line[i], line[i + 1]});
  const SegmentTree tree(segments);
  double total = 0, matched = 0;
  for (const auto& line : before)
    for (size_t i = 0; i + 1 < line.size(); ++i) {
      const Vec3 d = sub(line[i + 1], line[i]);
      const double len = norm(d);
      if (!(len > 0)) continue;
      total += len;
      const int n = int(std::ceil(len / (0.5 * tolerance)));
      for (int k = 0; k < n; ++k) {
        const Vec3 q = add(line[i], scale(d, (k + 0.5) / n));
        if (tree.distance(q) <= tolerance) matched += len / n;
      }
    }
  return total > 0 ? matched / total : 1.0;
}

}  // namespace formwerk::growth
