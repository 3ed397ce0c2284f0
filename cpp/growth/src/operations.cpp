// The deformable simplicial complex's local operations and motion (thesis Sec. 6.3.2): vertex moves
// limited exactly by tet orientation, face removal (2-3 flip), edge removal (n-to-2n-4 flips, the best
// triangulation of the edge's ring found by dynamic programming), edge split and edge collapse with
// the link condition, smoothing, and the quality passes over the work-list of touched vertices.
// Every operation checks positivity with the exact predicate and commits through replace(), which
// verifies that the new tets close up against the cavity's boundary before anything changes.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/growth/complex.h"
#include "geometry.h"

namespace formwerk::growth {

namespace {
constexpr int kMaxRing = 12;
}

struct ComplexOps {
  using Tet = DeformableComplex::Tet;
  DeformableComplex& c;
  DeformStats* st = nullptr;
  explicit ComplexOps(DeformableComplex& complex) : c(complex) {}

  const Vec3& P(int32_t v) const { return c.pos_[size_t(v)]; }
  Tet& T(int32_t t) { return c.tets_[size_t(t)]; }
  uint8_t F(int32_t v) const { return c.flags_[size_t(v)]; }
  static int index_of(const Tet& t, int32_t v) {
    for (int i = 0; i < 4; ++i)
      if (t.v[i] == v) return i;
    return -1;
  }
  static bool has(const Tet& t, int32_t v) { return index_of(t, v) >= 0; }
  static double q(const Tet& t) { return t.q; }  // cached, exact sign
  double q4(const int32_t* v) const { return exact_quality(P(v[0]), P(v[1]), P(v[2]), P(v[3])); }
  // Quality of tet t with vertex v at x instead (exact sign).
  double q_at(const Tet& t, int32_t v, const Vec3& x) const {
    return exact_quality(t.v[0] == v ? x : P(t.v[0]), t.v[1] == v ? x : P(t.v[1]), t.v[2] == v ? x : P(t.v[2]),
                         t.v[3] == v ? x : P(t.v[3]));
  }
  // Moves v to x and stores the star's new qualities (qn[i] for S[i]).
  void commit_move(int32_t v, const Vec3& x, const std::vector<int32_t>& S, const std::vector<double>& qn) {
    c.pos_[size_t(v)] = x;
    for (size_t i = 0; i < S.size(); ++i) T(S[i]).q = qn[i];
    touch(v);
    touch_star(S);
  }
  int o4(const int32_t* v) const { return orient(P(v[0]), P(v[1]), P(v[2]), P(v[3])); }

  void touch_tet(int32_t t) {
    if (c.tmark_.size() < c.tets_.size()) c.tmark_.resize(c.tets_.size() + 1024, 0);
    if (c.tmark_[size_t(t)] == c.work_stamp_) return;
    c.tmark_[size_t(t)] = c.work_stamp_;
    c.work_tets_.push_back(t);
  }
  void touch_star(const std::vector<int32_t>& S) {
    for (int32_t t : S) touch_tet(t);
  }

  void touch(int32_t v) {
    if (c.wmark_[size_t(v)] == c.work_stamp_) return;
    c.wmark_[size_t(v)] = c.work_stamp_;
    c.work_.push_back(uint32_t(v));
  }

  // ---- Stars, rings, neighbourhoods --------------------------------------------------------------
  void star(int32_t v, std::vector<int32_t>& out) {
    out.clear();
    const uint32_t s = ++c.stamp_;
    const int32_t t0 = c.vtet_[size_t(v)];
    if (t0 < 0) return;  // a removed vertex has no star
    T(t0).mark = s;
    out.push_back(t0);
    for (size_t i = 0; i < out.size(); ++i) {
      const Tet& t = T(out[i]);
      for (int f = 0; f < 4; ++f) {
        if (t.v[f] == v) continue;
        const int32_t m = t.n[f];
        if (m < 0 || T(m).mark == s) continue;
        T(m).mark = s;
        out.push_back(m);
      }
    }
  }

  // Ring of the edge (a, b) starting at a tet holding both: ring[i] and tets[i] = (a, b, ring[i],
  // ring[i+1]). Returns the ring size, or 0 when the ring is open (box) or longer than kMaxRing.
  int edge_ring(int32_t a, int32_t b, int32_t start, int32_t* ring, int32_t* rt) {
    const Tet& t0 = T(start);
    int32_t x = -1, y = -1;
    for (int i = 0; i < 4; ++i)
      if (t0.v[i] != a && t0.v[i] != b) (x < 0 ? x : y) = t0.v[i];
    ring[0] = x;
    ring[1] = y;
    rt[0] = start;
    int n = 1;
    int32_t cur = start, prev = x, other = y;
    while (true) {
      const int32_t next = T(cur).n[index_of(T(cur), prev)];
      if (next < 0) return 0;
      if (next == start) break;
      if (n >= kMaxRing) return 0;
      const Tet& tn = T(next);
      int32_t z = -1;
      for (int i = 0; i < 4; ++i)
        if (tn.v[i] != a && tn.v[i] != b && tn.v[i] != other) z = tn.v[i];
      rt[n] = next;
      ring[n + 1] = z;
      ++n;
      prev = other;
      other = z;
      cur = next;
    }
    if (ring[n] != ring[0]) return 0;
    return n;
  }

  // A tet of v's star holding w, or -1.
  int32_t tet_with(const std::vector<int32_t>& star_v, int32_t w) {
    for (int32_t t : star_v)
      if (has(T(t), w)) return t;
    return -1;
  }

  bool is_interface_face(const Tet& t, int f) const {
    const int32_t m = t.n[f];
    if (m < 0) return false;
    const uint8_t a = t.label, b = c.tets_[size_t(m)].label;
    return (a == kWood && b == kAir) || (a == kAir && b == kWood);
  }

  // Interface neighbours of v (ends of interface edges at v), from v's star. Marks them with a stamp.
  uint32_t interface_neighbours(int32_t v, const std::vector<int32_t>& star_v, std::vector<uint32_t>& out) {
    out.clear();
    const uint32_t s = ++c.stamp_;
    for (int32_t ti : star_v) {
      const Tet& t = T(ti);
      if (t.label != kWood) continue;
      for (int f = 0; f < 4; ++f) {
        if (t.v[f] == v || !is_interface_face(t, f)) continue;
        for (int i = 0; i < 3; ++i) {
          const int32_t w = t.v[kFace[f][i]];
          if (w == v || c.vmark_[size_t(w)] == s) continue;
          c.vmark_[size_t(w)] = s;
          out.push_back(uint32_t(w));
        }
      }
    }
    return s;
  }

  // Outward (from the wood) area-weighted normal of interface vertex v, from its star.
  Vec3 outward_normal(int32_t v, const std::vector<int32_t>& star_v) const {
    Vec3 n{0, 0, 0};
    for (int32_t ti : star_v) {
      const Tet& t = c.tets_[size_t(ti)];
      if (t.label != kWood) continue;
      for (int f = 0; f < 4; ++f) {
        if (t.v[f] == v || !is_interface_face(t, f)) continue;
        const Vec3 &a = P(t.v[kFace[f][0]]), &b = P(t.v[kFace[f][1]]), &cc = P(t.v[kFace[f][2]]);
        add_to(n, cross(sub(b, a), sub(cc, a)));
      }
    }
    return n;
  }

