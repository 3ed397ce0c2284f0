// Inside the growth module only: the state behind CrackSimulator (cracks.h) and the members each
// part of the crack model defines. The parts, one file each:
//   cracks.cpp          construction, the surface's adjacency and fans, queries and stats
//   crack_stress.cpp    the separation tensor, initial stress (patterns, strokes, curvature), relaxation
//   crack_insertion.cpp crack insertion (snap or split) and the iteration
//   crack_transfer.cpp  following the growth complex: its events in place, or a rebuild by vertex id
// (crack_polylines.cpp: the polylines and continuity measure; options.cpp: names and JSON.)
#pragma once
#include <array>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "formwerk/core/vec.h"
#include "formwerk/growth/cracks.h"

namespace formwerk::growth {

// An unordered vertex pair as one key.
inline uint64_t pair_key(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

struct CrackSimulator::State {
  State(const Mesh& surface, const CrackOptions& options, std::vector<uint32_t> vertex_ids);

  // ---- cracks.cpp: the surface ----
  void set_options(const CrackOptions& options);
  void load(const Mesh& surface, std::vector<uint32_t> vertex_ids);
  void build_adjacency(bool check_fans);
  Vec3 face_normal(uint32_t f, double* area) const;
  void project(uint32_t f);  // the face's stress onto its plane
  int edge_index(uint32_t f, uint32_t a, uint32_t b) const;  // edge (a, b) of face f in either direction, or -1
  bool is_crack(uint32_t f, int e) const { return (crack_[f] >> e) & 1u; }
  void set_crack(uint32_t f, int e);
  struct Corner {
    uint32_t face;
    uint8_t corner;
  };
  void fan(uint32_t v, std::vector<Corner>& out, bool& closed) const;
  void sectors(uint32_t v, std::vector<std::vector<Corner>>& out) const;
  Mesh surface() const;
  std::vector<std::array<uint32_t, 2>> crack_edges() const;
  std::vector<std::array<uint32_t, 2>> crack_edges_unsorted() const;
  std::vector<std::array<uint32_t, 2>> crack_edge_ids() const;
  std::vector<uint32_t> crack_vertex_ids() const;
  CrackStats stats(bool separation) const;

  // ---- crack_stress.cpp: separation, initial stress, relaxation ----
  struct CornerForce {
    Vec3 fp{0, 0, 0}, fm{0, 0, 0};  // tensile and compressive force on the corner's vertex
    double link = 0;                // length of the edge opposite the corner
    bool valid = false;             // the face has area
  };
  // A node's sums over its corners: the tensile and compressive forces, their m() terms, the link.
  struct NodeSum {
    Vec3 Fp{0, 0, 0}, Fm{0, 0, 0};
    Sym3 sum{0, 0, 0, 0, 0, 0};
    double link = 0;
    void add(const CornerForce& cf);
  };
  std::pair<Sym3, Sym3> plus_scratch(uint32_t f) const;
  void corner_forces(uint32_t f, int c, const std::pair<Sym3, Sym3>& parts, CornerForce& out) const;
  void cache_face(uint32_t f);
  double separation(const std::vector<Corner>& sector, Vec3* opening) const;
  double separation(const NodeSum& node, uint32_t vertex, Vec3* opening) const;
  double best_separation(uint32_t v, std::vector<Corner>* sector, Vec3* opening) const;
  std::vector<double> separation_stress() const;
  void set_face_stress(size_t face, const Sym3& stress);
  void apply_pattern(const StressPatternOptions& pattern);
  void apply_strokes(const std::vector<StressStroke>& strokes);
  std::vector<Sym3> face_curvature(bool absolute) const;
  void add_curvature_stress(double weight);
  void relax(int steps);

  // ---- crack_insertion.cpp ----
  bool split_edge(uint32_t face, int edge, double t, uint32_t* new_vertex, const uint32_t* given_id = nullptr);
  void wake(uint32_t v);
  void add_tip_stress(uint32_t v, const Vec3& opening, double amount);
  size_t crack_at(uint32_t v, double value, const std::vector<Corner>& sector, const Vec3& opening,
                  std::vector<uint32_t>& tips, size_t& split_count);
  void mark_crack_vertices(std::vector<uint8_t>& out) const;
  CrackStats iterate();

  // ---- crack_transfer.cpp ----
  void remove_face(uint32_t f);
  bool collapse_edge(uint32_t a, uint32_t b, CrackTransfer& transfer);
  bool follow_events(const std::vector<ComplexEvent>& events, const std::function<Vec3(uint32_t)>& position,
                     const CrackCoupling& coupling, CrackTransfer* transfer);
  void add_growth_stress(const std::vector<Vec3>& before, const CrackCoupling& coupling);
  Sym3 growth_increment(const Vec3& p0, const Vec3& p1, const Vec3& p2, uint32_t f, const Vec3& n,
                        const CrackCoupling& coupling, const Sym3* shape, bool tension_only) const;
  CrackTransfer update_surface(const Mesh& surface, const std::vector<uint32_t>& vertex_ids,
                               const std::vector<ComplexEvent>& events, const CrackCoupling& coupling);
  // The rebuild's parts: the old surface, the crack edges by id pair through the events (each with
  // its origin among the old crack edges), stress onto the new faces, cracks onto the new edges.
  struct OldSurface;
  struct CrackIds {
    std::unordered_map<uint64_t, uint32_t> by_pair;  // pair_key of ids -> index of the old crack edge
    std::vector<double> origin_length;               // per old crack edge
  };
  CrackIds crack_ids(const std::vector<ComplexEvent>& events, OldSurface& old, CrackTransfer& transfer);
  void carry_stress(const OldSurface& old, const CrackCoupling& coupling, CrackTransfer& transfer);
  void carry_cracks(const CrackIds& cracks, size_t id_count, CrackTransfer& transfer);

  CrackOptions options_;
  std::vector<Vec3> pos_;
  std::vector<uint32_t> ids_;
  std::vector<std::array<uint32_t, 3>> faces_;
  std::vector<std::array<int32_t, 3>> adj_;  // face across edge k = (v[k], v[k+1]), -1 on a boundary
  std::vector<uint8_t> crack_;               // bit k: edge k is a crack edge
  std::vector<Sym3> stress_;
  std::vector<Sym3> plus_, minus_;           // tensile and compressive parts, during an iteration's cracking
  std::vector<CornerForce> corner_force_;    // 3 per face, with plus_ and minus_
  std::vector<uint8_t> cached_;              // per face: plus_, minus_ and corner_force_ are current
  bool split_valid_ = false;
  std::vector<int32_t> vface_;               // one face per vertex
  std::unordered_map<uint32_t, Sym3> tips_;  // stress added at crack tips (by vertex id), until they crack
  std::vector<uint8_t> inert_;               // per vertex: cracking it changed nothing (until its fan changes)
  std::vector<uint8_t> wait_;                // by vertex id: iterations until the node is evaluated again
  std::vector<uint32_t> newly_cracked_;      // ids, since take_new_crack_vertex_ids
  uint32_t next_id_ = 0;
  double unit_ = 1;                          // a tenth of the bounding-box diagonal
  double mean_edge_ = 1;
  EdgeSplitter splitter_;
  CrackStats last_;
  // Per iteration, kept to save allocations.
  std::vector<uint8_t> scratch_need_, scratch_on_crack_;
  std::vector<NodeSum> scratch_sums_;
  std::vector<uint32_t> scratch_node_;
  // While following events: positions before the growth step, local index by vertex id.
  std::vector<Vec3> prev_;
  std::vector<uint32_t> index_of_;
};

}  // namespace formwerk::growth
