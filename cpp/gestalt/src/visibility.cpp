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
    : scene_(scene), elements_(el), options_(o) {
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
  const std::vector<Element>& el = elements_;
  const size_t n = el.size(), V = cameras_.size();
  for (const Candidate& c : cands)
    for (uint32_t m : c.members)
      if (m >= n) throw Error("a candidate refers to an element that does not exist");
  // Each candidate's geometry on its own, and its bounds.
  std::vector<Mesh> group_mesh(cands.size());
  std::vector<Bounds> group_bounds(cands.size());
  parallel_for(cands.size(), [&](size_t c) {
    std::vector<uint32_t> idx;
    for (uint32_t m : cands[c].members)
      for (uint32_t t : el[m].triangles)
        for (int k = 0; k < 3; ++k) idx.push_back(scene_.triangles[3 * size_t(t) + k]);
    group_mesh[c] = with_triangles(scene_, idx);
    group_bounds[c] = bounds(group_mesh[c]);
  });
  const double r = radius_, ps = pixel_;
  const int R = options_.resolution;
  // Per view and element: its bounds' rectangle in eye space (x0, y0, x1, y1).
  std::vector<std::array<double, 4>> rects;
  if (fitted_) {
    rects.resize(V * n);
    parallel_for(V, [&](size_t vi) {
      for (size_t e = 0; e < n; ++e) {
        const Bounds& b = el[e].bounds;
        std::array<double, 4> q{1e300, 1e300, -1e300, -1e300};
        for (int corner = 0; corner < 8; ++corner) {
          const std::array<double, 4> p{corner & 1 ? b.max[0] : b.min[0], corner & 2 ? b.max[1] : b.min[1],
                                        corner & 4 ? b.max[2] : b.min[2], 1.0};
          const std::array<double, 4> x = transform(cameras_[vi].view, p);
          q = {std::min(q[0], x[0]), std::min(q[1], x[1]), std::max(q[2], x[0]), std::max(q[3], x[1])};
        }
        rects[vi * n + e] = q;
      }
    });
  }
  std::vector<std::vector<uint32_t>> scratch(V);
  std::vector<double> tau(V * cands.size(), 0.0);
  parallel_for(V, [&](size_t vi) {
    const Camera& cam = cameras_[vi];
    const double* visible = &visible_[vi * n];
    const double* alone = &alone_[vi * n];
    for (size_t c = 0; c < cands.size(); ++c) {
      const Candidate& k = cands[c];
      const Bounds& gb = group_bounds[c];
      if (gb.empty) continue;
      if (!fitted_) {
        // Any camera: the group rendered alone in the full view.
        RasterOptions fo;
        fo.width = fo.height = R;
        fo.alpha_test = false;
        fo.coverage_only = true;
        const double area = double(rasterize(group_mesh[c], cam, fo).covered_pixels());
        double sum_alone = 0, shown = 0;
        for (uint32_t m : k.members) sum_alone += alone[m], shown += visible[m];
        const double rho = sum_alone > 0 ? std::min(1.0, area / sum_alone) : 0.0;
        const double sigma = area > 0 ? std::min(1.0, shown / area) : 0.0;
        tau[vi * cands.size() + c] = rho * sigma;
        continue;
      }
      double sum_alone = 0, shown = 0;
      for (uint32_t m : k.members) sum_alone += alone[m], shown += visible[m];
      // Members whose screen rectangles do not overlap cover the sum of their own projected areas:
      // rho is 1 without a render.
      const std::array<double, 4>* rect = &rects[vi * n];
      bool overlap = false;
      {
        std::vector<uint32_t>& order = scratch[vi];
        order.assign(k.members.begin(), k.members.end());
        std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return rect[a][0] < rect[b][0]; });
        // Sweep along x; an active rectangle ends at its x1.
        std::vector<uint32_t> active;
        for (uint32_t m : order) {
          size_t w = 0;
          for (uint32_t a : active)
            if (rect[a][2] > rect[m][0]) active[w++] = a;
          active.resize(w);
          for (uint32_t a : active)
            if (rect[a][1] < rect[m][3] && rect[m][1] < rect[a][3]) {
              overlap = true;
              break;
            }
          if (overlap || active.size() > 64) {
            overlap = true;  // a crowded sweep: render instead
            break;
          }
          active.push_back(m);
        }
      }
      if (!overlap) {
        tau[vi * cands.size() + c] = sum_alone > 0 ? std::min(1.0, shown / sum_alone) : 0.0;
        continue;
      }
      // The group's pixel rectangle in this view: the group is rendered alone into that window at
      // the scene render's pixel size.
      double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
      for (uint32_t m : k.members)
        xmin = std::min(xmin, rect[m][0]), ymin = std::min(ymin, rect[m][1]), xmax = std::max(xmax, rect[m][2]),
        ymax = std::max(ymax, rect[m][3]);
      const int x0 = std::clamp(int(std::floor((xmin + r) / ps)), 0, R - 1), x1 = std::clamp(int(std::floor((xmax + r) / ps)), 0, R - 1);
      const int y0 = std::clamp(int(std::floor((r - ymax) / ps)), 0, R - 1), y1 = std::clamp(int(std::floor((r - ymin) / ps)), 0, R - 1);
      Camera crop = cam;
      crop.set_orthographic(-r + x0 * ps, -r + (x1 + 1) * ps, r - (y1 + 1) * ps, r - y0 * ps, r * 0.5, r * 3.5);
      RasterOptions co;
      co.width = x1 - x0 + 1;
      co.height = y1 - y0 + 1;
      co.alpha_test = false;
      co.coverage_only = true;
      const double area = double(rasterize(group_mesh[c], crop, co).covered_pixels());
      const double rho = sum_alone > 0 ? std::min(1.0, area / sum_alone) : 0.0;   // Eq. 5.8
      const double sigma = area > 0 ? std::min(1.0, shown / area) : 0.0;        // Eq. 5.9
      tau[vi * cands.size() + c] = rho * sigma;
    }
  });
  std::vector<double> out(cands.size(), 0.0);
  for (size_t c = 0; c < cands.size(); ++c) {
    double s = 0;
    for (size_t vi = 0; vi < V; ++vi) s += tau[vi * cands.size() + c];
    out[c] = s / double(V);  // Eq. 5.10
  }
  return out;
}

Visibility measure_visibility(const Mesh& scene, const std::vector<Element>& el, const std::vector<Candidate>& cands,
                              const VisibilityOptions& o) {
  const VisibilityMeter meter(scene, el, o);
  return {meter.element_visibility(), meter.dominance(cands)};
}

}  // namespace formwerk::gestalt
