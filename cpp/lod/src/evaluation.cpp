// Precision and recall of rendered pixels after Neubert et al. as used in Kratt et al. (thesis
// Sec. 3.4, Eq. 3.5-3.6), over Poisson-disk view directions (min. distance 0.1).
#include "formwerk/lod/evaluation.h"
#include "formwerk/lod/options.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "formwerk/core/error.h"
#include "formwerk/core/parallel.h"
#include "formwerk/core/sphere_sampling.h"

#include <nlohmann/json.hpp>

namespace formwerk::lod {

namespace {

Camera framed_camera(const Vec3& center, double radius, const Vec3& toward_eye) {
  Vec3 eye{center[0] + 3 * radius * toward_eye[0], center[1] + 3 * radius * toward_eye[1],
           center[2] + 3 * radius * toward_eye[2]};
  Vec3 up = std::fabs(toward_eye[1]) > 0.999 ? Vec3{0, 0, -1} : Vec3{0, 1, 0};
  Camera c = Camera::look_at(eye, center, up);
  c.set_orthographic(-radius, radius, -radius, radius, radius, 5 * radius);
  return c;
}

bool is_leaf_name(const std::string& n) {
  std::string s = n;
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
  return s.find("leaf") != std::string::npos || s.find("leaves") != std::string::npos ||
         s.find("needle") != std::string::npos || s.find("foliage") != std::string::npos;
}

void check_options(const SilhouetteOptions& o) {
  lod_evaluate_schema().check("resolution", o.resolution);
  lod_evaluate_schema().check("coverageResolution", o.coverage_resolution);
  if (o.coverage_samples < 1 || o.coverage_samples > 16) throw Error("coverage samples must be between 1 and 16");
  if (!(o.frame_margin >= 1 && o.frame_margin <= 10)) throw Error("frame margin must be between 1 and 10");
}

double coverage_error(const RasterResult& ref, const RasterResult& test) {
  double diff = 0, total = 0;
  for (size_t p = 0; p < ref.coverage.size(); ++p) {
    diff += std::fabs(double(ref.coverage[p]) - double(test.coverage[p]));
    total += ref.coverage[p];
  }
  return total > 0 ? diff / total : 0;
}

}  // namespace

Distribution summarize(std::vector<double> v) {
  Distribution d;
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    double x = q * double(v.size() - 1);
    size_t i = size_t(std::floor(x));
    size_t j = std::min(v.size() - 1, i + 1);
    return v[i] + (v[j] - v[i]) * (x - double(i));
  };
  double sum = 0;
  for (double x : v) sum += x;
  d.mean = sum / double(v.size());
  d.min = v.front();
  d.max = v.back();
  d.q1 = at(0.25);
  d.median = at(0.5);
  d.q3 = at(0.75);
  return d;
}

namespace {
ViewScore compare(const RasterResult& a, const RasterResult& b) {
  size_t tp = 0, fp = 0, fn = 0;
  for (size_t p = 0; p < a.coverage.size(); ++p) {
    const bool in_ref = a.coverage[p] > 0, in_test = b.coverage[p] > 0;
    tp += in_ref && in_test;
    fp += !in_ref && in_test;
    fn += in_ref && !in_test;
  }
  ViewScore s;
  s.precision = tp + fp ? double(tp) / double(tp + fp) : 0;
  s.recall = tp + fn ? double(tp) / double(tp + fn) : (tp + fp ? 0 : 1);
  s.f1 = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0;
  if (tp + fp + fn == 0) s.precision = s.recall = s.f1 = 1;  // both empty: identical
  return s;
}
}  // namespace

// Silhouettes need coverage alone (the same samples as a full render, without its depth work).
static RasterOptions coverage_only(RasterOptions o) {
  o.coverage_only = true;
  return o;
}

ViewScore score_view(const Mesh& reference, const Mesh& test, const Camera& camera, const RasterOptions& raster) {
  return compare(rasterize(reference, camera, coverage_only(raster)), rasterize(test, camera, coverage_only(raster)));
}

