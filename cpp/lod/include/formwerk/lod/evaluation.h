// Visual evaluation of simplified trees against the full model (Kratt et al., thesis Sec. 3.4):
// precision, recall and F1 of covered pixels over Poisson-disk view directions, plus the measures
// that silhouette F1 alone misses (coverage error, a close-up perspective test, popping between
// levels).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/core/rasterizer.h"

namespace formwerk::lod {

enum class ReferenceMode {
  alpha,     // leaf textures alpha-tested (at each material's cutoff, glTF default 0.5): what a viewer shows
  polygons,  // every triangle opaque, textures ignored: the thesis's setting
};

struct SilhouetteOptions {
  ReferenceMode mode = ReferenceMode::alpha;
  int resolution = 512;                 // pixels per image side for precision/recall
  double min_geodesic_distance = 0.1;   // between view directions, radians (thesis: 0.1)
  bool upper_hemisphere = false;        // only directions from above the horizon (y >= 0)
  uint64_t seed = 1;                    // of the view directions
  double frame_margin = 1.02;           // the image spans the reference's bounding sphere x this
  int coverage_resolution = 128;        // pixels per side for the coverage error
  int coverage_samples = 4;             // n x n samples per pixel for the coverage error
  size_t max_views = 0;                 // 0 = every sampled direction; else the first max_views
};

struct ViewScore {
  std::array<double, 3> direction{0, 0, 0};  // unit vector from the model's centre to the eye
  double precision = 0;                      // tp / (tp + fp); 0 when the test image is empty
  double recall = 0;                         // tp / (tp + fn)
  double f1 = 0;                             // 2PR / (P + R); 0 when P + R = 0
  double coverage_error = 0;                 // sum |c_ref - c_test| / sum c_ref at coverage_resolution
};

struct Distribution {
  double mean = 0, min = 0, q1 = 0, median = 0, q3 = 0, max = 0;  // quartiles by linear interpolation
};

struct SilhouetteReport {
  std::vector<ViewScore> views;
  Distribution f1;
  Distribution precision;
  Distribution recall;
  Distribution coverage_error;
};

// Both meshes are rendered with the same orthographic cameras, framed by the reference.
// Throws formwerk::Error for an empty reference or absurd options.
SilhouetteReport evaluate_silhouettes(const Mesh& reference, const Mesh& test, const SilhouetteOptions& options = {});

// Several test meshes against one reference (rendered once per view); one report per test.
std::vector<SilhouetteReport> evaluate_silhouettes(const Mesh& reference, const std::vector<const Mesh*>& tests,
                                                   const SilhouetteOptions& options = {});
std::vector<SilhouetteReport> evaluate_close_up(const Mesh& reference, const std::vector<const Mesh*>& tests,
                                                const SilhouetteOptions& options = {}, double distance_in_radii = 1.5);

// One view with a given camera: precision, recall, F1 (coverage_error left 0).
ViewScore score_view(const Mesh& reference, const Mesh& test, const Camera& camera, const RasterOptions& raster);

// Close-up perspective views (60 degree field of view) with the eye at `distance_in_radii` crown
// radii from the crown's centre, over upper-hemisphere directions at least 0.6 rad apart. The crown
// is the reference's leaves (elements named "leaves"/"leaf..."), or the whole model.
SilhouetteReport evaluate_close_up(const Mesh& reference, const Mesh& test, const SilhouetteOptions& options = {},
                                   double distance_in_radii = 1.5);

Distribution summarize(std::vector<double> values);

// The orthographic camera evaluate_silhouettes uses for a view direction (unit vector from the
// reference's centre to the eye): framed by the reference's bounding sphere x margin.
Camera evaluation_camera(const Mesh& reference, const std::array<double, 3>& toward_eye, double margin = 1.02);

// The precision/recall picture of one view as in the thesis's Fig. 3.3: RGBA8, light grey (200)
// true positives, grey (128) false negatives, black false positives, transparent elsewhere.
std::vector<uint8_t> precision_recall_image(const Mesh& reference, const Mesh& test, const Camera& camera,
                                            const RasterOptions& raster);

// JSON: {views, f1, precision, recall, coverage_error (each {mean, min, q1, median, q3, max}),
// per_view: [{direction, precision, recall, f1, coverage_error}] when per_view}.
std::string report_json(const SilhouetteReport& report, bool per_view, int indent = 2);

}  // namespace formwerk::lod
