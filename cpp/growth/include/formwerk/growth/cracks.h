// Bark cracking (thesis Sec. 6.5) after Iben and O'Brien ("Generating surface crack patterns", SCA 2006):
// a stress tensor per surface triangle, relaxed from high to low stress; the separation tensor
// (O'Brien and Hodgins 1999) at every node; a node whose separation stress exceeds the material's
// threshold cracks perpendicular to the tensor's largest eigenvector, the crack edge snapping onto an
// existing edge within the snap angle or splitting the edge it crosses; stress added at the new crack
// tips makes cracks propagate rather than nucleate everywhere.
//
// The surface keeps its connectivity: a crack is a set of marked edges, and the "nodes" of the stress
// model are the fans of triangles around a vertex that the crack edges separate (a vertex in the middle
// of a crack is two nodes, one per side; a crack tip is one). So the crack model can run on the closed
// interface of the growth complex, whose vertices and edges the cracks then are (CrackSimulator::
// set_edge_splitter), and stress and cracks follow the complex's remeshing by persistent vertex ids
// and its event log (CrackSimulator::update_surface). crack_geometry() turns the cracks into displaced,
// refined geometry for display and export.
//
// Units: stress is dimensionless (strain at unit stiffness): a surface stretched by 10% and not allowed
// to relax carries stress 0.1. The separation stress of a node is its separation tensor's largest
// eigenvalue times 2 pi over the node's link length (the sum of the edges opposite it), so a uniaxial
// tension s gives separation stress s at a node inside the surface, whatever the mesh resolution
// (a uniform isotropic stress s gives pi s / 4).
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/core/vec.h"
#include "formwerk/growth/complex.h"

