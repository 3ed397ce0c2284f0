// Bark cracking (thesis Sec. 6.5), crack insertion: a failing node cracks perpendicular to its
// opening direction, the new crack edge snapping onto an existing edge or splitting the crossed one,
// stress added at the new tips; one iteration cracks the most stressed nodes first. See cracks.h.
#include <algorithm>
#include <cmath>
#include <queue>

#include "crack_state.h"
#include "geometry.h"
#include "stress.h"

namespace formwerk::growth {

// ---- Cracking -------------------------------------------------------------------------------------

// Splits edge `edge` of `face` at parameter t (from its first to its second vertex): both triangles
// on the edge become two each; the children keep the parent's stress; crack bits are kept.
bool CrackSimulator::State::split_edge(uint32_t f1, int k, double t, uint32_t* new_vertex, const uint32_t* given_id) {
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

void CrackSimulator::State::wake(uint32_t v) {
  if (v < ids_.size() && ids_[v] < wait_.size()) wait_[ids_[v]] = 0;
}

void CrackSimulator::State::add_tip_stress(uint32_t v, const Vec3& opening, double amount) {
  if (!(amount > 0)) return;
  Sym3& t = tips_[ids_[v]];
  add_outer(t, opening, amount);
}

// Cracks the node (v, sector) along the plane through v with normal `opening`: one new crack edge in
// each of the two directions that lie inside the sector, snapped onto an existing edge or splitting the
// edge it crosses. Returns the number of new crack edges; `tips` receives the far ends of the new edges.
size_t CrackSimulator::State::crack_at(uint32_t v, double value, const std::vector<Corner>& sector, const Vec3& opening,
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
void CrackSimulator::State::mark_crack_vertices(std::vector<uint8_t>& out) const {
  out.assign(pos_.size(), 0);
  for (uint32_t f = 0; f < faces_.size(); ++f) {
    if (!crack_[f]) continue;
    for (int k = 0; k < 3; ++k)
      if (is_crack(f, k)) out[faces_[f][size_t(k)]] = out[faces_[f][size_t((k + 1) % 3)]] = 1;
  }
}

CrackStats CrackSimulator::State::iterate() {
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

}  // namespace formwerk::growth
