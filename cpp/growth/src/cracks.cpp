// Bark cracking (thesis Sec. 6.5): the crack model's surface (construction, adjacency, the fans of
// triangles around a vertex that make its nodes), its queries and stats, and the public face that
// forwards to the state. The other parts are listed in crack_state.h; the model is described in cracks.h.
#include "formwerk/growth/cracks.h"
#include "formwerk/growth/options.h"

#include <algorithm>
#include <numeric>
#include <utility>

#include "formwerk/core/error.h"
#include "formwerk/core/union_find.h"
#include "crack_state.h"
#include "geometry.h"
#include "stress.h"

namespace formwerk::growth {

namespace {

// The options the faces offer are checked against their schema (growth/options.cpp); this is the rest.
void check_options(const CrackOptions& o) {
  check_crack_options(o);
  if (!(o.relaxation_rate > 0 && o.relaxation_rate <= 1)) throw Error("cracks: the relaxation rate must be in (0, 1]");
}

}  // namespace

// ---- Construction ---------------------------------------------------------------------------------

CrackSimulator::State::State(const Mesh& surface, const CrackOptions& options, std::vector<uint32_t> vertex_ids)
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
    for (int k = 0; k < 3; ++k) sum += norm(sub(pos_[f[size_t(k)]], pos_[f[size_t((k + 1) % 3)]])), ++cnt;
  mean_edge_ = cnt ? std::max(1e-12, sum / double(cnt)) : 1;
}