  // Is x, an interface vertex, on a part of the front facing v (normals opposed): a contact?
  bool faces_against(int32_t x, const Vec3& nv) {
    star(x, c.s_star2_);
    return dot(outward_normal(x, c.s_star2_), nv) < 0;
  }

  bool edge_is_interface(int32_t /*a*/, int32_t b, const std::vector<int32_t>& star_a) {
    bool wood = false, air = false;
    for (int32_t ti : star_a) {
      const Tet& t = T(ti);
      if (!has(t, b)) continue;
      wood |= t.label == kWood;
      air |= t.label == kAir;
    }
    return wood && air;
  }

  // ---- Committing a re-tessellation --------------------------------------------------------------
  struct BoundaryFace {
    std::array<int32_t, 3> key;
    int32_t outside;
    int8_t outside_face;
    bool used;
  };
  std::vector<BoundaryFace> bfaces_;
  struct NewFace {
    std::array<int32_t, 3> key;
    int32_t match;  // >= 0: 4 * new tet + face; <= -2: boundary face -2 - k
  };
  std::vector<NewFace> nfaces_;
  std::vector<int32_t> slots_;

  static std::array<int32_t, 3> key3(int32_t a, int32_t b, int32_t c3) {
    if (a > b) std::swap(a, b);
    if (b > c3) std::swap(b, c3);
    if (a > b) std::swap(a, b);
    return {a, b, c3};
  }

  // Replaces the tets `old` by `nv` (4 vertex indices each, positively oriented) with labels `nl`.
  // Returns false, changing nothing, when the new tets do not fill the cavity face to face.
  bool replace(const int32_t* old, int nold, const int32_t (*nv)[4], const uint8_t* nl, int nnew) {
    const uint32_t s = ++c.stamp_;
    for (int i = 0; i < nold; ++i) T(old[i]).mark = s;
    bfaces_.clear();
    for (int i = 0; i < nold; ++i) {
      const Tet& t = T(old[i]);
      for (int f = 0; f < 4; ++f) {
        const int32_t m = t.n[f];
        if (m >= 0 && T(m).mark == s) continue;
        int8_t g = -1;
        if (m >= 0)
          for (int k = 0; k < 4; ++k)
            if (T(m).n[k] == old[i]) g = int8_t(k);
        bfaces_.push_back({sorted_face(t, f), m, g, false});
      }
    }
    nfaces_.clear();
    for (int i = 0; i < nnew; ++i)
      for (int f = 0; f < 4; ++f)
        nfaces_.push_back({key3(nv[i][kFace[f][0]], nv[i][kFace[f][1]], nv[i][kFace[f][2]]), -1});
    for (size_t i = 0; i < nfaces_.size(); ++i) {
      NewFace& nf = nfaces_[i];
      if (nf.match != -1) continue;
      for (size_t k = 0; k < bfaces_.size(); ++k)
        if (bfaces_[k].key == nf.key) {
          if (bfaces_[k].used) return false;
          bfaces_[k].used = true;
          nf.match = -2 - int32_t(k);
          break;
        }
      for (size_t j = i + 1; j < nfaces_.size(); ++j)
        if (nfaces_[j].key == nf.key) {
          if (nf.match != -1 || nfaces_[j].match != -1) return false;
          nf.match = int32_t(j);
          nfaces_[j].match = int32_t(i);
        }
      if (nf.match == -1) return false;
    }
    for (const BoundaryFace& b : bfaces_)
      if (!b.used) return false;
    // Commit.
    slots_.clear();
    for (int i = 0; i < nnew; ++i) {
      int32_t slot;
      if (i < nold) slot = old[i];
      else if (!c.free_tets_.empty()) {
        slot = c.free_tets_.back();
        c.free_tets_.pop_back();
      } else {
        slot = int32_t(c.tets_.size());
        c.tets_.push_back(Tet{});
      }
      slots_.push_back(slot);
    }
    for (int i = nnew; i < nold; ++i) {
      T(old[i]).dead = 1;
      c.iface_[size_t(old[i])] = 0;
      c.free_tets_.push_back(old[i]);
    }
    for (int i = 0; i < nnew; ++i) {
      Tet& t = T(slots_[size_t(i)]);
      for (int k = 0; k < 4; ++k) t.v[k] = nv[i][k];
      t.label = nl[i];
      t.q = q4(t.v);
      t.dead = 0;
      t.mark = 0;
      t.tried = 0;
    }
    for (size_t i = 0; i < nfaces_.size(); ++i) {
      Tet& t = T(slots_[i / 4]);
      const int f = int(i % 4);
      const int32_t m = nfaces_[i].match;
      if (m >= 0) {
        t.n[f] = slots_[size_t(m) / 4];
      } else {
        const BoundaryFace& b = bfaces_[size_t(-2 - m)];
        t.n[f] = b.outside;
        if (b.outside >= 0) T(b.outside).n[b.outside_face] = slots_[i / 4];
      }
    }
    c.tet_count_ = c.tet_count_ + size_t(nnew) - size_t(nold);
    // Interface-face bits of the new tets and of their neighbours across the cavity's boundary (a
    // collapse may put a tet of another label there).
    if (c.iface_.size() < c.tets_.size()) c.iface_.resize(c.tets_.size(), 0);
    for (int i = 0; i < nnew; ++i) c.iface_[size_t(slots_[size_t(i)])] = c.iface_bits(size_t(slots_[size_t(i)]));
    for (const BoundaryFace& b : bfaces_)
      if (b.outside >= 0) c.iface_[size_t(b.outside)] = c.iface_bits(size_t(b.outside));
    for (int i = 0; i < nnew; ++i) {
      touch_tet(slots_[size_t(i)]);
      for (int k = 0; k < 4; ++k) {
        c.vtet_[size_t(nv[i][k])] = slots_[size_t(i)];
        c.topo_[size_t(nv[i][k])] = c.work_stamp_;
        touch(nv[i][k]);
      }
    }
    return true;
  }

  // ---- Flips -------------------------------------------------------------------------------------
  // Face removal: the tet t0 and its neighbour across face f become three tets around their apexes'
  // edge, when that improves the worse of them.
  bool flip23(int32_t t0, int f) {
    const int32_t t1 = T(t0).n[f];
    if (t1 < 0) return false;
    const Tet A = T(t0), B = T(t1);
    if (A.label != B.label || A.label == kObstacle) return false;
    const int32_t p = A.v[f];
    const int32_t a = A.v[kFace[f][0]], b = A.v[kFace[f][1]], cc = A.v[kFace[f][2]];
    const int32_t qv = B.v[0] + B.v[1] + B.v[2] + B.v[3] - a - b - cc;
    const int32_t nv[3][4] = {{a, b, p, qv}, {b, cc, p, qv}, {cc, a, p, qv}};
    const double old_min = std::min(q(A), q(B));
    double new_min = 1;
    for (const auto& t : nv) {
      const double qn = q4(t);
      if (qn <= 0) return false;
      new_min = std::min(new_min, qn);
    }
    if (!(new_min > old_min)) return false;
    // The new edge (p, q) must not exist already.
    star(p, c.s_star2_);
    if (tet_with(c.s_star2_, qv) >= 0) return false;
    const int32_t old[2] = {t0, t1};
    const uint8_t nl[3] = {A.label, A.label, A.label};
    if (!replace(old, 2, nv, nl, 3)) return false;
    if (st) ++st->flips;
    return true;
  }

