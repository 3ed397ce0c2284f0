#include "formwerk/gestalt/visibility.h"

#include <algorithm>
#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/parallel.h"
#include "formwerk/core/rasterizer.h"
#include "formwerk/core/sphere_sampling.h"
#include "formwerk/core/transform.h"

namespace formwerk::gestalt {

VisibilityMeter::VisibilityMeter(const Mesh& scene, const std::vector<Element>& el, const VisibilityOptions& o)
    : elements_(el), options_(o) {
  if (o.views < 1 || o.views > 2000) throw Error("visibility views must be between 1 and 2000");
  if (o.resolution < 16 || o.resolution > 2048) throw Error("visibility resolution must be between 16 and 2048 pixels");
  const size_t n = el.size(), nt = scene.triangle_count();
  std::vector<int32_t> tri_elem(nt, -1);
  for (const Element& e : el)
    for (uint32_t t : e.triangles) {
      if (t >= nt || e.id >= n) throw Error("an element refers to a triangle outside the scene");
      tri_elem[t] = int32_t(e.id);
    }
  // Per element: its faces' area vectors (area x unit normal).
  std::vector<std::vector<Point3>> area_vectors(n);
  for (const Element& e : el)
    for (uint32_t t : e.triangles) {
      const float* a = &scene.positions[3 * size_t(scene.triangles[3 * size_t(t)])];
      const float* b = &scene.positions[3 * size_t(scene.triangles[3 * size_t(t) + 1])];
      const float* c = &scene.positions[3 * size_t(scene.triangles[3 * size_t(t) + 2])];
      const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
      const double v[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
      area_vectors[e.id].push_back({0.5 * (u[1] * v[2] - u[2] * v[1]), 0.5 * (u[2] * v[0] - u[0] * v[2]), 0.5 * (u[0] * v[1] - u[1] * v[0])});
    }
  bounds_ = bounds(scene);
  radius_ = std::max(bounds_.diagonal() / 2, 1e-12);
  pixel_ = 2 * radius_ / o.resolution;  // orthographic_fit frames [-r, r] on both axes
  std::vector<std::array<double, 3>> directions;
  if (o.cameras.empty()) {
    directions = poisson_disk_sphere(SphereSamplingOptions{});
    if (directions.size() > size_t(o.views)) directions.resize(size_t(o.views));
    for (const auto& d : directions) cameras_.push_back(Camera::orthographic_fit(bounds_, d));
  } else {
    if (o.cameras.size() > 2000) throw Error("visibility takes at most 2000 cameras");
    for (const Camera& c : o.cameras)
      for (int i = 0; i < 16; ++i)
        if (!std::isfinite(c.view[size_t(i)]) || !std::isfinite(c.projection[size_t(i)])) throw Error("a visibility camera is not finite");
    cameras_ = o.cameras;
    fitted_ = false;
  }
  const size_t V = cameras_.size();
  visible_.assign(V * n, 0);
  alone_.assign(V * n, 0);
  std::vector<double> frac(V * n, -1.0);
  parallel_for(V, [&](size_t vi) {
    RasterOptions ro;
    ro.width = ro.height = o.resolution;
    ro.alpha_test = false;
    const RasterResult full = rasterize(scene, cameras_[vi], ro);
    double* visible = &visible_[vi * n];
    double* alone = &alone_[vi * n];
    for (int32_t t : full.triangle_id)
      if (t >= 0 && tri_elem[size_t(t)] >= 0) visible[tri_elem[size_t(t)]] += 1;
    const Mat4 clip = multiply(cameras_[vi].projection, cameras_[vi].view);
    for (size_t e = 0; e < n; ++e) {
      double s = 0;
      if (fitted_) {
        const std::array<double, 3>& d = directions[vi];
        for (const Point3& a : area_vectors[e]) s += std::fabs(a[0] * d[0] + a[1] * d[1] + a[2] * d[2]);
        s /= pixel_ * pixel_;
      } else {
        // Any camera: the faces' projected areas in pixels (faces reaching behind the eye skipped).
        for (uint32_t t : el[e].triangles) {
          std::array<double, 2> q[3];
          bool ok = true;
          for (int k = 0; k < 3 && ok; ++k) {
            const float* p = &scene.positions[3 * size_t(scene.triangles[3 * size_t(t) + size_t(k)])];
            ok = project_to_window(clip, {p[0], p[1], p[2]}, o.resolution, o.resolution, q[k]);
          }
          if (ok) s += std::fabs((q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[2][0] - q[0][0]) * (q[1][1] - q[0][1])) / 2;
        }
      }
      alone[e] = (el[e].closed ? 0.5 : 1.0) * s;
      if (alone[e] >= 0.5) frac[vi * n + e] = std::min(1.0, visible[e] / alone[e]);
    }
  });
  // An element no view shows at all: fully visible by default among directions around the scene
  // (too small to measure), not visible for given cameras (outside their view).
  element_.assign(n, fitted_ ? 1.0 : 0.0);
  for (size_t e = 0; e < n; ++e) {
    double s = 0;
    size_t count = 0;
    for (size_t vi = 0; vi < V; ++vi)
      if (frac[vi * n + e] >= 0) s += frac[vi * n + e], ++count;
    if (count) element_[e] = s / double(count);
  }
}

std::vector<double> VisibilityMeter::dominance(const std::vector<Candidate>& cands) const {
  // Eq. 5.8 x 5.9: rho x sigma = area(K) / sum area(k_i) x area_T(K) / area(K), and the group's own
  // projected area cancels: tau = area_T(K) / sum area(k_i), the pixels where a member is in front
  // in the scene's render over the sum of the members' projected areas. A union is never larger
  // than the sum of its parts (rho <= 1) nor a visible part than the whole (sigma <= 1), so no
  // render of the group alone is needed (up to pixel rounding, which the clamp absorbs).
  const size_t n = elements_.size(), V = cameras_.size();
  for (const Candidate& c : cands)
    for (uint32_t m : c.members)
      if (m >= n) throw Error("a candidate refers to an element that does not exist");
  std::vector<double> out(cands.size(), 0.0);
  for (size_t c = 0; c < cands.size(); ++c) {
    double s = 0;
    for (size_t vi = 0; vi < V; ++vi) {
      double sum_alone = 0, shown = 0;
      for (uint32_t m : cands[c].members) sum_alone += alone_[vi * n + m], shown += visible_[vi * n + m];
      s += sum_alone > 0 ? std::min(1.0, shown / sum_alone) : 0.0;
    }
    out[c] = V ? s / double(V) : 0.0;  // Eq. 5.10
  }
  return out;
}

Visibility measure_visibility(const Mesh& scene, const std::vector<Element>& el, const std::vector<Candidate>& cands,
                              const VisibilityOptions& o) {
  const VisibilityMeter meter(scene, el, o);
  return {meter.element_visibility(), meter.dominance(cands)};
}

}  // namespace formwerk::gestalt
