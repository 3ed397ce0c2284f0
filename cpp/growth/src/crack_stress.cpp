// Bark cracking (thesis Sec. 6.5), the stress model: the separation tensor of O'Brien and Hodgins at
// a node, initial stress (species patterns, painted strokes, curvature) and relaxation towards the
// elastic equilibrium. See cracks.h and crack_state.h.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "crack_state.h"
#include "geometry.h"
#include "stress.h"

namespace formwerk::growth {

// Separation stress of one node (the sector's fan) and the crack opening direction (unit).
// The tensile and compressive parts of face f's stress (the split of Sec. "Separation tensor").
std::pair<Sym3, Sym3> CrackSimulator::State::plus_scratch(uint32_t f) const {
  Sym3 plus, minus;
  split_tensile(stress_[f], face_normal(f, nullptr), plus, minus);
  return {plus, minus};
}

// Corner c of face f: the tensile and compressive forces on its vertex, f = -sigma (n x e) / 2 (e the
// opposite edge; grad(phi) = n x e / 2A), and the opposite edge's length.
void CrackSimulator::State::corner_forces(uint32_t f, int c, const std::pair<Sym3, Sym3>& parts, CornerForce& out) const {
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

void CrackSimulator::State::cache_face(uint32_t f) {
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
void CrackSimulator::State::NodeSum::add(const CornerForce& cf) {
  link += cf.link;
  if (!cf.valid) return;
  add_to(Fp, cf.fp);
  add_to(Fm, cf.fm);
  add_m(sum, cf.fp, 1);
  add_m(sum, cf.fm, -1);
}

double CrackSimulator::State::separation(const std::vector<Corner>& sector, Vec3* opening) const {
  const uint32_t vertex = sector.empty() ? 0 : faces_[sector[0].face][sector[0].corner];
  NodeSum node;
  for (const Corner& c : sector) {
    if (split_valid_) {
      if (!cached_[c.face]) {
        const_cast<State*>(this)->cache_face(c.face);
        const_cast<State*>(this)->cached_[c.face] = 1;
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

double CrackSimulator::State::separation(const NodeSum& node, uint32_t vertex, Vec3* opening) const {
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

double CrackSimulator::State::best_separation(uint32_t v, std::vector<Corner>* sector, Vec3* opening) const {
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

std::vector<double> CrackSimulator::State::separation_stress() const {
  std::vector<double> out(pos_.size(), 0);
  for (uint32_t v = 0; v < pos_.size(); ++v)
    if (vface_[v] >= 0) out[v] = std::max(0.0, best_separation(v, nullptr, nullptr));
  return out;
}

// ---- Initial stress -------------------------------------------------------------------------------

void CrackSimulator::State::set_face_stress(size_t face, const Sym3& s) {
  std::fill(wait_.begin(), wait_.end(), uint8_t(0));
  if (face >= faces_.size()) throw Error("cracks: face index out of range");
  for (double x : s)
    if (!std::isfinite(x)) throw Error("cracks: a stress value is not finite");
  stress_[face] = s;
  project(uint32_t(face));
}

void CrackSimulator::State::apply_pattern(const StressPatternOptions& p) {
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

void CrackSimulator::State::apply_strokes(const std::vector<StressStroke>& strokes) {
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

std::vector<Sym3> CrackSimulator::State::face_curvature(bool absolute) const {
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

void CrackSimulator::State::add_curvature_stress(double weight) {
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

void CrackSimulator::State::relax(int steps) {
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

}  // namespace formwerk::growth