  // Edge removal: the ring of n tets around (a, b) becomes 2(n - 2) tets over the best triangulation of
  // the ring polygon (Shewchuk's edge removal), when that improves the worst tet.
  double tri_q_[kMaxRing][kMaxRing][kMaxRing];
  double best_[kMaxRing][kMaxRing];
  int8_t choice_[kMaxRing][kMaxRing];

  bool edge_removal(int32_t a, int32_t b, int32_t start, double must_beat = -1) {
    int32_t ring[kMaxRing + 1], rt[kMaxRing];
    const int n = edge_ring(a, b, start, ring, rt);
    if (n < 3) return false;
    const uint8_t label = T(rt[0]).label;
    if (label == kObstacle) return false;
    double old_min = 1;
    for (int i = 0; i < n; ++i) {
      if (T(rt[i]).label != label) return false;
      old_min = std::min(old_min, q(T(rt[i])));
    }
    old_min = std::max(old_min, must_beat);
    {
      const int32_t t4[4] = {a, b, ring[0], ring[1]};
      if (o4(t4) < 0) std::swap(a, b);
    }
    const double kInvalid = -2;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        for (int k = j + 1; k < n; ++k) tri_q_[i][j][k] = 3;  // not computed
    // Values at or below old_min mean failure however low they are, so the triangle qualities are
    // computed lazily and only where they can still matter (branch and bound on the max-min).
    auto tri = [&](int i, int j, int k) {
      double& v = tri_q_[i][j][k];
      if (v < 2.5) return v;
      const int32_t ta[4] = {a, ring[i], ring[j], ring[k]}, tb[4] = {b, ring[i], ring[k], ring[j]};
      const double qa = q4(ta);
      if (qa <= old_min) return v = std::max(qa, kInvalid);
      const double qb = q4(tb);
      return v = std::max(std::min(qa, qb), kInvalid);
    };
    for (int i = 0; i + 1 < n; ++i) best_[i][i + 1] = 2;
    for (int len = 2; len < n; ++len)
      for (int i = 0; i + len < n; ++i) {
        const int j = i + len;
        double best = kInvalid;
        int8_t arg = -1;
        for (int k = i + 1; k < j; ++k) {
          const double m = std::min(best_[i][k], best_[k][j]);
          if (m <= best || m <= old_min) continue;
          const double v = std::min(m, tri(i, k, j));
          if (v > best) best = v, arg = int8_t(k);
        }
        best_[i][j] = best;
        choice_[i][j] = arg;
      }
    if (!(best_[0][n - 1] > old_min) || best_[0][n - 1] <= 0) return false;
    int32_t nv[2 * kMaxRing][4];
    uint8_t nl[2 * kMaxRing];
    int count = 0;
    int stack[kMaxRing][2];
    int sp = 0;
    stack[sp][0] = 0;
    stack[sp][1] = n - 1;
    ++sp;
    while (sp > 0) {
      --sp;
      const int i = stack[sp][0], j = stack[sp][1];
      if (j - i < 2) continue;
      const int k = choice_[i][j];
      nv[count][0] = a, nv[count][1] = ring[i], nv[count][2] = ring[k], nv[count][3] = ring[j];
      nl[count++] = label;
      nv[count][0] = b, nv[count][1] = ring[i], nv[count][2] = ring[j], nv[count][3] = ring[k];
      nl[count++] = label;
      stack[sp][0] = i, stack[sp][1] = k, ++sp;
      stack[sp][0] = k, stack[sp][1] = j, ++sp;
    }
    if (!replace(rt, n, nv, nl, count)) return false;
    if (st) ++st->edge_removals;
    return true;
  }

  // Multi-face removal (Shewchuk's inverse of edge removal): the faces sandwiched between the apex a
  // of tet t0 opposite face f and the apex b beyond it, grown from that face across its edges while
  // both sides stay tets of a and b (m faces, 2m tets), become the ring of tets around the new edge
  // (a, b) when that improves the worst tet. The 2-3 flip is the case m = 1; this handles m >= 2.
  struct SandwichFace {
    int32_t ta, tb;  // the tets (a, face) and (b, face)
  };
  std::vector<SandwichFace> sandwich_;
  std::vector<std::array<int32_t, 2>> rim_;  // boundary edges of the sandwiched polygon

  bool multi_face_removal(int32_t t0, int f) {
    constexpr size_t kMaxFaces = kMaxRing - 2;
    const int32_t t1 = T(t0).n[f];
    if (t1 < 0) return false;
    const uint8_t label = T(t0).label;
    if (label == kObstacle || T(t1).label != label) return false;
    const int32_t a = T(t0).v[f];
    const int32_t b = T(t1).v[0] + T(t1).v[1] + T(t1).v[2] + T(t1).v[3] - T(t0).v[kFace[f][0]] - T(t0).v[kFace[f][1]] - T(t0).v[kFace[f][2]];
    const uint32_t s = ++c.stamp_;
    sandwich_.clear();
    rim_.clear();
    sandwich_.push_back({t0, t1});
    T(t0).mark = s;
    for (size_t i = 0; i < sandwich_.size(); ++i) {
      const SandwichFace sf = sandwich_[i];
      const Tet& A = T(sf.ta);
      const int ia = index_of(A, a);
      const int32_t* fv = A.v;
      for (int e = 0; e < 3; ++e) {
        // The edge (x, y) of the face opposite its vertex z; the a-side tet across (a, x, y).
        const int32_t x = fv[kFace[ia][e]], y = fv[kFace[ia][(e + 1) % 3]], z = fv[kFace[ia][(e + 2) % 3]];
        const int32_t na = A.n[index_of(A, z)];
        const Tet& B = T(sf.tb);
        const int32_t nb = B.n[index_of(B, z)];
        bool inside = false;
        if (na >= 0 && nb >= 0 && T(na).label == label && T(nb).label == label && has(T(na), a) && has(T(nb), b)) {
          // Sandwiched when the two tets share their face opposite a and b (the fourth vertex w).
          const int ja = index_of(T(na), a);
          inside = T(na).n[ja] == nb;
          if (inside && T(na).mark != s) {
            if (sandwich_.size() >= kMaxFaces) return false;
            T(na).mark = s;
            sandwich_.push_back({na, nb});
          }
        }
        if (!inside) rim_.push_back({x, y});
      }
    }
    if (sandwich_.size() < 2) return false;
    const size_t n = rim_.size();
    if (n != sandwich_.size() + 2 || n > size_t(kMaxRing)) return false;  // a disk: n - 2 faces
    // Chain the rim edges into one cycle.
    int32_t ring[kMaxRing + 1];
    ring[0] = rim_[0][0];
    ring[1] = rim_[0][1];
    for (size_t k = 2; k <= n; ++k) {
      int32_t next = -1;
      for (const auto& e : rim_)
        if (e[0] == ring[k - 1]) {
          next = e[1];
          break;
        }
      if (next < 0) return false;
      ring[k] = next;
    }
    if (ring[n] != ring[0]) return false;
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j)
        if (ring[i] == ring[j]) return false;
    // The new edge (a, b) must not exist already.
    star(a, c.s_star2_);
    if (tet_with(c.s_star2_, b) >= 0) return false;
    double old_min = 1;
    for (const SandwichFace& sf : sandwich_) old_min = std::min({old_min, q(T(sf.ta)), q(T(sf.tb))});
    int32_t nv[kMaxRing][4];
    uint8_t nl[kMaxRing];
    double new_min = 1;
    for (int orientation = 0; orientation < 2; ++orientation) {
      new_min = 1;
      for (size_t i = 0; i < n && new_min > old_min; ++i) {
        const int32_t u = ring[orientation ? i + 1 : i], w = ring[orientation ? i : i + 1];
        nv[i][0] = a, nv[i][1] = b, nv[i][2] = u, nv[i][3] = w;
        nl[i] = label;
        new_min = std::min(new_min, q4(nv[i]));
      }
      if (new_min > old_min) break;
    }
    if (!(new_min > old_min)) return false;
    int32_t old[2 * kMaxRing];
    int count = 0;
    for (const SandwichFace& sf : sandwich_) old[count++] = sf.ta, old[count++] = sf.tb;
    if (!replace(old, count, nv, nl, int(n))) return false;
    if (st) ++st->multi_face_removals;
    return true;
  }