Camera evaluation_camera(const Mesh& reference, const std::array<double, 3>& d, double margin) {
  Bounds b = bounds(reference);
  if (reference.triangles.empty() || b.empty) throw Error("the reference model is empty");
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(n > 0)) throw Error("the view direction must be non-zero");
  if (!(margin >= 1 && margin <= 10)) throw Error("frame margin must be between 1 and 10");
  return framed_camera(b.center(), std::max(1e-12, b.diagonal() / 2) * margin, {d[0] / n, d[1] / n, d[2] / n});
}

std::vector<uint8_t> precision_recall_image(const Mesh& reference, const Mesh& test, const Camera& camera,
                                            const RasterOptions& raster) {
  RasterResult a = rasterize(reference, camera, coverage_only(raster));
  RasterResult b = rasterize(test, camera, coverage_only(raster));
  std::vector<uint8_t> img(a.coverage.size() * 4, 0);
  for (size_t p = 0; p < a.coverage.size(); ++p) {
    const bool in_ref = a.coverage[p] > 0, in_test = b.coverage[p] > 0;
    if (!in_ref && !in_test) continue;
    const uint8_t g = in_ref && in_test ? 200 : (in_ref ? 128 : 0);
    img[4 * p] = img[4 * p + 1] = img[4 * p + 2] = g;
    img[4 * p + 3] = 255;
  }
  return img;
}

static SilhouetteReport finish(std::vector<ViewScore> views);

// Scores every test mesh for every direction with the camera `camera_for(direction)` gives; the
// reference is rendered once per view.
template <typename CameraFor>
static std::vector<SilhouetteReport> score_views(const Mesh& reference, const std::vector<const Mesh*>& tests,
                                                 const SilhouetteOptions& o,
                                                 const std::vector<std::array<double, 3>>& dirs, CameraFor camera_for) {
  RasterOptions px;
  px.width = px.height = o.resolution;
  px.alpha_test = o.mode == ReferenceMode::alpha;
  px.coverage_only = true;
  RasterOptions cov = px;
  cov.width = cov.height = o.coverage_resolution;
  cov.samples_per_axis = o.coverage_samples;
  std::vector<std::vector<ViewScore>> views(tests.size(), std::vector<ViewScore>(dirs.size()));
  parallel_for(dirs.size(), [&](size_t k) {
    const Camera cam = camera_for(dirs[k]);
    const RasterResult ref = rasterize(reference, cam, px);
    const RasterResult ref_cov = rasterize(reference, cam, cov);
    for (size_t i = 0; i < tests.size(); ++i) {
      ViewScore s = compare(ref, rasterize(*tests[i], cam, px));
      s.direction = dirs[k];
      s.coverage_error = coverage_error(ref_cov, rasterize(*tests[i], cam, cov));
      views[i][k] = s;
    }
  });
  std::vector<SilhouetteReport> out;
  for (auto& v : views) out.push_back(finish(std::move(v)));
  return out;
}

static SilhouetteReport finish(std::vector<ViewScore> views) {
  SilhouetteReport r;
  std::vector<double> f1, p, rc, ce;
  for (const ViewScore& v : views) {
    f1.push_back(v.f1);
    p.push_back(v.precision);
    rc.push_back(v.recall);
    ce.push_back(v.coverage_error);
  }
  r.f1 = summarize(f1);
  r.precision = summarize(p);
  r.recall = summarize(rc);
  r.coverage_error = summarize(ce);
  r.views = std::move(views);
  return r;
}

SilhouetteReport evaluate_silhouettes(const Mesh& reference, const Mesh& test, const SilhouetteOptions& o) {
  return evaluate_silhouettes(reference, std::vector<const Mesh*>{&test}, o).front();
}

SilhouetteReport evaluate_close_up(const Mesh& reference, const Mesh& test, const SilhouetteOptions& o,
                                   double distance_in_radii) {
  return evaluate_close_up(reference, std::vector<const Mesh*>{&test}, o, distance_in_radii).front();
}