// Positions, ids and triangles from the mesh; no stress, no cracks.
void CrackSimulator::State::load(const Mesh& surface, std::vector<uint32_t> vertex_ids) {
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

void CrackSimulator::State::set_options(const CrackOptions& options) {
  check_options(options);
  options_ = options;
}

void CrackSimulator::State::build_adjacency(bool check_fans) {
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

Vec3 CrackSimulator::State::face_normal(uint32_t f, double* area) const {
  const Vec3& a = pos_[faces_[f][0]];
  const Vec3 n = cross(sub(pos_[faces_[f][1]], a), sub(pos_[faces_[f][2]], a));
  const double l = norm(n);
  if (area) *area = 0.5 * l;
  return l > 0 ? scale(n, 1 / l) : Vec3{0, 0, 0};
}

void CrackSimulator::State::project(uint32_t f) {
  const Vec3 n = face_normal(f, nullptr);
  stress_[f] = project_sym(stress_[f], n);
}

int CrackSimulator::State::edge_index(uint32_t f, uint32_t a, uint32_t b) const {
  for (int k = 0; k < 3; ++k) {
    const uint32_t x = faces_[f][size_t(k)], y = faces_[f][size_t((k + 1) % 3)];
    if ((x == a && y == b) || (x == b && y == a)) return k;
  }
  return -1;
}

void CrackSimulator::State::set_crack(uint32_t f, int e) {
  crack_[f] |= uint8_t(1u << e);
  const int32_t g = adj_[f][size_t(e)];
  if (g >= 0) {
    const int j = edge_index(uint32_t(g), faces_[f][size_t(e)], faces_[f][size_t((e + 1) % 3)]);
    if (j >= 0) crack_[size_t(g)] |= uint8_t(1u << j);
  }
}

// The faces around v in order (each step crosses the edge from v to the corner's next vertex), as one
// list: for an open fan it starts at a boundary.
void CrackSimulator::State::fan(uint32_t v, std::vector<Corner>& out, bool& closed) const {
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

void CrackSimulator::State::sectors(uint32_t v, std::vector<std::vector<Corner>>& out) const {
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

// ---- Queries --------------------------------------------------------------------------------------

Mesh CrackSimulator::State::surface() const {
  Mesh m;
  m.positions.resize(pos_.size() * 3);
  for (size_t i = 0; i < pos_.size(); ++i)
    for (int k = 0; k < 3; ++k) m.positions[3 * i + size_t(k)] = float(pos_[i][size_t(k)]);
  m.triangles.reserve(faces_.size() * 3);
  for (const auto& f : faces_) m.triangles.insert(m.triangles.end(), f.begin(), f.end());
  return m;
}

std::vector<std::array<uint32_t, 2>> CrackSimulator::State::crack_edges() const {
  std::vector<std::array<uint32_t, 2>> out = crack_edges_unsorted();
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::array<uint32_t, 2>> CrackSimulator::State::crack_edges_unsorted() const {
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

std::vector<std::array<uint32_t, 2>> CrackSimulator::State::crack_edge_ids() const {
  std::vector<std::array<uint32_t, 2>> out = crack_edges();
  for (auto& e : out) {
    e = {ids_[e[0]], ids_[e[1]]};
    if (e[0] > e[1]) std::swap(e[0], e[1]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<uint32_t> CrackSimulator::State::crack_vertex_ids() const {
  std::vector<uint32_t> out;
  for (const auto& e : crack_edges()) out.push_back(ids_[e[0]]), out.push_back(ids_[e[1]]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

CrackStats CrackSimulator::State::stats(bool separation) const {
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

// ---- The public face: CrackSimulator forwards to its state -----------------------------------------

CrackSimulator::CrackSimulator(const Mesh& surface, const CrackOptions& options, std::vector<uint32_t> vertex_ids)
    : s_(std::make_unique<State>(surface, options, std::move(vertex_ids))) {}
CrackSimulator::~CrackSimulator() = default;
CrackSimulator::CrackSimulator(CrackSimulator&&) noexcept = default;
CrackSimulator& CrackSimulator::operator=(CrackSimulator&&) noexcept = default;

const CrackOptions& CrackSimulator::options() const { return s_->options_; }
void CrackSimulator::set_options(const CrackOptions& options) { s_->set_options(options); }
void CrackSimulator::apply_pattern(const StressPatternOptions& pattern) { s_->apply_pattern(pattern); }
void CrackSimulator::apply_strokes(const std::vector<StressStroke>& strokes) { s_->apply_strokes(strokes); }
void CrackSimulator::add_curvature_stress(double weight) { s_->add_curvature_stress(weight); }
void CrackSimulator::set_face_stress(size_t face, const Sym3& stress) { s_->set_face_stress(face, stress); }
const Sym3& CrackSimulator::face_stress(size_t face) const { return s_->stress_[face]; }
CrackStats CrackSimulator::iterate() { return s_->iterate(); }
void CrackSimulator::relax(int steps) { s_->relax(steps); }
void CrackSimulator::set_edge_splitter(EdgeSplitter splitter) { s_->splitter_ = std::move(splitter); }
CrackTransfer CrackSimulator::update_surface(const Mesh& surface, const std::vector<uint32_t>& vertex_ids,
                                             const std::vector<ComplexEvent>& events, const CrackCoupling& coupling) {
  return s_->update_surface(surface, vertex_ids, events, coupling);
}
bool CrackSimulator::follow_events(const std::vector<ComplexEvent>& events, const std::function<Vec3(uint32_t)>& position,
                                   const CrackCoupling& coupling, CrackTransfer* transfer) {
  return s_->follow_events(events, position, coupling, transfer);
}
Mesh CrackSimulator::surface() const { return s_->surface(); }
const std::vector<uint32_t>& CrackSimulator::vertex_ids() const { return s_->ids_; }
size_t CrackSimulator::face_count() const { return s_->faces_.size(); }
std::vector<std::array<uint32_t, 2>> CrackSimulator::crack_edges() const { return s_->crack_edges(); }
std::vector<std::array<uint32_t, 2>> CrackSimulator::crack_edge_ids() const { return s_->crack_edge_ids(); }
std::vector<uint32_t> CrackSimulator::crack_vertex_ids() const { return s_->crack_vertex_ids(); }
std::vector<uint32_t> CrackSimulator::take_new_crack_vertex_ids() { return std::exchange(s_->newly_cracked_, {}); }
std::vector<double> CrackSimulator::separation_stress() const { return s_->separation_stress(); }
CrackStats CrackSimulator::stats() const { return s_->stats(true); }
double CrackSimulator::mean_edge_length() const { return s_->mean_edge_; }

}  // namespace formwerk::growth