namespace formwerk::growth {

// A symmetric 3x3 tensor in world coordinates: xx, yy, zz, xy, xz, yz.
using Sym3 = std::array<double, 6>;

struct CrackOptions {
  double threshold = 0.2;          // material toughness tau: a node cracks when its separation stress exceeds it
  int cracks_per_iteration = 10;   // CPI (Table 6.2): at most this many new crack edges per iteration
  int relaxation_steps = 1;        // RPI (Table 6.2): relaxation steps per iteration (0-5 in the thesis)
  double tip_stress = 0.4;         // alpha (Table 6.2, [0, 1]): share of a failing node's separation stress
                                   // added along its opening direction at each new crack tip (kept there,
                                   // by vertex id, until the tip cracks on)
  double snap_angle = 0.4 * kPi;  // ESA (Table 6.2, [0, pi] radians): within a fan
                                   // corner of angle theta, a new crack edge snaps onto the nearer of the
                                   // corner's two edges when it lies within (ESA / pi) * theta / 2 of it;
                                   // 0 never snaps (always splits the crossed edge), pi always snaps
  double relaxation_rate = 0.5;    // (0, 1]: fraction of a Jacobi step of the elastic equilibrium per
                                   // relaxation step (stress flows to free crack faces, not along the surface)
};

// Predefined initial stress for species-like bark patterns (Fig. 6.13).
enum class StressPattern {
  kNone,        // equilibrium (no stress): the default
  kVertical,    // tension around the vertical axis: cracks run vertically (e.g. oak, pine)
  kHorizontal,  // tension along the vertical: horizontal cracks (e.g. birch, cherry)
  kMixed        // both, the horizontal part at 60%: a net of short cracks (e.g. plane, locust)
};

struct StressPatternOptions {
  StressPattern pattern = StressPattern::kNone;
  double stress = 0;       // magnitude; 0 = 1.5 x the threshold
  double noise = 0.3;      // relative seeded variation of the magnitude per triangle, [0, 1]
  Vec3 up{0, 1, 0};        // the vertical (unit length)
  uint64_t seed = 1;
};

// A stroke painted on the surface (Fig. 6.12): every triangle whose centre lies within `radius` of the
// polyline gets the outer product of the in-plane vector orthogonal to the stroke as its stress, so the
// crack follows the stroke.
struct StressStroke {
  std::vector<Vec3> points;  // the stroke on (or near) the surface, mesh units; at least 2
  double radius = 0;         // mesh units; 0 = twice the mean edge length
  double stress = 0;         // magnitude; 0 = 2 x the threshold
};

// How growth turns into stress (Sec. 6.5, "the displacement of a triangle barycenter between
// subsequent time steps" through a user-set mapping, plus the curvature tensor).
struct CrackCoupling {
  enum class Mapping {
    kNormalGrowth,  // linear in the barycenter's displacement along the normal, d: stress += gain x d x the
                    // triangle's curvature tensor (the stretch of a surface moving along its normals: on a
                    // trunk of radius r, d / r around it and nothing along it). Tangential motion and
                    // remeshing add nothing. The default.
    kStrain,        // stress += gain x the strain of the whole motion (the gradient of the vertices'
                    // displacement over the triangle, tangential smoothing included)
    kTensionOnly    // as kStrain, only the stretching part (negative principal strains dropped)
  };
  Mapping mapping = Mapping::kNormalGrowth;
  double gain = 1.0;           // >= 0
  double curvature = 0.0;      // W >= 0: each step adds W x |curvature tensor| (Cohen-Steiner and Morvan)
                               // x a tenth of the bounding-box diagonal: strongly curved regions crack more
  int iterations = 1;          // crack iterations (CPI, RPI) per growth step
};

struct CrackStats {
  size_t crack_edges = 0;
  size_t crack_components = 0;   // connected components of crack edges (one per crack)
  double crack_length = 0;       // total, mesh units
  double max_stress = 0;         // the largest separation stress of any node that can still crack (nodes
                                 // whose every crack direction lies along an existing crack are left
                                 // out); after iterate(): of the nodes it evaluated, at its start (nodes
                                 // below 75% of the threshold are evaluated every second or fourth
                                 // iteration), so an iteration that inserts nothing reports at most
                                 // the threshold
  double total_stress = 0;       // sum over triangles of area x the Frobenius norm of the stress
  size_t new_edges = 0;          // crack edges inserted by the last iteration
  size_t split_edges = 0;        // ... of which split an edge (the rest snapped onto one)
};

// What update_surface carried over from the previous surface.
struct CrackTransfer {
  size_t faces_carried = 0;        // faces found again by their three vertex ids
  size_t faces_interpolated = 0;   // faces without a predecessor: stress from the neighbourhood
  size_t edges_carried = 0;        // crack edges present before and after
  size_t edges_split = 0;          // crack edges split by the remeshing (both halves stay cracks)
  size_t edges_collapsed = 0;      // crack edges gone because an end was collapsed into the other
  size_t edges_lost = 0;           // crack edges gone without an event that explains it (should be 0)
  double length_before = 0;        // crack length before, mesh units
  double length_carried = 0;       // length now on edges descended from the edges before
  bool rebuilt = false;            // update_surface (a rebuild from the interface) rather than follow_events
};

class CrackSimulator {
 public:
  // `surface`: manifold triangles (closed or with boundary), welded. `vertex_ids`: persistent ids per
  // vertex (default: the indices); the growth complex's ids let update_surface follow its remeshing.
  // Throws formwerk::Error for bad input or options.
  explicit CrackSimulator(const Mesh& surface, const CrackOptions& options = {}, std::vector<uint32_t> vertex_ids = {});
  ~CrackSimulator();
  CrackSimulator(CrackSimulator&&) noexcept;
  CrackSimulator& operator=(CrackSimulator&&) noexcept;

  const CrackOptions& options() const;
  void set_options(const CrackOptions& options);  // validated

  // Initial stress (added to what is there).
  void apply_pattern(const StressPatternOptions& pattern);
  void apply_strokes(const std::vector<StressStroke>& strokes);
  void add_curvature_stress(double weight);  // W x |curvature tensor| x a tenth of the diagonal
  void set_face_stress(size_t face, const Sym3& stress);  // projected onto the face's plane
  const Sym3& face_stress(size_t face) const;

  // One iteration: the nodes above the threshold crack (largest first, up to CPI edges, tips re-checked
  // at once), then RPI relaxation steps.
  CrackStats iterate();
  void relax(int steps);

  // Growth coupling. The splitter splits the edge (a, b) (persistent ids) at a + t (b - a) wherever the
  // surface lives (the complex) and gives the new vertex's id, or returns false (then the crack snaps
  // or waits). Without one, edges are split in this simulator's own surface, new ids after the largest.
  using EdgeSplitter = std::function<bool(uint32_t a, uint32_t b, double t, uint32_t* new_id)>;
  void set_edge_splitter(EdgeSplitter splitter);
  // The surface after a growth step: faces found by their vertex ids keep their stress (projected onto
  // their new plane) plus the coupling's increment; new faces take the area-weighted stress of the old
  // faces around their vertices (or their split parents); crack edges follow splits and collapses.
  CrackTransfer update_surface(const Mesh& surface, const std::vector<uint32_t>& vertex_ids,
                               const std::vector<ComplexEvent>& events, const CrackCoupling& coupling);

