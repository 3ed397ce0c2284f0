// The deformable simplicial complex (DSC; Misztal and Baerentzen, ACM TOG 2012), written for cambial
// growth (thesis Sec. 6.3.2): a tetrahedral mesh of a padded box in which the model's surface is the
// interface between wood and air tets. Interface vertices move to destinations as far as they can
// without inverting a tet (exact orientation tests), the mesh around them is re-tessellated locally
// (face removal, edge removal, collapse) and the motion continues; quality passes then keep the
// interface at a target resolution and the tets well shaped.
//
// Storage is index-based and allocation-free per operation: tets hold four positively oriented vertex
// indices and the tet opposite each vertex; vertices are never reused, so a vertex index is a
// persistent id (an interface face is identified by its three vertex ids). Every split, collapse and
// freeze is logged for attribute transfer (UVs here, bark stress in the crack model).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk::growth {

using Vec3 = std::array<double, 3>;

enum Label : uint8_t { kAir = 0, kWood = 1, kObstacle = 2 };

struct ComplexOptions {
  double padding = 0.3;        // box margin on each side, fraction of the model's (and obstacles') diagonal
  double edge_length = 0;      // target interface edge length, mesh units; 0 = mean input edge length
  double min_quality = 0.02;   // moves and collapses never make a tet worse than this, unless it already
                               // was (quality 6 sqrt(2) V / l_rms^3; flips only improve)
  double sliver_quality = 0.12;  // tets below this are improved by flips, smoothing and collapses
  double contact_gap = 0.15;   // fronts stop this far (fraction of the edge length) from an obstacle or
                               // another part of the front, and are frozen there (precise contact)
  double split_length = 1.8;   // interface edges longer than this many edge lengths are split
  double collapse_length = 0.45;  // interface edges shorter than this many edge lengths are collapsed
  double ahead_split = 4;      // DSC's thickening: an edge from the interface into the region the front
                               // moves into (the air when growing, the wood when shrinking) longer than
                               // this many split lengths is split, so the coarse vertices ahead never
                               // gather fans of the front's faces (0 = off)
  int volume_sign = 0;         // +1: no collapse may shrink the wood (growth), -1: none may enlarge it
                               // (reversed growth), 0: either; set per deform() by the simulator
};

struct ComplexEvent {
  enum Kind : uint8_t { kSplit = 0, kCollapse = 1, kFreeze = 2 };
  Kind kind = kSplit;
  uint32_t a = 0, b = 0;  // split: the edge's ends; collapse: a removed, b kept; freeze: a
  uint32_t c = 0;         // split: the new vertex (at a + t (b - a)); collapse: unused
  float t = 0.5f;
};

struct InvariantReport {
  bool ok = true;
  std::string message;          // the first violation found
  size_t inverted_tets = 0;     // tets that are not positively oriented (exact test)
  size_t asymmetric_links = 0;  // neighbour links that do not point back across the same face
  size_t duplicate_tets = 0;
  size_t open_interface_edges = 0;        // interface edges without exactly two interface faces
  size_t non_manifold_interface_vertices = 0;  // interface vertices whose faces are not one disk
  size_t bad_vertex_links = 0;  // a vertex's incident tet does not contain it
  size_t stale_qualities = 0;   // a tet's cached quality or interface-face bits differ from their recomputed values
};

struct ComplexStats {
  size_t tets = 0;
  size_t vertices = 0;
  size_t interface_vertices = 0;
  size_t interface_triangles = 0;
  size_t frozen_vertices = 0;
  double min_tet_quality = 0;      // over the wood and air tets (obstacle tets never change: a thin
                                   // plate's are as flat as the plate)
  double min_interface_angle_deg = 0;  // smallest angle of an interface triangle
  double wood_volume = 0;
  size_t components = 0;
  size_t inverted_tets = 0;        // exact test; 0 always           // connected components of the interface
  // The distributions behind the minima: the 1st, 5th and 50th percentile of the tet quality (wood and
  // air tets) and of each interface triangle's smallest angle (degrees), and how many tets lie within
  // 10% above the quality floor (ComplexOptions::min_quality: a move stops where a tet would cross it).
  std::array<double, 3> tet_quality_percentiles{0, 0, 0};
  std::array<double, 3> interface_angle_percentiles_deg{0, 0, 0};
  size_t tets_near_floor = 0;
  // The most tets around one free vertex (not on the interface, box or an obstacle) in the air [0] and
  // in the wood [1]. About 20-40 in a well-shaped mesh; hundreds where a coarse vertex gathered a fan of
  // the front's faces.
  std::array<size_t, 2> max_free_vertex_tets{0, 0};
};

