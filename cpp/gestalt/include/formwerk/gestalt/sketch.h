// Sketch interpretation (thesis Sec. 5.5.2-5.5.3): strokes drawn over a view of the scene become
// stroke sets (by time gap and proximity); their shapes choose the abstraction operator (closed or
// zig-zag sets: embracing; single strokes over a regular structure: visual summarization with one
// exemplar per stroke set; both kinds together: base-shape substitution); the group they mean is the
// candidate whose projected hull best matches the sketch's 2-D alpha shape (F1 of the two areas,
// weighed by how much of the group the view shows), and Eq. 5.13 makes it win the graph cut.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/core/rasterizer.h"
#include "formwerk/gestalt/grouping.h"
#include "formwerk/gestalt/operators.h"
#include "formwerk/gestalt/transfer.h"

namespace formwerk::gestalt {

struct SketchPoint {
  double x = 0, y = 0;  // canvas pixels, y = 0 at the top row
  double t = 0;         // seconds (any origin)
};

struct Stroke {
  std::vector<SketchPoint> points;  // in drawing order
};

struct Sketch {
  Camera camera;                 // the view the strokes were drawn over
  int width = 0, height = 0;     // canvas pixels; the camera's clip space maps onto them
  std::vector<Stroke> strokes;
};

// A sketch file: {"width": W, "height": H, "camera": CAMERA, "strokes": [{"points": [[x, y, t], ...]}]}
// (t optional: a stroke without times starts one second after the previous one ends). CAMERA is
// {"view": [16], "projection": [16]} (column-major, as three.js's matrixWorldInverse and
// projectionMatrix), or {"eye": [3], "target": [3], "up": [3], "fov": degrees, "near": n, "far": f}
// (perspective; "fov" 0 or absent with "height_world": h gives an orthographic view h units tall).
// Throws formwerk::Error for malformed JSON, missing fields, non-finite numbers, absurd sizes.
Sketch parse_sketch(const std::string& json);
// A camera object of that form (also the --view file of the CLI).
Camera parse_camera(const std::string& json, double aspect);

enum class StrokeShape { line, closed, zigzag };
const char* stroke_shape_name(StrokeShape shape);

struct StrokeSet {
  std::vector<uint32_t> strokes;  // indices into Sketch::strokes, in time order
  StrokeShape shape = StrokeShape::line;
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // canvas pixels
};

struct SketchOptions {
  double time_gap = 0.5;        // s: a stroke begun within this of the previous one's end ...
  double join_distance = 0.03;  // ... and within this x the canvas diagonal of its set joins the set
  double closed_gap = 0.2;      // a stroke (or set) is closed when its ends are nearer than this x its length
  double reversal_angle = 1.0;  // radians: turns this sharp, alternating in direction, zig-zag
  int zigzag_reversals = 1;     // changes of turning direction that make a set space-filling (a Z
                                // has one); so do 3 or more strokes in one set
  int mask_size = 256;          // coverage masks: pixels along the canvas's longer side
  double intent_weight = 0.2;   // wc of Eq. 5.13
  double inside_recall = 0.6;   // a stroke set mostly (this much) inside the group counts as one exemplar
  size_t gallery = 4;           // alternatives returned at most
  double gallery_ratio = 0.5;   // ... each scoring at least this x the best
  EmbraceShape embrace_shape = EmbraceShape::convex_hull;  // box where the hull is flat
  double min_feature = 0;       // summarization: smallest gap between exemplars, mesh units
  double relief = 0.3;          // base-shape substitution: depth kept by the bas-relief
};

// Stroke sets of a sketch, in time order. Throws formwerk::Error for absurd options.
std::vector<StrokeSet> stroke_sets(const Sketch& sketch, const SketchOptions& options = {});

using SketchOperator = AbstractionOperator;
inline const char* sketch_operator_name(SketchOperator op) { return abstraction_operator_name(op); }

struct SketchTarget {
  uint32_t candidate = 0;   // index into the grouping's candidates
  // Thesis naming (Fig. 5.11): precision = the part of the group's projected hull the sketch
  // covers, recall = the part of the sketch inside the hull.
  double precision = 0, recall = 0, f1 = 0;
  double visible = 0;       // the part of the group's members this view shows, [0, 1]
  double score = 0;         // f1 x visible
  size_t exemplar_sets = 0; // stroke sets lying inside the group (recall >= inside_recall)
};

struct SketchReading {
  std::vector<StrokeSet> sets;
  SketchOperator op = SketchOperator::embrace;
  std::vector<SketchTarget> targets;  // best first; only groups the sketch touches (recall > 0)
                                      // and, for summarization, regularity groups
  double seconds = 0;                 // wall time of the reading (stroke sets, coverage, targets)
};

// Reads a sketch against a grouping of the scene. Throws formwerk::Error for a sketch without
// strokes or canvas, or one that touches no group.
SketchReading read_sketch(const Mesh& scene, const GroupingResult& grouping, const Sketch& sketch,
                          const SketchOptions& options = {});

struct SketchAbstraction {
  SketchTarget target;
  SketchOperator op = SketchOperator::embrace;
  std::vector<uint32_t> members;  // the elements abstracted
  size_t exemplars = 0;           // summarization: exemplars kept
  double exemplar_scale = 0;      // summarization: width relative to a member (0 = extent kept)
  Point3 toward_viewer{0, 0, 0};  // base shape: the direction it faces
  Regrouping regrouping;          // the conjoining with the target reweighted (Eq. 5.13)
  Mesh mesh;                      // the abstracted scene
  double regroup_seconds = 0;     // wall time of the reweighted graph cut
  double operator_seconds = 0;    // wall time of the operator
};

// The gallery: one abstraction per target of the reading that scores at least gallery_ratio x the
// best (at most `gallery`), best first; targets that abstract the same elements as a better one
// are left out. Targets whose operator cannot apply (e.g. a hull of flat
// members) are skipped; throws formwerk::Error when none applies.
// reading: the sketch's reading with the same options, when already made (else it is read here).
std::vector<SketchAbstraction> abstract_by_sketch(const Mesh& scene, const GroupingResult& grouping, const Sketch& sketch,
                                                  const GroupingOptions& grouping_options = {},
                                                  const SketchOptions& options = {}, const SketchReading* reading = nullptr);

// The alternative's abstraction repeated on every copy of its group (find_transfers), merged into
// one scene. The base shape faces the sketch's viewer as in the alternative.
TransferredAbstraction transfer_sketch_abstraction(const Mesh& scene, const GroupingResult& grouping, const Sketch& sketch,
                                                   const SketchAbstraction& alternative, const SketchOptions& options = {},
                                                   const TransferOptions& transfer = {});

// JSON of a reading and its gallery (the CLI's and the web app's report): stroke sets, operator,
// ranked targets, and per alternative its target, operator, members and element count.
std::string sketch_json(const SketchReading& reading, const std::vector<SketchAbstraction>& gallery,
                        const GroupingResult& grouping);

}  // namespace formwerk::gestalt