  // ---- Split and collapse ------------------------------------------------------------------------
  int32_t new_vertex(const Vec3& p, uint8_t flags) {
    const int32_t m = int32_t(c.pos_.size());
    c.pos_.push_back(p);
    c.vtet_.push_back(-1);
    c.flags_.push_back(flags);
    c.vmark_.push_back(0);
    c.wmark_.push_back(0);
    c.topo_.push_back(0);
    c.checked_at_.push_back(Vec3{1e300, 1e300, 1e300});
    c.slack_.push_back(0.f);
    c.stuck_.push_back(0);
    c.target_.push_back(p);
    if (!c.uv_.empty()) c.uv_.insert(c.uv_.end(), {0.f, 0.f});
    return m;
  }

  // Splits the edge (a, b) at a + t (b - a) (the midpoint by default). Returns the new vertex or -1.
  int32_t split(int32_t a, int32_t b, int32_t start, double at = 0.5) {
    int32_t ring[kMaxRing + 1], rt[kMaxRing];
    const int n = edge_ring(a, b, start, ring, rt);
    if (n < 3) return -1;
    bool wood = false, air = false;
    for (int i = 0; i < n; ++i) {
      const uint8_t l = T(rt[i]).label;
      if (l == kObstacle) return -1;
      wood |= l == kWood;
      air |= l == kAir;
    }
    const Vec3 mid = lerp(P(a), P(b), at);
    uint8_t flags = 0;
    if (wood && air) flags |= DeformableComplex::kInterfaceFlag;
    if ((F(a) & DeformableComplex::kFrozenFlag) && (F(b) & DeformableComplex::kFrozenFlag)) flags |= DeformableComplex::kFrozenFlag;
    // Check the halves with the midpoint before creating the vertex: positive, and not below the
    // quality floor unless the tet split already was.
    const double floor = c.options_.min_quality;
    for (int i = 0; i < n; ++i) {
      const Tet& t = T(rt[i]);
      for (int side = 0; side < 2; ++side) {
        const double qh = q_at(t, side ? a : b, mid);
        if (qh <= 0 || (qh < floor && qh < t.q)) return -1;
      }
    }
    const int32_t m = new_vertex(mid, flags);
    int32_t nv[2 * kMaxRing][4];
    uint8_t nl[2 * kMaxRing];
    for (int i = 0; i < n; ++i) {
      const Tet& t = T(rt[i]);
      for (int side = 0; side < 2; ++side) {
        int32_t* v = nv[2 * i + side];
        for (int k = 0; k < 4; ++k) v[k] = (t.v[k] == (side ? a : b)) ? m : t.v[k];
        nl[2 * i + side] = t.label;
      }
    }
    if (!replace(rt, n, nv, nl, 2 * n)) {
      c.flags_[size_t(m)] |= DeformableComplex::kDeadFlag;
      return -1;
    }
    if (!c.uv_.empty()) {
      const float tf = float(at);
      c.uv_[2 * size_t(m)] = (1 - tf) * c.uv_[2 * size_t(a)] + tf * c.uv_[2 * size_t(b)];
      c.uv_[2 * size_t(m) + 1] = (1 - tf) * c.uv_[2 * size_t(a) + 1] + tf * c.uv_[2 * size_t(b) + 1];
    }
    if (flags & DeformableComplex::kInterfaceFlag) c.interface_list_.push_back(uint32_t(m));
    c.events_.push_back({ComplexEvent::kSplit, uint32_t(a), uint32_t(b), uint32_t(m), float(at)});
    if (st) ++st->splits;
    return m;
  }

  std::vector<uint32_t> nbr_a_, nbr_b_, ina_;
  std::vector<int32_t> newv_flat_;
  std::vector<uint8_t> newl_;

