// Semantic features (thesis Sec. 4.4.2, Fig. 4.7): repetitive structures such as floors and window
// columns, found from a few strokes the user draws on the surface. Sharp edges (faces whose
// normals differ by more than 80 degrees) are chained into straight paths; a stroke picks the path
// it follows, and the paths with the same orientation and length, regularly spaced across the
// stroke on the same facade, are its repetition. Plane patterns can then be aligned to it
// (PatternOptions::families).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk::stylize {

struct SharpEdgeOptions {
  double angle = 80;         // degrees between the normals of an edge's faces above which it is sharp
                             // (boundary edges of open surfaces are sharp too)
  double straightness = 10;  // degrees a path may turn from one edge to the next and stay one path
};

// A straight chain of incident sharp edges.
struct SharpPath {
  std::array<double, 3> start{0, 0, 0}, end{0, 0, 0};  // its ends, mesh units
  std::array<double, 3> direction{1, 0, 0};            // unit, start to end
  double length = 0;                                   // |end - start|, mesh units
  std::vector<uint32_t> edges;                         // into sharp_edges' result
};

struct SharpEdges {
  std::vector<std::array<double, 3>> points;       // welded vertex positions
  std::vector<std::array<uint32_t, 2>> edges;      // sharp edges, into points
  std::vector<std::array<std::array<double, 3>, 2>> normals;  // per sharp edge: its two faces' unit
                                                              // normals (a boundary edge's twice)
  std::vector<SharpPath> paths;                    // longest first
};

// The model's sharp edges (its faces welded by position) chained into straight paths. Throws
// formwerk::Error for an empty model or absurd angles.
SharpEdges sharp_edges(const Mesh& model, const SharpEdgeOptions& options = {});

struct RepetitionOptions {
  double orientation_tolerance = 15;  // degrees between a path and the stroke (and the stroked path)
  double length_tolerance = 0.25;     // relative difference of a copy's length from the stroked path's
  double stroke_distance = 0.02;      // farthest a stroke's points may lie from the path it marks on
                                      // average, fraction of the model's bounding-box diagonal, and
                                      // at most a quarter of the stroke's length; at least half of
                                      // its points must lie beside the path, not beyond it
  double facade_tolerance = 0.05;     // farthest a copy may lie off the stroked facade's plane, fraction
                                      // of the diagonal
  double spacing_tolerance = 0.005;   // how far a copy may miss its place in the regular spacing,
                                      // fraction of the diagonal (and at most a tenth of the spacing)
  int min_copies = 3;                 // copies in the run, the stroked path included (a rhythm
                                      // needs three; 2 accepts any pair)
  SharpEdgeOptions sharp;
};

struct Repetition {
  std::array<double, 3> direction{1, 0, 0};  // unit: along the stroked edges (the floors' direction)
  std::array<double, 3> normal{0, 0, 1};     // unit: the facade's normal under the stroke (the face
                                             // nearest it, or either face of the stroked edge:
                                             // the one whose copies run longest)
  std::array<double, 3> axis{0, 1, 0};       // unit: across the stroke on the facade (normal x direction)
  double spacing = 0;                        // between consecutive copies along axis, mesh units
  double origin = 0;                         // axis . x of the stroked path, mesh units
  std::vector<double> positions;             // axis . x of every copy in the run, ascending
  uint32_t stroked_path = 0;                 // into SharpEdges::paths
  std::vector<uint32_t> paths;               // every path of the copies (into SharpEdges::paths)
};

// The repetition of the sharp path a stroke (points on the surface, in drawing order) follows:
// the longest run of copies spaced evenly across it, the stroked path included. Throws
// formwerk::Error for a stroke of fewer than two distinct points or with non-finite points, no
// sharp path along the stroke, or no regularly spaced copy of it.
Repetition detect_repetition(const Mesh& model, const SharpEdges& sharp, const std::vector<std::array<double, 3>>& stroke,
                             const RepetitionOptions& options = {});

// JSON for the CLI and the web app: {direction, normal, axis, spacing, origin, positions, count,
// edges: [[x0,y0,z0,x1,y1,z1], ...]} (the copies' sharp edges, for display).
std::string repetition_json(const Repetition& r, const SharpEdges& sharp, int indent = -1);

}  // namespace formwerk::stylize
