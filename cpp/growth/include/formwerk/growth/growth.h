// Cambial growth on the deformable simplicial complex (thesis Sec. 6.4): the allometric Weibull speed,
// reaction-wood eccentricity, reversed growth, a user-painted growth field, obstacles, contact and
// growth-ring snapshots. GrowthSimulator keeps the state between steps (the web app calls step());
// grow() runs a whole simulation.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/growth/complex.h"
#include "formwerk/growth/cracks.h"

namespace formwerk::growth {

struct GrowthOptions {
  double speed = 0.01;       // SG (Table 6.1): displacement per step at s(t) = 1, in units of a tenth of
                             // the model's bounding-box diagonal (so 200 steps at the defaults add about
                             // 14% of the diagonal)
  double subdivision = 0.3;  // SL (Table 6.1): interface edges longer than 6 SL edge lengths are split,
                             // shorter than 1.5 SL collapsed (0.3: split above 1.8, collapse below 0.45)
  double c = 2.0;            // species parameter of the Weibull speed s(t) = c t^(c-1) exp(-t^c) (Eq. 6.2)
  bool allometric = true;    // false: constant speed s = 1 (e.g. to compare with an analytic offset)
  double age_start = 0.2;    // age t at the first step
  double age_step = 0.005;   // age added per step (200 steps: t from 0.2 to 1.2, around the peak at c = 2)
  double eccentricity = 0;   // e of Eq. 6.3: speed x (1 + e n.up); e < 0 softwood compression wood,
                             // e > 0 hardwood tension wood; |e| <= 1
  bool reverse = false;      // reversed growth (Sec. 6.4.3): negated speed plus a curvature term
  double curvature = 0.2;    // reversed growth: fraction of the umbrella (mean curvature) vector added per step
  double tangential_smoothing = 0.2;  // fraction of the tangential umbrella vector added to each
                             // interface vertex's motion per step (keeps interface triangles well shaped;
                             // UVs follow through the texture Jacobian)
  Vec3 up{0, 1, 0};          // the vertical for eccentricity (unit length)
  double edge_length = 0;    // target interface edge length, mesh units; 0 = the input's mean edge length
  double padding = 0;        // box margin, fraction of the diagonal; 0 = enough for 400 default steps
  int sub_iterations = 6;    // motion sub-iterations per step (Sec. 6.3.2)
};

// A stroke of the growth brush (Sec. 6.4.4), applied with a Gaussian fall-off around `center`.
struct GrowthBrush {
  Vec3 center{0, 0, 0};
  double radius = 0;         // mesh units; the Gaussian's sigma is radius / 2, nothing beyond radius
  double magnitude = 1;      // growth factor painted at the centre (1 = unchanged, 0 = no growth, 2 = double)
  Vec3 direction{0, 0, 0};   // growth direction painted at the centre; zero keeps the normal
};

struct StepStats {
  int step = 0;
  size_t interface_vertices = 0, interface_triangles = 0, tets = 0, frozen_vertices = 0, components = 0;
  double min_tet_quality = 0;
  double min_interface_angle_deg = 0;
  // The distributions (ComplexStats): 1st, 5th, 50th percentile; tets within 10% of the quality floor.
  std::array<double, 3> tet_quality_percentiles{0, 0, 0};
  std::array<double, 3> interface_angle_percentiles_deg{0, 0, 0};
  size_t tets_near_floor = 0;
  size_t inverted_tets = 0;
  double volume = 0;
  double speed = 0;  // s_e without the field, mesh units per step
  double ms = 0;     // wall time of the step (motion and quality passes), milliseconds
  DeformStats deform;
  // With bark cracking (GrowthSimulator::enable_cracks):
  bool cracks = false;
  double crack_ms = 0;     // wall time of the crack model this step (transfer, increments, iterations)
  CrackStats crack;        // after this step's iterations
  CrackTransfer transfer;  // what the transfer onto the remeshed surface carried over
};

class GrowthSimulator {
 public:
  // Throws formwerk::Error for bad input (open, non-manifold or self-intersecting meshes, obstacles
  // touching the model, NaN or absurd options).
  GrowthSimulator(const Mesh& model, const std::vector<Mesh>& obstacles = {}, const GrowthOptions& options = {});

  // One growth step; `full_stats` also counts inverted tets and the minimum quality over all tets
  // (O(total size); the step's ms excludes it).
  StepStats step(bool full_stats = true);
  // The counts of the current state (step, interface, tets, quality, volume) without a step, e.g. the
  // input's as step 0 of a run.
  StepStats current_stats() const;
  int steps_done() const { return steps_; }
  double age() const { return options_.age_start + options_.age_step * steps_; }
  double speed_at(double age) const;  // s(t), without SG

  void paint(const GrowthBrush& brush);
  void clear_field();
  // Per-vertex field: magnitude (1 = unchanged) and direction weight/vector, by vertex id.
  const std::vector<float>& field_magnitude() const { return magnitude_; }
  const std::vector<Vec3>& field_direction() const { return direction_; }