  // Collapses the edge (a, b): a disappears, b moves to `target` (on the segment). Checks the link
  // condition of the tet complex and of the interface, keeps interface sheets apart, never removes a
  // box, obstacle or frozen vertex, and needs every changed tet positive and at least
  // min(floor, the worst tet before).
  bool collapse(int32_t a, int32_t b, const Vec3& target, double floor) {
    using DC = DeformableComplex;
    if (!c.alive(uint32_t(a)) || !c.alive(uint32_t(b)) || a == b) return false;
    const uint8_t fixed = DC::kHullFlag | DC::kFrozenFlag | DC::kObstacleFlag;
    if (F(a) & (fixed | DC::kLockedFlag)) return false;  // a locked (crack) vertex is never removed
    const bool move_b = target != P(b);
    if (move_b && (F(b) & fixed)) return false;
    const bool ia = F(a) & DC::kInterfaceFlag, ib = F(b) & DC::kInterfaceFlag;
    if (ia && !ib) return false;
    if (!ia && ib && move_b) return false;
    std::vector<int32_t>& SA = c.s_star_;
    std::vector<int32_t>& SB = c.s_star2_;
    star(a, SA);
    if (tet_with(SA, b) < 0) return false;
    if (!move_b) {
      // The geometry first when b stays: cheaper than the link conditions, and what most tries fail.
      double old_min = 1, new_min = 1;
      for (int32_t ti : SA) {
        const Tet& t = T(ti);
        old_min = std::min(old_min, q(t));
        if (has(t, b)) continue;
        const double qn = q_at(t, a, target);
        if (qn <= 0) return false;
        new_min = std::min(new_min, qn);
      }
      if (new_min < std::min(old_min, floor)) return false;
    }
    if (ia) {
      if (!edge_is_interface(a, b, SA)) return false;  // would join two interface sheets
      // Interface link condition: a and b share exactly the two opposite vertices of their faces.
      interface_neighbours(a, SA, nbr_a_);
      ina_.assign(nbr_a_.begin(), nbr_a_.end());
      star(b, SB);
      const uint32_t sb = interface_neighbours(b, SB, nbr_b_);
      int common = 0;
      for (uint32_t w : ina_)
        if (c.vmark_[w] == sb) ++common;
      if (common != 2) return false;
    } else {
      star(b, SB);
    }
    // Tet link condition: the common neighbours of a and b are exactly the ring of (a, b).
    {
      const uint32_t s = ++c.stamp_;
      for (int32_t ti : SB)
        for (int k = 0; k < 4; ++k) c.vmark_[size_t(T(ti).v[k])] = s;
      const uint32_t s2 = ++c.stamp_;
      int common = 0, ring = 0;
      // Count distinct common neighbours and distinct ring vertices.
      nbr_a_.clear();
      for (int32_t ti : SA)
        for (int k = 0; k < 4; ++k) {
          const int32_t w = T(ti).v[k];
          if (w == a || w == b || c.vmark_[size_t(w)] == s2) continue;
          const bool common_w = c.vmark_[size_t(w)] == s;
          c.vmark_[size_t(w)] = s2;
          if (common_w) {
            ++common;
            nbr_a_.push_back(uint32_t(w));
          }
        }
      const uint32_t s3 = ++c.stamp_;
      for (int32_t ti : SA) {
        const Tet& t = T(ti);
        if (!has(t, b)) continue;
        for (int k = 0; k < 4; ++k) {
          const int32_t w = t.v[k];
          if (w == a || w == b || c.vmark_[size_t(w)] == s3) continue;
          c.vmark_[size_t(w)] = s3;
          ++ring;
        }
      }
      if (common != ring) return false;
    }
    // Geometry.
    double old_min = 1, new_min = 1;
    newv_flat_.clear();
    newl_.clear();
    for (int32_t ti : SA) {
      const Tet& t = T(ti);
      old_min = std::min(old_min, q(t));
      if (has(t, b)) continue;
      Vec3 p4[4];
      int32_t v4[4];
      for (int k = 0; k < 4; ++k) {
        v4[k] = t.v[k] == a ? b : t.v[k];
        p4[k] = t.v[k] == a ? target : P(t.v[k]);
      }
      const double qn = exact_quality(p4[0], p4[1], p4[2], p4[3]);
      if (qn <= 0) return false;
      new_min = std::min(new_min, qn);
      newv_flat_.insert(newv_flat_.end(), v4, v4 + 4);
      newl_.push_back(t.label);
    }
    if (move_b)
      for (int32_t ti : SB) {
        const Tet& t = T(ti);
        if (has(t, a)) continue;
        old_min = std::min(old_min, q(t));
        Vec3 p4[4];
        for (int k = 0; k < 4; ++k) p4[k] = t.v[k] == b ? target : P(t.v[k]);
        const double qn = exact_quality(p4[0], p4[1], p4[2], p4[3]);
        if (qn <= 0) return false;
        new_min = std::min(new_min, qn);
      }
    if (new_min < std::min(old_min, floor)) return false;
    if (ia && c.options_.volume_sign != 0) {
      // The wood's volume change: the changed wood tets after minus before.
      double before = 0, after = 0;
      for (int32_t ti : SA) {
        const Tet& t = T(ti);
        if (t.label != kWood) continue;
        before += det6(P(t.v[0]), P(t.v[1]), P(t.v[2]), P(t.v[3]));
        if (has(t, b)) continue;
        Vec3 p4[4];
        for (int k = 0; k < 4; ++k) p4[k] = t.v[k] == a ? target : (t.v[k] == b ? target : P(t.v[k]));
        after += det6(p4[0], p4[1], p4[2], p4[3]);
      }
      if (move_b)
        for (int32_t ti : SB) {
          const Tet& t = T(ti);
          if (t.label != kWood || has(t, a)) continue;
          before += det6(P(t.v[0]), P(t.v[1]), P(t.v[2]), P(t.v[3]));
          Vec3 p4[4];
          for (int k = 0; k < 4; ++k) p4[k] = t.v[k] == b ? target : P(t.v[k]);
          after += det6(p4[0], p4[1], p4[2], p4[3]);
        }
      if (c.options_.volume_sign > 0 && after < before) return false;
      if (c.options_.volume_sign < 0 && after > before) return false;
    }
    const int nnew = int(newl_.size());
    if (nnew == 0) return false;
    // Copy the star (replace() changes SA's slots).
    c.s_cavity_.assign(SA.begin(), SA.end());
    const Vec3 old_b = P(b);
    if (!replace(c.s_cavity_.data(), int(c.s_cavity_.size()), reinterpret_cast<const int32_t(*)[4]>(newv_flat_.data()),
                 newl_.data(), nnew))
      return false;
    if (move_b) {
      if (!c.uv_.empty()) {
        const double len = std::sqrt(dist2(P(a), old_b));
        const float t = len > 0 ? float(std::sqrt(dist2(target, old_b)) / len) : 0.f;
        for (int k = 0; k < 2; ++k)
          c.uv_[2 * size_t(b) + size_t(k)] += t * (c.uv_[2 * size_t(a) + size_t(k)] - c.uv_[2 * size_t(b) + size_t(k)]);
      }
      c.pos_[size_t(b)] = target;
      touch(b);
      for (int32_t ti : slots_) T(ti).q = q4(T(ti).v);  // the new tets, made before b moved
      for (int32_t ti : SB)
        if (!T(ti).dead && has(T(ti), b)) {
          T(ti).q = q4(T(ti).v);
          touch_tet(ti);
        }
    }
    c.flags_[size_t(a)] |= DC::kDeadFlag;
    c.vtet_[size_t(a)] = -1;
    c.events_.push_back({ComplexEvent::kCollapse, uint32_t(a), uint32_t(b), 0u, 0.f});
    if (st) ++st->collapses;
    return true;
  }

  // ---- Smoothing ---------------------------------------------------------------------------------
  // Moves a free (not interface, box, obstacle or frozen) vertex to the centroid of its neighbours when
  // that improves its worst tet.
  bool smooth(int32_t v) {
    if (F(v) & (DeformableComplex::kInterfaceFlag | DeformableComplex::kHullFlag | DeformableComplex::kObstacleFlag |
                DeformableComplex::kFrozenFlag | DeformableComplex::kDeadFlag))
      return false;
    std::vector<int32_t>& S = c.s_star_;
    star(v, S);
    Vec3 sum{0, 0, 0};
    int count = 0;
    double old_min = 1;
    for (int32_t ti : S) {
      const Tet& t = T(ti);
      old_min = std::min(old_min, q(t));
      for (int k = 0; k < 4; ++k)
        if (t.v[k] != v) add_to(sum, P(t.v[k])), ++count;
    }
    const Vec3 target = scale(sum, 1.0 / count);
    std::vector<double>& qn = c.s_q_;
    qn.resize(S.size());
    // Moves v to x when that improves its worst tet.
    auto moved_to = [&](const Vec3& x) {
      double new_min = 1;
      for (size_t i = 0; i < S.size() && new_min > old_min; ++i) {
        qn[i] = q_at(T(S[i]), v, x);
        new_min = std::min(new_min, qn[i]);
      }
      if (!(new_min > old_min)) return false;
      c.pos_[size_t(v)] = x;
      for (size_t i = 0; i < S.size(); ++i) T(S[i]).q = qn[i];
      touch_star(S);
      if (st) ++st->smoothed;
      return true;
    };
    for (double w : {1.0, 0.5, 0.25})
      if (moved_to(lerp(P(v), target, w))) return true;
    // Then away from the worst tet's face opposite v (roughly the ascent of the worst quality), by up to
    // 0.4 edge lengths: what frees a vertex that an advancing front squashes against its faces, where
    // the centroid of its neighbours lies on the front itself.
    int32_t worst = -1;
    for (int32_t ti : S)
      if (worst < 0 || q(T(ti)) < q(T(worst))) worst = ti;
    const Tet& tw = T(worst);
    const int iv = index_of(tw, v);
    const Vec3 &fa = P(tw.v[kFace[iv][0]]), &fb = P(tw.v[kFace[iv][1]]), &fc = P(tw.v[kFace[iv][2]]);
    Vec3 n = cross(sub(fb, fa), sub(fc, fa));
    const double ln = norm(n);
    if (!(ln > 0)) return false;
    n = scale(n, 1 / ln);
    if (dot(n, sub(P(v), fa)) < 0) n = scale(n, -1);
    for (double w : {0.4, 0.2, 0.1})
      if (moved_to(add(P(v), scale(n, w * c.edge_length_)))) return true;
    return false;
  }

