// Shape analysis and pattern ranking (thesis Sec. 4.4.1 and 4.4.3): RANSAC fits of an implicit box,
// ellipsoid and cone to surface samples, PCA axes, the proposed number of primitives per axis,
// and the three suggested fill patterns.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "formwerk/core/mesh.h"
#include "formwerk/core/pca.h"
#include "formwerk/stylize/patterns.h"

namespace formwerk::stylize {

enum class PrimitiveType { none, box, ellipsoid, cone };
const char* primitive_name(PrimitiveType type);

struct PrimitiveFit {
  PrimitiveType type = PrimitiveType::none;
  bool found = false;                          // a model with a consensus was found
  std::array<double, 3> center{0, 0, 0};       // box and ellipsoid centre; the cone's apex
  std::array<std::array<double, 3>, 3> axes{}; // box and ellipsoid frame; a cone's axes[0] points
                                               // from the apex into the cone
  std::array<double, 3> size{0, 0, 0};         // box half-extents, ellipsoid radii (mesh units);
                                               // cone: half-angle (radians), the base plane's
                                               // distance from the apex (0 = no base), 0
  double inliers = 0;  // fraction of the samples within the consensus threshold
  double rms = 0;      // root mean squared distance of all samples to the surface, fraction of the
                       // segment's bounding-box diagonal
};

struct AnalysisOptions {
  size_t samples = 1500;     // area-weighted surface samples (with their faces' normals)
  int iterations = 400;      // RANSAC hypotheses per primitive
  double threshold = 0.01;   // consensus distance, fraction of the bounding-box diagonal (the user's)
  double max_rms = 0.02;     // a fit counts only below this error, fraction of the diagonal ...
  double min_inliers = 0.6;  // ... and with at least this share of the samples in its consensus
  double count_scale = 8;    // primitives proposed along an axis: this x its extent / the diagonal
  uint64_t seed = 1;
};

struct SegmentAnalysis {
  PrimitiveFit box, ellipsoid, cone;
  PrimitiveType best = PrimitiveType::none;  // the fit with the lowest error, none if none counts
  PcaResult pca;                             // area-weighted surface PCA of the solid
  std::array<double, 3> extent{0, 0, 0};     // the solid's extent along the PCA axes, mesh units
  double diagonal = 0;                       // bounding-box diagonal, mesh units
  std::array<int, 3> counts{1, 1, 1};        // proposed primitives along each PCA axis
  std::array<PatternKind, 3> suggestions{};  // ranked, best first
};

// Throws formwerk::Error for a solid without area or absurd options. Deterministic.
SegmentAnalysis analyze_segment(const Mesh& solid, const AnalysisOptions& options = {});

// The ranking rules of Sec. 4.4.3 on an analysis: box-like -> planes (three similar spreads ->
// crossed planes; one dominant -> parallel planes along the main axis); ellipsoid- and cone-like ->
// rings and spirals; no implicit fit -> organic growth patterns.
std::array<PatternKind, 3> rank_patterns(const SegmentAnalysis& analysis);

// The analysis as JSON (type, errors, frame, PCA, counts, suggestions).
std::string analysis_json(const SegmentAnalysis& analysis, int indent = -1);

}  // namespace formwerk::stylize
