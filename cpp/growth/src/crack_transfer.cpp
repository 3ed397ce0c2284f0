// Bark cracking (thesis Sec. 6.5) on the growing surface: stress and cracks follow the growth
// complex's remeshing, in place from its event log (splits and collapses) or by a rebuild that finds
// faces and crack edges again by persistent vertex ids; growth adds stress through the coupling.
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "formwerk/core/error.h"
#include "crack_state.h"
#include "geometry.h"
#include "stress.h"

namespace formwerk::growth {

// ---- Following the complex's events in place ------------------------------------------------------

// Removes face f (swap with the last face; references to the last are redirected).
void CrackSimulator::State::remove_face(uint32_t f) {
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
bool CrackSimulator::State::collapse_edge(uint32_t a, uint32_t b, CrackTransfer& tr) {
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

bool CrackSimulator::State::follow_events(const std::vector<ComplexEvent>& events, const std::function<Vec3(uint32_t)>& position,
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
void CrackSimulator::State::add_growth_stress(const std::vector<Vec3>& before, const CrackCoupling& coupling) {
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

Sym3 CrackSimulator::State::growth_increment(const Vec3& p0, const Vec3& p1, const Vec3& p2, uint32_t f, const Vec3& nn,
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

// ---- Following the growth complex -----------------------------------------------------------------

// The surface before a rebuild, by persistent id, with the old faces around each old vertex (to find
// predecessors and to interpolate).
struct CrackSimulator::State::OldSurface {
  std::vector<uint32_t> old_of;  // by id: the old local index, or UINT32_MAX
  std::vector<uint32_t> ids;
  std::vector<Vec3> pos;
  std::vector<std::array<uint32_t, 3>> faces;
  std::vector<Sym3> stress;
  std::vector<uint32_t> vstart, vlist;  // the faces around old vertex v: vlist[vstart[v] .. vstart[v + 1])
  std::unordered_map<uint32_t, std::array<uint32_t, 2>> split_parent;  // new vertex id -> the edge it split

  OldSurface(const State& s, uint32_t max_id) : old_of(size_t(max_id) + 1, UINT32_MAX), ids(s.ids_), pos(s.pos_), faces(s.faces_), stress(s.stress_) {
    for (uint32_t i = 0; i < ids.size(); ++i) old_of[ids[i]] = i;
    vstart.assign(pos.size() + 1, 0);
    for (const auto& f : faces)
      for (uint32_t v : f) ++vstart[v + 1];
    for (size_t i = 0; i < pos.size(); ++i) vstart[i + 1] += vstart[i];
    vlist.resize(vstart.back());
    std::vector<uint32_t> fill(vstart.begin(), vstart.end() - 1);
    for (uint32_t f = 0; f < faces.size(); ++f)
      for (uint32_t v : faces[f]) vlist[fill[v]++] = f;
  }
  bool has(uint32_t id) const { return id < old_of.size() && old_of[id] != UINT32_MAX; }
  // The old vertices of an id: itself, or the ends of the edges it was split from.
  void vertices_of(uint32_t id, std::vector<uint32_t>& out) const {
    std::vector<uint32_t> todo{id};
    for (size_t guard = 0; !todo.empty() && guard < 64; ++guard) {
      const uint32_t x = todo.back();
      todo.pop_back();
      if (has(x)) {
        out.push_back(old_of[x]);
        continue;
      }
      auto sp = split_parent.find(x);
      if (sp != split_parent.end()) todo.push_back(sp->second[0]), todo.push_back(sp->second[1]);
    }
  }
  // The old face with the same three vertex ids, or UINT32_MAX.
  uint32_t predecessor(uint32_t a, uint32_t b, uint32_t c) const {
    if (!has(a)) return UINT32_MAX;
    const uint32_t oa = old_of[a];
    for (uint32_t i = vstart[oa]; i < vstart[oa + 1]; ++i) {
      const auto& t = faces[vlist[i]];
      bool hb = false, hc = false;
      for (uint32_t w : t) hb |= ids[w] == b, hc |= ids[w] == c;
      if (hb && hc) return vlist[i];
    }
    return UINT32_MAX;
  }
  // The area-weighted stress of the old faces around the given old vertices; false without area.
  bool mean_stress(const std::vector<uint32_t>& olds, Sym3& out) const {
    Sym3 acc{0, 0, 0, 0, 0, 0};
    double wsum = 0;
    std::vector<uint32_t> seen;
    for (uint32_t ov : olds)
      for (uint32_t i = vstart[ov]; i < vstart[ov + 1]; ++i) {
        const uint32_t near = vlist[i];
        if (std::find(seen.begin(), seen.end(), near) != seen.end()) continue;
        seen.push_back(near);
        const auto& ofv = faces[near];
        const double oa = 0.5 * norm(cross(sub(pos[ofv[1]], pos[ofv[0]]), sub(pos[ofv[2]], pos[ofv[0]])));
        for (int k = 0; k < 6; ++k) acc[size_t(k)] += oa * stress[near][size_t(k)];
        wsum += oa;
      }
    if (!(wsum > 0)) return false;
    for (int k = 0; k < 6; ++k) out[size_t(k)] = acc[size_t(k)] / wsum;
    return true;
  }
};

CrackSimulator::State::CrackIds CrackSimulator::State::crack_ids(const std::vector<ComplexEvent>& events, OldSurface& old,
                                                                 CrackTransfer& tr) {
  CrackIds c;
  const auto old_edges = crack_edges();
  c.origin_length.resize(old_edges.size());
  for (uint32_t i = 0; i < old_edges.size(); ++i) {
    c.by_pair[pair_key(ids_[old_edges[i][0]], ids_[old_edges[i][1]])] = i;
    c.origin_length[i] = norm(sub(pos_[old_edges[i][0]], pos_[old_edges[i][1]]));
    tr.length_before += c.origin_length[i];
  }
  for (const ComplexEvent& e : events) {
    if (e.kind == ComplexEvent::kSplit) {
      old.split_parent[e.c] = {e.a, e.b};
      auto it = c.by_pair.find(pair_key(e.a, e.b));
      if (it != c.by_pair.end()) {
        const uint32_t o = it->second;
        c.by_pair.erase(it);
        c.by_pair[pair_key(e.a, e.c)] = o;
        c.by_pair[pair_key(e.c, e.b)] = o;
        ++tr.edges_split;
        newly_cracked_.push_back(e.c);
      }
    } else if (e.kind == ComplexEvent::kCollapse) {
      std::vector<std::pair<uint64_t, uint32_t>> moved;
      for (auto it = c.by_pair.begin(); it != c.by_pair.end();) {
        const uint32_t x = uint32_t(it->first >> 32), y = uint32_t(it->first & 0xffffffffu);
        if (x != e.a && y != e.a) {
          ++it;
          continue;
        }
        const uint32_t other = x == e.a ? y : x;
        if (other != e.b) moved.push_back({pair_key(e.b, other), it->second});
        else ++tr.edges_collapsed;
        it = c.by_pair.erase(it);
      }
      for (const auto& m : moved) c.by_pair.emplace(m.first, m.second);
    }
  }
  return c;
}

void CrackSimulator::State::carry_stress(const OldSurface& old, const CrackCoupling& coupling, CrackTransfer& tr) {
  const bool tension_only = coupling.mapping == CrackCoupling::Mapping::kTensionOnly;
  std::vector<Sym3> shape;  // signed curvature tensors of the new faces (normal-growth mapping)
  std::vector<uint8_t> known(faces_.size(), 0);
  std::vector<uint32_t> olds;
  for (uint32_t f = 0; f < faces_.size(); ++f) {
    const auto& v = faces_[f];
    const uint32_t of = old.predecessor(ids_[v[0]], ids_[v[1]], ids_[v[2]]);
    double area = 0;
    const Vec3 nn = face_normal(f, &area);
    if (of != UINT32_MAX) {
      stress_[f] = old.stress[of];
      known[f] = 1;
      ++tr.faces_carried;
      // The growth increment from the motion of this triangle since the last step.
      if (coupling.gain > 0 && area > 0) {
        Vec3 P0[3];
        for (int k = 0; k < 3; ++k) P0[k] = old.pos[old.old_of[ids_[v[size_t(k)]]]];
        const bool normal_growth = coupling.mapping == CrackCoupling::Mapping::kNormalGrowth;
        if (normal_growth && shape.empty()) shape = face_curvature(false);
        const Sym3 inc = growth_increment(P0[0], P0[1], P0[2], f, nn, coupling, normal_growth ? &shape[f] : nullptr, tension_only);
        for (int k = 0; k < 6; ++k) stress_[f][size_t(k)] += inc[size_t(k)];
      }
    } else {
      // No predecessor: the area-weighted stress of the old faces at this face's vertices (or at the
      // vertices they were split from).
      olds.clear();
      for (uint32_t w : v) old.vertices_of(ids_[w], olds);
      std::sort(olds.begin(), olds.end());
      olds.erase(std::unique(olds.begin(), olds.end()), olds.end());
      if (old.mean_stress(olds, stress_[f])) known[f] = 1;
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
}

void CrackSimulator::State::carry_cracks(const CrackIds& cracks, size_t id_count, CrackTransfer& tr) {
  std::vector<uint8_t> carried(cracks.origin_length.size(), 0);
  size_t found = 0;
  std::vector<uint8_t> on_crack(pos_.size(), 0);  // only edges between two crack vertices are looked up
  {
    std::vector<uint8_t> id_on(id_count, 0);
    for (const auto& kv : cracks.by_pair) {
      const uint32_t x = uint32_t(kv.first >> 32), y = uint32_t(kv.first & 0xffffffffu);
      if (x < id_on.size()) id_on[x] = 1;
      if (y < id_on.size()) id_on[y] = 1;
    }
    for (uint32_t v = 0; v < pos_.size(); ++v) on_crack[v] = ids_[v] < id_on.size() && id_on[ids_[v]];
  }
  for (uint32_t f = 0; f < faces_.size() && !cracks.by_pair.empty(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = faces_[f][size_t(k)], b = faces_[f][size_t((k + 1) % 3)];
      if (!on_crack[a] || !on_crack[b]) continue;
      auto it = cracks.by_pair.find(pair_key(ids_[a], ids_[b]));
      if (it == cracks.by_pair.end()) continue;
      crack_[f] |= uint8_t(1u << k);
      const int32_t g = adj_[f][size_t(k)];
      if (g < 0 || uint32_t(g) > f) {
        ++found;
        carried[it->second] = 1;
      }
    }
  tr.edges_lost = cracks.by_pair.size() > found ? cracks.by_pair.size() - found : 0;
  for (size_t i = 0; i < carried.size(); ++i)
    if (carried[i]) tr.length_carried += cracks.origin_length[i];
  tr.edges_carried = found;
}

CrackTransfer CrackSimulator::State::update_surface(const Mesh& surface, const std::vector<uint32_t>& vertex_ids,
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
  OldSurface old(*this, max_id);
  // Crack edges by id, each with its origin (index among the old edges) through splits and collapses.
  const CrackIds cracks = crack_ids(events, old, tr);
  // The new surface.
  check_consistent(surface);
  load(surface, vertex_ids);
  build_adjacency(false);  // the complex's interface is a closed manifold (its invariant)
  carry_stress(old, coupling, tr);
  carry_cracks(cracks, old.old_of.size(), tr);
  return tr;
}

}  // namespace formwerk::growth