  // ---- Improving one bad tet ---------------------------------------------------------------------
  bool improve_tet(int32_t ti) {
    if (T(ti).dead) return false;
    const Tet t = T(ti);
    if (t.label == kObstacle) return false;
    static const int E[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    // An air tet squashed between the front and a free vertex ahead of it (degenerate-tet collapse):
    // the vertex goes, into the nearest vertex of the interface face, when that leaves no tet worse
    // than the worst before (or than the repair threshold). The air ahead of a growing front
    // thins out instead of being pushed along.
    if (t.label == kAir)
      for (int k = 0; k < 4; ++k)
        if (is_interface_face(t, k) && !(F(t.v[k]) & (DeformableComplex::kInterfaceFlag | DeformableComplex::kHullFlag |
                                                      DeformableComplex::kObstacleFlag | DeformableComplex::kFrozenFlag))) {
          const int32_t x = t.v[k];
          int32_t best = -1;
          double bd = 1e300;
          for (int i = 0; i < 3; ++i) {
            const int32_t y = t.v[kFace[k][i]];
            const double d = dist2(P(x), P(y));
            if (d < bd) bd = d, best = y;
          }
          if (collapse(x, best, P(best), c.options_.sliver_quality)) return true;
        }
    for (const auto& e : E)
      if (edge_removal(t.v[e[0]], t.v[e[1]], ti)) return true;
    for (int f = 0; f < 4; ++f)
      if (flip23(ti, f)) return true;
    for (int k = 0; k < 4; ++k)
      if (smooth(t.v[k])) return true;
    for (int f = 0; f < 4; ++f)
      if (multi_face_removal(ti, f)) return true;
    // Collapse the tet's shortest edge that may go (a flat tet next to the interface).
    const double qt = q(t);
    if (qt < c.options_.min_quality * 2) {
      int best = -1;
      double best_len = 1e300;
      for (int e = 0; e < 6; ++e) {
        const double l = dist2(P(t.v[E[e][0]]), P(t.v[E[e][1]]));
        if (l < best_len) best_len = l, best = e;
      }
      const int32_t x = t.v[E[best][0]], y = t.v[E[best][1]];
      if (collapse(x, y, P(y), qt) || collapse(y, x, P(x), qt)) return true;
    }
    return false;
  }

  // ---- Motion ------------------------------------------------------------------------------------
  enum Move { kArrived, kBlocked, kFrozen };

  // Is v at x valid for its star S (every tet positive, none below the floor unless it already was)?
  // Leaves the qualities at x in c.s_q_.
  bool valid_at(int32_t v, const Vec3& x, const std::vector<int32_t>& S) {
    const double floor = c.options_.min_quality;
    std::vector<double>& qn = c.s_q_;
    qn.resize(S.size());
    for (size_t i = 0; i < S.size(); ++i) {
      const Tet& t = T(S[i]);
      qn[i] = q_at(t, v, x);
      if (qn[i] <= 0 || (qn[i] < floor && qn[i] < t.q)) return false;
    }
    return true;
  }

  bool try_move(int32_t v, const Vec3& x, const std::vector<int32_t>& S) {
    if (!valid_at(v, x, S)) return false;
    commit_move(v, x, S, c.s_q_);
    return true;
  }

  Move move_vertex(int32_t v, const Vec3& target) {
    std::vector<int32_t>& S = c.s_work_;
    for (int attempt = 0; attempt < 12; ++attempt) {
      const Vec3 p = P(v);
      const Vec3 dir = sub(target, p);
      if (dot(dir, dir) == 0) return kArrived;
      star(v, S);
      // One pass over the star: the qualities at the target, and the first tet the straight path
      // inverts (the largest feasible fraction, from the signed volumes, which are linear in the path).
      double tmin = 1;
      int32_t block = -1;
      std::vector<double>& qn = c.s_q_;
      qn.resize(S.size());
      const double floor = c.options_.min_quality;
      bool too_flat = false;
      for (size_t i = 0; i < S.size(); ++i) {
        const Tet& t = T(S[i]);
        qn[i] = q_at(t, v, target);
        if (qn[i] > 0) {
          too_flat |= qn[i] < floor && qn[i] < t.q;
          continue;
        }
        Vec3 p4[4];
        for (int k = 0; k < 4; ++k) p4[k] = t.v[k] == v ? target : P(t.v[k]);
        const double o1 = det6(p4[0], p4[1], p4[2], p4[3]);
        const double o0 = det6(P(t.v[0]), P(t.v[1]), P(t.v[2]), P(t.v[3]));
        const double tt = o0 > 0 && o0 > o1 ? std::min(1.0, o0 / (o0 - o1)) : 0;
        if (block < 0 || tt < tmin) tmin = tt, block = S[i];
      }
      if (block < 0) {
        if (!too_flat) {
          commit_move(v, target, S, qn);
          return kArrived;
        }
        // Not inverted but too flat at the target: the worst tet there blocks.
        double worst = 2;
        for (size_t i = 0; i < S.size(); ++i)
          if (qn[i] < worst) worst = qn[i], block = S[i];
        tmin = 1;
      }
      const Tet bt = T(block);
      const int iv = index_of(bt, v);
      const int32_t beyond = bt.n[iv];
      const int32_t fa = bt.v[kFace[iv][0]], fb = bt.v[kFace[iv][1]], fc = bt.v[kFace[iv][2]];
      const bool barrier = beyond < 0 || T(beyond).label != bt.label || bt.label == kObstacle;
      if (barrier) {
        bool contact = beyond < 0 || T(beyond).label == kObstacle;
        if (!contact) {
          // Another part of the front: not next to v on the interface (a local fold resolves as the
          // neighbours move), and facing v (the wood's outward normals opposed).
          interface_neighbours(v, S, c.s_verts_);
          const uint32_t s = c.stamp_;
          contact = c.vmark_[size_t(fa)] != s && c.vmark_[size_t(fb)] != s && c.vmark_[size_t(fc)] != s;
          if (contact) {
            Vec3 nw = cross(sub(P(fb), P(fa)), sub(P(fc), P(fa)));  // points away from v, into the far side
            if (bt.label == kAir) nw = scale(nw, -1);                // the far wood's outward normal
            contact = dot(outward_normal(v, S), nw) < 0;
          }
        }
        const double gap = c.options_.contact_gap * c.edge_length_;
        const Vec3 n = cross(sub(P(fb), P(fa)), sub(P(fc), P(fa)));
        const double area2 = norm(n);
        const double d0 = det6(P(bt.v[0]), P(bt.v[1]), P(bt.v[2]), P(bt.v[3])) / area2;
        Vec3 p4[4];
        for (int k = 0; k < 4; ++k) p4[k] = bt.v[k] == v ? target : P(bt.v[k]);
        const double d1 = det6(p4[0], p4[1], p4[2], p4[3]) / area2;
        // Where the path meets the face's plane: on the face (a contact) or beside it (re-tessellate
        // around v and go on).
        const Vec3 hit = lerp(p, target, tmin);
        const bool on_face = point_triangle_distance(hit, P(fa), P(fb), P(fc)) < 2 * gap;
        if (contact && on_face) {
          double f = d0 > gap && d0 > d1 ? std::min(tmin, (d0 - gap) / (d0 - d1)) : 0;
          for (int h = 0; h < 6 && f > 1e-6; ++h, f *= 0.5)
            if (try_move(v, lerp(p, target, f), S)) break;
          c.freeze(uint32_t(v));
          if (st) ++st->frozen;
          return kFrozen;
        }
        double f = 0.5 * tmin;
        for (int h = 0; h < 6 && f > 1e-6; ++h, f *= 0.5)
          if (try_move(v, lerp(p, target, f), S)) break;
        if (contact && (edge_removal(v, fa, block) || edge_removal(v, fb, block) || edge_removal(v, fc, block))) continue;
        return kBlocked;
      }
      // Move most of the way to the blocking tet's flat point, then remove it.
      double f = 0.9 * tmin;
      for (int h = 0; h < 6 && f > 1e-6; ++h, f *= 0.5)
        if (try_move(v, lerp(p, target, f), S)) break;
      if (flip23(block, iv)) continue;
      if (edge_removal(fa, fb, block) || edge_removal(fb, fc, block) || edge_removal(fc, fa, block)) continue;
      if (edge_removal(v, fa, block) || edge_removal(v, fb, block) || edge_removal(v, fc, block)) continue;
      // A free vertex of the blocking face is in the way: remove it (collapse it into v or into
      // another vertex of the face).
      {
        bool removed = false;
        for (int32_t x : {fa, fb, fc}) {
          if (F(x) & (DeformableComplex::kInterfaceFlag | DeformableComplex::kHullFlag | DeformableComplex::kObstacleFlag |
                      DeformableComplex::kFrozenFlag))
            continue;
          if (collapse(x, v, P(v), floor)) {
            removed = true;
            break;
          }
          for (int32_t y : {fa, fb, fc})
            if (y != x && collapse(x, y, P(y), floor)) {
              removed = true;
              break;
            }
          if (removed) break;
        }
        if (removed) continue;
      }
      // Nothing opens the way. If the face belongs to another part of the front (or an obstacle) and
      // v is within twice the gap of it, this is a contact too.
      {
        const double dist = point_triangle_distance(P(v), P(fa), P(fb), P(fc));
        if (dist < 2 * c.options_.contact_gap * c.edge_length_) {
          star(v, S);
          const Vec3 nv = outward_normal(v, S);
          interface_neighbours(v, S, c.s_verts_);
          const uint32_t s = c.stamp_;
          bool other = false;
          for (int32_t x : {fa, fb, fc}) {
            if (F(x) & DeformableComplex::kObstacleFlag) other = true;
            else if ((F(x) & DeformableComplex::kInterfaceFlag) && c.vmark_[size_t(x)] != s && x != v) other |= faces_against(x, nv);
            if (other) break;
          }
          if (other) {
            c.freeze(uint32_t(v));
            if (st) ++st->frozen;
            return kFrozen;
          }
        }
      }
      return kBlocked;
    }
    return kBlocked;
  }

  // DSC's thickening: the tets at the interface keep its resolution on the side the front moves
  // into. An edge from interface vertex v into that region (air when growing, wood when shrinking)
  // longer than sqrt(len2) is split at its midpoint. Without it a coarse vertex ahead of a growing
  // front ends up joined to hundreds of the front's faces: fans of slivers that no flip, smoothing or
  // collapse repairs, which made a step's cost grow faster than the surface.
  void split_long_edges_ahead(int32_t v, double len2) {
    const uint8_t ahead = c.options_.volume_sign < 0 ? kWood : kAir;
    for (int guard = 0; guard < 16; ++guard) {
      star(v, c.s_star_);
      int32_t far = -1, start = -1;
      double far2 = len2;
      for (int32_t ti : c.s_star_) {
        const Tet& t = T(ti);
        if (t.label != ahead) continue;
        for (int k = 0; k < 4; ++k) {
          const int32_t w = t.v[k];
          if (w == v) continue;
          const double d2 = dist2(P(v), P(w));
          if (d2 > far2) far2 = d2, far = w, start = ti;
        }
      }
      if (far < 0 || split(v, far, start) < 0) return;
    }
  }

  // ---- Quality passes over the work-list ---------------------------------------------------------
  void quality_passes() {
    const auto t_remesh = std::chrono::steady_clock::now();
    const double split2 = std::pow(c.options_.split_length * c.edge_length_, 2);
    const double collapse2 = std::pow(c.options_.collapse_length * c.edge_length_, 2);
    const double sliver = c.options_.sliver_quality;
    // 1. Split long and collapse short interface edges at the touched interface vertices (one star each).
    // A vertex whose star kept its tets is skipped until it has moved half its slack since its last
    // check (the slack: how far its edge lengths then were from both thresholds; its neighbours move
    // about as far, so its edges have not crossed a threshold), or at least a twentieth of an edge.
    const double min_recheck = 0.05 * c.edge_length_;
    const double split_len = std::sqrt(split2), collapse_len = std::sqrt(collapse2);
    const double ahead2 = split2 * c.options_.ahead_split * c.options_.ahead_split;
    for (size_t i = 0; i < c.work_.size(); ++i) {
      const int32_t v = int32_t(c.work_[i]);
      if (!c.alive(uint32_t(v)) || !(F(v) & DeformableComplex::kInterfaceFlag)) continue;
      if (c.topo_[size_t(v)] != c.work_stamp_) {
        const double recheck = std::max(min_recheck, 0.5 * double(c.slack_[size_t(v)]));
        if (dist2(P(v), c.checked_at_[size_t(v)]) < recheck * recheck) continue;
      }
      c.checked_at_[size_t(v)] = P(v);
      for (int guard = 0; guard < 8; ++guard) {
        star(v, c.s_star_);
        interface_neighbours(v, c.s_star_, c.s_verts_);
        int32_t far = -1, near = -1;
        double far2 = split2, near2 = collapse2, longest2 = 0, shortest2 = 1e300;
        for (uint32_t w : c.s_verts_) {
          const double d2 = dist2(P(v), P(int32_t(w)));
          if (d2 > far2) far2 = d2, far = int32_t(w);
          if (d2 < near2) near2 = d2, near = int32_t(w);
          longest2 = std::max(longest2, d2);
          shortest2 = std::min(shortest2, d2);
        }
        c.slack_[size_t(v)] = float(std::max(0.0, std::min(split_len - std::sqrt(longest2), std::sqrt(shortest2) - collapse_len)));
        if (far >= 0) {
          const int32_t start = tet_with(c.s_star_, far);
          if (split(v, far, start) >= 0) continue;
          // A half would fall below the quality floor: improve the edge's tets, then try once more.
          int32_t ring[kMaxRing + 1], rt[kMaxRing];
          const int n = edge_ring(v, far, start, ring, rt);
          bool changed = false;
          for (int k = 0; k < n; ++k)
            if (!T(rt[k]).dead && has(T(rt[k]), v) && has(T(rt[k]), far) && q(T(rt[k])) < sliver) changed |= improve_tet(rt[k]);
          if (!changed || !c.alive(uint32_t(v))) break;  // an improvement may have collapsed v away
          star(v, c.s_star_);
          const int32_t again = tet_with(c.s_star_, far);
          if (again < 0 || split(v, far, again) < 0) break;
          continue;
        }
        if (near >= 0 && !c.is_frozen(uint32_t(v))) {
          const Vec3 mid = scale(add(P(v), P(near)), 0.5);
          if (!collapse(v, near, mid, sliver)) collapse(v, near, P(near), sliver);
        }
        break;
      }
      if (ahead2 > 0 && c.alive(uint32_t(v))) split_long_edges_ahead(v, ahead2);
    }
    const auto t_improve = std::chrono::steady_clock::now();
    if (st) st->remesh_ms += std::chrono::duration<double, std::milli>(t_improve - t_remesh).count();
    // 3. Improve the bad tets among those created or reshaped (the list grows as operations run).
    for (size_t i = 0; i < c.work_tets_.size() && i < 2000000; ++i) {
      const int32_t ti = c.work_tets_[i];
      if (T(ti).dead || T(ti).label == kObstacle) continue;
      const double qt = q(T(ti));
      if (qt >= sliver || (T(ti).tried > 0 && qt > 0.7 * T(ti).tried)) continue;
      if (!improve_tet(ti) && !T(ti).dead) T(ti).tried = float(qt);
    }
    if (st) st->improve_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_improve).count();
  }
};