// Per-vertex geometry of the interface (index by vertex id; zero away from the interface).
struct InterfaceGeometry {
  std::vector<Vec3> normals;    // outward unit normals, area-weighted over the incident interface faces
  std::vector<Vec3> laplacian;  // umbrella vector: mean over the incident faces of the opposite edge's
                                // midpoint minus the vertex (when asked for)
  std::vector<std::array<double, 6>> uv_jacobian;  // du/dx as a 2x3 matrix (row-major), the area-weighted
                                // mean of the incident faces' (when asked for and the complex has UVs)
};

// What one deform() did.
struct DeformStats {
  size_t moved = 0;         // vertices that reached their destination
  size_t blocked = 0;       // vertices that stopped short (they continue next time)
  size_t frozen = 0;        // vertices frozen at an obstacle, another front or the box this time
  size_t flips = 0, edge_removals = 0, multi_face_removals = 0, collapses = 0, splits = 0, smoothed = 0;
  size_t sub_iterations = 0;
  // Wall time of deform()'s phases, milliseconds: moving the vertices through their stars (with their
  // flips and removals), splitting and collapsing interface edges, improving the bad tets left.
  double motion_ms = 0, remesh_ms = 0, improve_ms = 0;
};

class DeformableComplex {
 public:
  // The model (closed, manifold, not self-intersecting; several components allowed) becomes wood; each
  // obstacle (closed) becomes obstacle tets that never change. Throws formwerk::Error for bad input.
  DeformableComplex(const Mesh& model, const std::vector<Mesh>& obstacles = {}, const ComplexOptions& options = {});

  const ComplexOptions& options() const { return options_; }
  double edge_length() const { return edge_length_; }
  void set_edge_length(double length);  // the target interface edge length for the quality passes
  void set_volume_sign(int sign) { options_.volume_sign = sign > 0 ? 1 : (sign < 0 ? -1 : 0); }

  // Vertices (persistent ids: never reused; dead ones stay as holes).
  size_t vertex_capacity() const { return pos_.size(); }
  bool alive(uint32_t v) const { return !(flags_[v] & kDeadFlag); }
  bool is_interface(uint32_t v) const { return flags_[v] & kInterfaceFlag; }
  bool is_frozen(uint32_t v) const { return flags_[v] & (kFrozenFlag | kHullFlag | kObstacleFlag); }
  const Vec3& position(uint32_t v) const { return pos_[v]; }
  const std::vector<uint32_t>& interface_vertices() const { return interface_list_; }  // may hold dead ids
  // Per-vertex UVs (2 per vertex), carried by interface vertices; empty when the model had none.
  const std::vector<float>& uvs() const { return uv_; }
  void freeze(uint32_t v);

  // Outward area-weighted normals of the interface vertices (index by vertex id; zero elsewhere).
  void interface_normals(std::vector<Vec3>& out) const;
  // Normals, umbrella vectors and texture Jacobians of the interface vertices in one pass over the
  // interface faces (see InterfaceGeometry).
  void interface_geometry(InterfaceGeometry& out, bool laplacian, bool uv_jacobian) const;

  // Moves every interface vertex v with displacement[v] != 0 towards position + displacement as far as
  // the complex allows this time (Sec. 6.3.2), then runs the quality passes around the touched
  // vertices. displacement is indexed by vertex id (vertex_capacity() entries).
  // With `geometry` (computed before this call, with normals and UV Jacobians) and UVs, the tangential
  // part of each vertex's motion moves its UVs through the texture Jacobian (Sec. 6.4.6); normal
  // motion keeps them.
  DeformStats deform(const std::vector<Vec3>& displacement, const InterfaceGeometry* geometry = nullptr,
                     int max_sub_iterations = 6);
  // Quality passes alone, over every tet (e.g. once after construction).
  void improve_all();
  // Splits the interface edge (a, b) at a + t (b - a), t in (0, 1), without lowering any tet below the
  // quality floor (logged as a split event). Returns the new vertex, or UINT32_MAX when (a, b) is not an
  // interface edge or a half would be too flat. Used by the crack model, whose vertices the complex has.
  uint32_t split_interface_edge(uint32_t a, uint32_t b, double t);
  // A locked vertex is never collapsed away (crack vertices; their edges are the cracks).
  void lock(uint32_t v);
  void unlock(uint32_t v);
  bool is_locked(uint32_t v) const { return flags_[v] & kLockedFlag; }