  // The same, in place: applies the complex's events (splits and collapses, in order) to this surface,
  // then takes the new positions by id (`position`). Much cheaper than a rebuild. Returns false when
  // an event does not fit this surface (the surface may then be partly updated: the caller calls
  // update_surface with the same events, which rebuilds it).
  bool follow_events(const std::vector<ComplexEvent>& events, const std::function<Vec3(uint32_t id)>& position,
                     const CrackCoupling& coupling, CrackTransfer* transfer = nullptr);

  // The current surface (its positions and triangles; new crack vertices included) and ids.
  Mesh surface() const;
  const std::vector<uint32_t>& vertex_ids() const;
  size_t face_count() const;
  // Crack edges as pairs of indices into surface()'s vertices, and as pairs of persistent ids.
  std::vector<std::array<uint32_t, 2>> crack_edges() const;
  std::vector<std::array<uint32_t, 2>> crack_edge_ids() const;
  // The persistent ids of the vertices whose interface edges must not be collapsed (crack vertices).
  std::vector<uint32_t> crack_vertex_ids() const;
  // The ids of the vertices that became crack vertices since the last call (for locking them).
  std::vector<uint32_t> take_new_crack_vertex_ids();
  // Separation stress of the most stressed node at each vertex (0 at none).
  std::vector<double> separation_stress() const;
  CrackStats stats() const;
  // Mean edge length of the surface it was made from, mesh units (the scale of crack widths).
  double mean_edge_length() const;

 private:
  struct State;  // the surface, its stress and cracks, and per-iteration scratch (src/crack_state.h)
  std::unique_ptr<State> s_;
};

struct CrackGeometryOptions {
  double width = 0;          // widest opening of a crack, mesh units; 0 = 1.2 x the mean edge length
  double depth = 0.6;        // depth at the crack line over the local width
  double noise = 0.35;       // relative seeded variation of width and depth along the crack, [0, 1]
  int refine_levels = 2;     // 1-to-4 refinements of the triangles near cracks before displacement (0-3)
  uint64_t seed = 1;
  bool check_intersections = true;  // find self-intersections (CGAL) and make the cracks there shallower
                                    // until there are none (the depth is also capped by the local curvature)
};

// The displaced crack geometry (Sec. 6.5): crack edges grouped into connected components; the width at
// a crack vertex grows with its distance along the crack to the component's nearest endpoint (cracks
// open most in the middle); the triangles near cracks are refined, then every vertex within half the
// local width of a crack moves inwards along its normal in a V-shaped profile whose depth follows the
// width, both modulated by seeded noise. The result is closed and manifold if the surface is.
// UVs and materials are kept (new vertices interpolate UVs). `crack_depth` (if given) receives each
// output vertex's displacement depth (0 away from cracks); `attribute` (one value per input vertex, e.g.
// the texture magnification) comes back interpolated onto the output's vertices in `attribute_out`.
Mesh crack_geometry(const Mesh& surface, const std::vector<std::array<uint32_t, 2>>& crack_edges,
                    const CrackGeometryOptions& options = {}, std::vector<float>* crack_depth = nullptr,
                    const std::vector<float>* attribute = nullptr, std::vector<float>* attribute_out = nullptr);

// The stats as JSON: {"crack_edges", "crack_components", "crack_length", "max_stress", "total_stress",
// "new_crack_edges"} (the CLI and the wasm module report them so).
std::string crack_stats_json(const CrackStats& stats);

// Names as the CLI and the wasm module take them; throw formwerk::Error for others.
StressPattern stress_pattern_from_name(const std::string& name);  // none, vertical, horizontal, mixed
CrackCoupling::Mapping stress_mapping_from_name(const std::string& name);  // normal, strain, tension
// Strokes from JSON: [{"points": [[x,y,z], ...], "radius": r, "stress": s}, ...], or that array as
// {"strokes": [...]}. Throws formwerk::Error for anything else.
std::vector<StressStroke> stress_strokes_from_json(const std::string& json);

// Crack edges grouped into polylines (each a list of vertex indices; a closed loop repeats its first).
std::vector<std::vector<uint32_t>> crack_polylines(const std::vector<std::array<uint32_t, 2>>& crack_edges);

// Continuity of cracks between two states, measured on their polylines (positions): the share of the
// crack length in `before` that lies within `tolerance` (mesh units) of a crack in `after`. Each segment
// of `before` is sampled at a spacing of at most tolerance / 2. 1 when `before` has no length.
double crack_length_matched(const std::vector<std::vector<Vec3>>& before, const std::vector<std::vector<Vec3>>& after,
                            double tolerance);

}  // namespace formwerk::growth