DeformStats DeformableComplex::deform(const std::vector<Vec3>& displacement, const InterfaceGeometry* geometry,
                                      int max_sub_iterations) {
  if (displacement.size() < pos_.size()) throw Error("deform: one displacement per vertex is needed");
  if (max_sub_iterations < 1 || max_sub_iterations > 100) throw Error("deform: sub-iterations must be in [1, 100]");
  DeformStats st;
  ComplexOps ops(*this);
  ops.st = &st;
  ++work_stamp_;
  work_.clear();
  work_tets_.clear();
  target_.resize(pos_.size());
  std::vector<int32_t> pending, next;
  // Vertices that move tangentially, with where they started (their UVs follow the Jacobian).
  struct Start {
    int32_t v;
    Vec3 p;
  };
  std::vector<Start> starts;
  const bool track_uv = !uv_.empty() && geometry && geometry->normals.size() >= pos_.size() &&
                        geometry->uv_jacobian.size() >= pos_.size();
  // A vertex that stayed blocked where it was in the last calls (squeezed against a contact, say) is
  // tried again only every 2nd, 4th, then 8th call: each try costs its star's removals and flips.
  std::vector<Start> tried;
  for (uint32_t v : interface_list_) {
    if (!alive(v) || is_frozen(v)) continue;
    const Vec3& d = displacement[v];
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(d[size_t(k)])) throw Error("deform: a displacement is not finite");
    if (d[0] == 0 && d[1] == 0 && d[2] == 0) continue;
    if (stuck_[v] >= 2 && work_stamp_ % (1u << std::min(stuck_[v] - 1, 3)) != 0) continue;
    target_[v] = add(pos_[v], d);
    pending.push_back(int32_t(v));
    tried.push_back({int32_t(v), pos_[v]});
    if (track_uv) starts.push_back({int32_t(v), pos_[v]});
  }
  const auto t_motion = std::chrono::steady_clock::now();
  for (int it = 0; it < max_sub_iterations && !pending.empty(); ++it) {
    ++st.sub_iterations;
    next.clear();
    for (int32_t v : pending) {
      if (!alive(uint32_t(v))) continue;
      const Vec3 before = pos_[size_t(v)];
      const ComplexOps::Move r = ops.move_vertex(v, target_[size_t(v)]);
      if (r == ComplexOps::kArrived) ++st.moved;
      else if (r == ComplexOps::kBlocked && pos_[size_t(v)] != before) next.push_back(v);
      else if (r == ComplexOps::kBlocked) next.push_back(v);
    }
    if (next.size() == pending.size() && it > 0) {
      pending.swap(next);
      break;
    }
    pending.swap(next);
  }
  st.blocked = pending.size();
  for (const Start& sv : tried)
    if (alive(uint32_t(sv.v))) {
      uint8_t& k = stuck_[size_t(sv.v)];
      k = pos_[size_t(sv.v)] == sv.p ? uint8_t(std::min(k + 1, 250)) : 0;
    }
  st.motion_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_motion).count();
  for (const Start& sv : starts) {
    if (!alive(uint32_t(sv.v))) continue;
    const Vec3& n = geometry->normals[size_t(sv.v)];
    const Vec3 d = sub(pos_[size_t(sv.v)], sv.p);
    const Vec3 tang = sub(d, scale(n, dot(d, n)));
    if (dot(tang, tang) < 1e-18 * edge_length_ * edge_length_) continue;
    const std::array<double, 6>& J = geometry->uv_jacobian[size_t(sv.v)];
    for (int r = 0; r < 2; ++r)
      uv_[2 * size_t(sv.v) + size_t(r)] += float(J[size_t(3 * r)] * tang[0] + J[size_t(3 * r + 1)] * tang[1] + J[size_t(3 * r + 2)] * tang[2]);
  }
  ops.quality_passes();
  // Drop dead ids from the interface list now and then.
  if (interface_list_.size() > 64 && st.collapses > 0) {
    size_t w = 0;
    for (uint32_t v : interface_list_)
      if (alive(v)) interface_list_[w++] = v;
    interface_list_.resize(w);
  }
  return st;
}