  // The wood's surface, outward, welded, with UVs if present; `vertex_ids` (if given) receives the
  // persistent id of every output vertex.
  Mesh interface_mesh(std::vector<uint32_t>* vertex_ids = nullptr) const;
  // The tets of one label as a closed boundary surface would need more; this gives the tets' faces of
  // the interface and of the obstacles as one mesh with two elements ("wood", "obstacle").
  Mesh obstacle_mesh() const;

  InvariantReport check() const;  // O(total size); for tests and the CLI's --check
  ComplexStats stats() const;
  double wood_volume() const;

  // Events since the last take_events() (splits, collapses, freezes), oldest first.
  std::vector<ComplexEvent> take_events();
  const std::vector<ComplexEvent>& events() const { return events_; }

  size_t tet_count() const { return tet_count_; }

  // Internal, public for the tests: one tet's data.
  struct Tet {
    int32_t v[4];   // positively oriented
    int32_t n[4];   // tet opposite v[i], -1 on the box
    double q;       // cached quality (exact sign; see quality in geometry.h), kept current by every change
    uint8_t label;
    uint8_t dead;
    uint32_t mark;  // scratch stamp
    float tried;    // quality when improving it last failed (0: never tried); it is retried only when worse
  };
  const std::vector<Tet>& tets() const { return tets_; }

 private:
  static constexpr uint8_t kInterfaceFlag = 1, kHullFlag = 2, kFrozenFlag = 4, kObstacleFlag = 8, kLockedFlag = 16, kDeadFlag = 128;
  friend struct ComplexOps;

  ComplexOptions options_;
  double edge_length_ = 0;
  std::vector<Vec3> pos_;
  std::vector<int32_t> vtet_;   // one incident tet per vertex
  std::vector<uint8_t> flags_;
  std::vector<uint32_t> vmark_; // scratch stamp per vertex
  std::vector<float> uv_;
  std::vector<Tet> tets_;
  std::vector<int32_t> free_tets_;
  std::vector<uint8_t> iface_;  // per tet: bit f set when it is wood and the tet across face f is air
  uint8_t iface_bits(size_t t) const;  // recomputed from the labels
  size_t tet_count_ = 0;
  std::vector<uint32_t> interface_list_;
  std::vector<ComplexEvent> events_;
  uint32_t stamp_ = 0;
  std::vector<Vec3> target_;
  std::vector<uint32_t> wmark_;   // work-list membership stamp per vertex
  std::vector<uint32_t> topo_;    // stamp: the vertex's star changed by an operation in this deform()
  std::vector<Vec3> checked_at_;  // where the vertex was when its interface edges were last checked
  std::vector<float> slack_;      // then: how far its edge lengths were from the split and collapse lengths
  std::vector<uint8_t> stuck_;    // deform() calls in a row that left the vertex blocked where it was
  std::vector<uint32_t> work_;    // vertices whose stars changed since the quality passes last ran
  std::vector<int32_t> work_tets_;  // tets created or reshaped since then
  std::vector<uint32_t> tmark_;   // work-list membership stamp per tet
  uint32_t work_stamp_ = 1;
  // Scratch buffers reused by every operation (no allocation once warm).
  std::vector<int32_t> s_star_, s_star2_, s_queue_, s_cavity_, s_work_;
  std::vector<uint32_t> s_verts_;
  std::vector<int32_t> s_new_;
  std::vector<double> s_q_;       // qualities of a star with one vertex moved
  mutable std::vector<double> face_weight_;  // scratch of interface_geometry()
};

}  // namespace formwerk::growth