std::vector<SilhouetteReport> evaluate_silhouettes(const Mesh& reference, const std::vector<const Mesh*>& tests,
                                                   const SilhouetteOptions& o) {
  check_options(o);
  Bounds b = bounds(reference);
  if (reference.triangles.empty() || b.empty) throw Error("the reference model is empty");
  SphereSamplingOptions so;
  so.min_geodesic_distance = o.min_geodesic_distance;
  so.seed = o.seed;
  so.upper_hemisphere_only = o.upper_hemisphere;
  std::vector<std::array<double, 3>> dirs = poisson_disk_sphere(so);
  if (o.max_views > 0 && dirs.size() > o.max_views) dirs.resize(o.max_views);
  const Vec3 center = b.center();
  const double radius = std::max(1e-12, b.diagonal() / 2) * o.frame_margin;
  return score_views(reference, tests, o, dirs, [&](const std::array<double, 3>& d) { return framed_camera(center, radius, d); });
}

std::vector<SilhouetteReport> evaluate_close_up(const Mesh& reference, const std::vector<const Mesh*>& tests,
                                                const SilhouetteOptions& o, double distance_in_radii) {
  check_options(o);
  if (!(distance_in_radii > 1 && distance_in_radii < 100)) throw Error("close-up distance must be between 1 and 100 crown radii");
  if (reference.triangles.empty()) throw Error("the reference model is empty");
  // Crown: the bounding box of the leaf elements, if the model names any.
  Bounds crown;
  for (size_t t = 0; t < reference.triangle_count(); ++t) {
    const uint32_t e = reference.element_of(t);
    if (e >= reference.element_names.size() || !is_leaf_name(reference.element_names[e])) continue;
    for (int i = 0; i < 3; ++i) {
      const uint32_t v = reference.triangles[3 * t + i];
      for (int k = 0; k < 3; ++k) {
        double x = reference.positions[3 * v + k];
        crown.min[k] = crown.empty ? x : std::min(crown.min[k], x);
        crown.max[k] = crown.empty ? x : std::max(crown.max[k], x);
      }
      crown.empty = false;
    }
  }
  if (crown.empty) crown = bounds(reference);
  const Vec3 c = crown.center();
  const double r = std::max(1e-12, crown.diagonal() / 2);
  SphereSamplingOptions so;
  so.min_geodesic_distance = 0.6;
  so.seed = o.seed;
  so.upper_hemisphere_only = true;
  std::vector<std::array<double, 3>> dirs = poisson_disk_sphere(so);
  if (o.max_views > 0 && dirs.size() > o.max_views) dirs.resize(o.max_views);
  return score_views(reference, tests, o, dirs, [&](const std::array<double, 3>& d) {
    const double dist = distance_in_radii * r;
    Vec3 eye{c[0] + dist * d[0], c[1] + dist * d[1], c[2] + dist * d[2]};
    Vec3 up = std::fabs(d[1]) > 0.999 ? Vec3{0, 0, -1} : Vec3{0, 1, 0};
    Camera cam = Camera::look_at(eye, c, up);
    cam.set_perspective(60, 1, dist * 0.01, dist + 3 * r);
    return cam;
  });
}

namespace {
nlohmann::ordered_json distribution_json(const Distribution& d) {
  return {{"mean", d.mean}, {"min", d.min}, {"q1", d.q1}, {"median", d.median}, {"q3", d.q3}, {"max", d.max}};
}
}  // namespace

std::string report_json(const SilhouetteReport& r, bool per_view, int indent) {
  nlohmann::ordered_json j;
  j["views"] = r.views.size();
  j["f1"] = distribution_json(r.f1);
  j["precision"] = distribution_json(r.precision);
  j["recall"] = distribution_json(r.recall);
  j["coverage_error"] = distribution_json(r.coverage_error);
  if (per_view) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const ViewScore& v : r.views)
      a.push_back({{"direction", v.direction}, {"precision", v.precision}, {"recall", v.recall}, {"f1", v.f1},
                   {"coverage_error", v.coverage_error}});
    j["per_view"] = a;
  }
  return j.dump(indent);
}

}  // namespace formwerk::lod