uint32_t DeformableComplex::split_interface_edge(uint32_t a, uint32_t b, double t) {
  if (a >= pos_.size() || b >= pos_.size() || a == b || !alive(a) || !alive(b) || !is_interface(a) || !is_interface(b))
    return UINT32_MAX;
  if (!(t > 0 && t < 1)) return UINT32_MAX;
  ComplexOps ops(*this);
  std::vector<int32_t> star;
  ops.star(int32_t(a), star);
  const int32_t start = ops.tet_with(star, int32_t(b));
  if (start < 0) return UINT32_MAX;
  const int32_t m = ops.split(int32_t(a), int32_t(b), start, t);
  if (m < 0) return UINT32_MAX;
  if (!is_interface(uint32_t(m))) return UINT32_MAX;  // (a, b) was not an interface edge; the split stays valid
  return uint32_t(m);
}

void DeformableComplex::lock(uint32_t v) {
  if (v < pos_.size() && alive(v)) flags_[v] |= kLockedFlag;
}

void DeformableComplex::unlock(uint32_t v) {
  if (v < pos_.size()) flags_[v] &= uint8_t(~kLockedFlag);
}

void DeformableComplex::improve_all() {
  ComplexOps ops(*this);
  ++work_stamp_;
  work_.clear();
  work_tets_.clear();
  for (size_t v = 0; v < pos_.size(); ++v)
    if (alive(uint32_t(v))) ops.touch(int32_t(v));
  for (size_t t = 0; t < tets_.size(); ++t)
    if (!tets_[t].dead) ops.touch_tet(int32_t(t));
  ops.quality_passes();
}

}  // namespace formwerk::growth