  const DeformableComplex& complex() const { return complex_; }
  const GrowthOptions& options() const { return options_; }
  // The current wood surface with normals (and UVs if the model had them). `magnification` (if given and
  // the model has UVs) receives per vertex how much larger a texture cell appears there than on the
  // input (its local texture scale over the input's at the same persistent vertex; new vertices
  // interpolate it), so 1 = as on the input and 2 = cells twice as large. A bark texture keeps a
  // constant cell size (Sec. 6.4.6) by sampling level log2(magnification) of a mip pyramid whose level
  // k repeats the base cell 2^k times per UV unit.
  Mesh surface(std::vector<uint32_t>* vertex_ids = nullptr, std::vector<float>* magnification = nullptr) const;
  // The events (splits, collapses, freezes) of the last step.
  const std::vector<ComplexEvent>& last_events() const { return last_events_; }

  // Bark cracking coupled to the growth (Sec. 6.5): from now on, after every step the crack model
  // follows the remeshed surface (stress and cracks by persistent vertex ids and the event log), adds
  // the coupling's stress increments and runs `coupling.iterations` crack iterations. Its crack vertices
  // and edges are vertices and edges of the complex (the complex splits the edges it crosses and never
  // collapses a crack vertex). Initial stress (patterns, strokes) goes through cracks().
  void enable_cracks(const CrackOptions& options = {}, const CrackCoupling& coupling = {});
  void set_crack_coupling(const CrackCoupling& coupling);
  // Drops the crack model (its cracks and stress) and unlocks its crack vertices in the complex.
  void disable_cracks();
  bool cracks_enabled() const { return bool(cracks_); }
  // Crack iterations without growth (e.g. after painting stress strokes); returns the last one's stats.
  CrackStats crack_iterations(int count);
  CrackSimulator* cracks();  // null unless enabled
  const CrackSimulator* cracks() const { return cracks_.get(); }
  // The surface with the crack geometry displaced into it (crack_geometry(); the surface itself when
  // cracking is off). `magnification` as in surface(), interpolated onto the refined vertices;
  // `crack_depth` per output vertex (0 away from cracks).
  Mesh cracked_surface(const CrackGeometryOptions& geometry = {}, std::vector<float>* magnification = nullptr,
                       std::vector<float>* crack_depth = nullptr) const;
  // The cracks as polylines of undisplaced surface points (mesh units).
  std::vector<std::vector<Vec3>> crack_lines() const;

 private:
  void follow_events(bool append = false);
  void add_counts(StepStats& st) const;
  void attach_splitter();
  std::unique_ptr<CrackSimulator> cracks_;
  CrackCoupling coupling_;
  GrowthOptions options_;
  DeformableComplex complex_;
  double unit_ = 0;  // a tenth of the bounding-box diagonal
  std::vector<float> reference_scale_;  // local texture scale of the input, by vertex id (splits interpolate)
  int steps_ = 0;
  std::vector<float> magnitude_;
  std::vector<Vec3> direction_;
  InterfaceGeometry geometry_;
  std::vector<Vec3> displacement_;
  std::vector<ComplexEvent> last_events_;
};

struct GrowRun {
  int steps = 200;
  int rings_every = 0;          // > 0: a snapshot of the surface every N steps (and the input as ring 0)
  bool check_invariants = false;  // run the full invariant checker after every step (throws on failure)
  int frames_every = 0;         // > 0: on_frame gets the surface at step 0 and every N steps (animation)
  std::function<void(int step, const Mesh& surface, const std::vector<float>& magnification)> on_frame;
  std::vector<GrowthBrush> field;  // painted before the first step
  std::function<bool(int step, int steps)> progress;  // return false to cancel (throws Cancelled)
  std::function<void(const StepStats&)> on_step;  // the input's counts as step 0, then each step's stats as it ends
  std::function<bool()> stop;  // polled after each step: true ends the run there, with the steps done
                               // (GrowResult::stopped; the surface is the last finished step's)
  // Bark cracking (Sec. 6.5): with `cracks`, the frames and the result are the displaced crack geometry.
  bool cracks = false;
  CrackOptions crack;
  CrackCoupling coupling;
  StressPatternOptions pattern;      // initial stress: a species pattern ...
  std::vector<StressStroke> strokes;  // ... and strokes painted on the input
  CrackGeometryOptions crack_geometry;
};

struct GrowResult {
  Mesh surface;                      // with cracks: the displaced crack geometry
  std::vector<std::vector<Vec3>> crack_lines;  // with cracks: the cracks as polylines
  std::vector<float> magnification;  // texture magnification per surface vertex (empty without UVs)
  std::vector<StepStats> steps;
  std::vector<Mesh> rings;  // the nested snapshots, oldest first
  bool stopped = false;     // GrowRun::stop ended the run before its last step
};

GrowResult grow(const Mesh& model, const std::vector<Mesh>& obstacles, const GrowthOptions& options, const GrowRun& run);

// Local texture scale per vertex: sqrt(world area / UV area) over the vertex's triangles (mesh units
// per UV unit; 0 where undefined or without UVs). As the surface grows its parametrisation stretches
// and this grows: see GrowthSimulator::surface's texture magnification (Sec. 6.4.6).
std::vector<float> local_texture_scale(const Mesh& mesh);

// One step's stats as a JSON object on one line: {"step":1,"interface_vertices":N,...} (the CLI's
// --stats writes one per line, JSON Lines).
std::string step_stats_json(const StepStats& step);

}  // namespace formwerk::growth
