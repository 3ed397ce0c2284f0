#include "formwerk/gestalt/elements.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "formwerk/core/error.h"
#include "formwerk/core/parallel.h"
#include "formwerk/core/pca.h"
#include "formwerk/core/random.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/surface_sampling.h"
#include "formwerk/core/vec.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_3.h>

namespace formwerk::gestalt {

namespace {

constexpr size_t kQuantiles = 64;


// Every edge (welded endpoints) used by exactly two of the element's triangles.
bool is_closed(const Mesh& m, const std::vector<uint32_t>& tris, const std::vector<uint32_t>& weld) {
  std::map<std::pair<uint32_t, uint32_t>, int> uses;
  for (uint32_t t : tris)
    for (int i = 0; i < 3; ++i) {
      uint32_t a = weld[m.triangles[3 * size_t(t) + i]], b = weld[m.triangles[3 * size_t(t) + (i + 1) % 3]];
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  for (const auto& [edge, n] : uses)
    if (n != 2) return false;
  return !uses.empty();
}

double enclosed_volume(const Mesh& m, const std::vector<uint32_t>& tris) {
  double v = 0;
  for (uint32_t t : tris) {
    const float* a = &m.positions[3 * size_t(m.triangles[3 * size_t(t)])];
    const float* b = &m.positions[3 * size_t(m.triangles[3 * size_t(t) + 1])];
    const float* c = &m.positions[3 * size_t(m.triangles[3 * size_t(t) + 2])];
    v += double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) - double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
         double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0]);
  }
  return std::fabs(v) / 6.0;
}

// What rigid motions and mirroring keep, in the element's triangle order: per triangle its three
// edge lengths and its corners' distances to the area-weighted centroid.
std::vector<double> congruence_key(const Mesh& m, const Element& e) {
  std::vector<double> key;
  key.reserve(6 * e.triangles.size());
  for (uint32_t t : e.triangles) {
    Point3 p[3];
    for (int k = 0; k < 3; ++k) {
      const float* v = &m.positions[3 * size_t(m.triangles[3 * size_t(t) + k])];
      p[k] = {v[0], v[1], v[2]};
    }
    for (int k = 0; k < 3; ++k) {
      key.push_back(std::sqrt(dist2(p[k], p[(k + 1) % 3])));
      key.push_back(std::sqrt(dist2(p[k], e.centroid)));
    }
  }
  return key;
}

}  // namespace

std::vector<Element> scene_elements(const Mesh& scene, const ElementOptions& o) {
  check_consistent(scene);
  if (scene.triangles.empty()) throw Error("the scene is empty");
  if (o.samples < 1 || o.samples > 100000) throw Error("samples per element must be between 1 and 100000");
  if (o.d2_samples < 2 || o.d2_samples > 100000) throw Error("D2 samples must be between 2 and 100000");
  if (o.d2_pairs < kQuantiles || o.d2_pairs > 10000000) throw Error("D2 pairs must be between 64 and 10M");
  if (!(o.thickness >= 0) || !(o.thickness < 1)) throw Error("the open-element thickness must be in [0, 1) of the scene size");
  // Named elements, else connected components.
  TriangleGroups parts = element_or_component_groups(scene);
  if (parts.triangles.empty()) throw Error("the scene has no triangle with area");
  std::vector<std::vector<uint32_t>>& groups = parts.triangles;
  const std::vector<std::string>& names = parts.names;

  const std::vector<uint32_t> weld = exact_weld_map(scene);
  const double diag = bounds(scene).diagonal();
  std::vector<std::vector<double>> key(groups.size());
  // Elements are independent (each draws from its own fresh stream): described in parallel.
  std::vector<Element> out(groups.size());
  parallel_for(groups.size(), [&](size_t g) {
    Element& e = out[g];
    e.id = uint32_t(g);
    e.name = names[g];
    e.triangles = std::move(groups[g]);
    e.bounds = bounds(scene, e.triangles);
    for (uint32_t t : e.triangles) e.area += triangle_area(scene, t);
    const PcaResult p = surface_pca(scene, e.triangles);
    e.centroid = p.mean;
    e.axes = p.axes;
    for (int k = 0; k < 3; ++k) e.spread[k] = std::sqrt(std::max(0.0, p.eigenvalues[k]));
    // Vertex extents along the axes.
    std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (uint32_t v : triangle_vertices(scene, e.triangles))
      for (int k = 0; k < 3; ++k) {
        double s = 0;
        for (int c = 0; c < 3; ++c) s += (scene.positions[3 * size_t(v) + c] - p.mean[c]) * p.axes[k][c];
        lo[k] = std::min(lo[k], s);
        hi[k] = std::max(hi[k], s);
      }
    for (int k = 0; k < 3; ++k) e.extents[k] = hi[k] - lo[k];
    {
      using K = CGAL::Exact_predicates_inexact_constructions_kernel;
      std::vector<K::Point_3> pts, extreme;
      for (uint32_t v : triangle_vertices(scene, e.triangles, &weld))
        pts.emplace_back(scene.positions[3 * size_t(v)], scene.positions[3 * size_t(v) + 1], scene.positions[3 * size_t(v) + 2]);
      try {
        if (pts.size() > 8) CGAL::extreme_points_3(pts, std::back_inserter(extreme));
      } catch (...) {
        extreme.clear();  // degenerate (flat) point sets: keep them all
      }
      if (extreme.size() < 4) extreme = pts;
      for (const K::Point_3& q : extreme) e.hull_points.push_back({q.x(), q.y(), q.z()});
      std::sort(e.hull_points.begin(), e.hull_points.end());  // an order independent of CGAL's
    }
    e.closed = is_closed(scene, e.triangles, weld);
    e.volume = e.closed ? enclosed_volume(scene, e.triangles) : e.area * o.thickness * diag;
    // Samples: every element draws from the same fresh stream, so an element's descriptors do not
    // depend on the others, and rigid or mirrored copies with the same tessellation get the same
    // samples in their own frame (their D2 distributions agree exactly).
    Random local(o.seed);
    e.samples = sample_surface(scene, e.triangles, o.samples, local);
    key[g] = congruence_key(scene, e);
  });
  // Congruent copies (the same tessellation up to a rigid motion or mirroring: instanced windows,
  // columns) share one shape class: their keys agree within 1e-4 of the element's size (copies
  // placed far out, where float rounding exceeds that, get classes of their own). The D2
  // distribution, the costly descriptor, is drawn once per class by its first element, and the
  // class's PCA spreads are that element's.
  std::vector<uint32_t> first;  // per class
  {
    std::vector<std::pair<double, uint32_t>> by_area;
    for (const Element& e : out) by_area.emplace_back(e.area, e.id);
    std::sort(by_area.begin(), by_area.end());
    for (Element& e : out) {
      if (e.shape_class >= 0) continue;
      e.shape_class = int32_t(first.size());
      first.push_back(e.id);
      const double tol = 1e-4 * e.bounds.diagonal();
      auto it = std::lower_bound(by_area.begin(), by_area.end(), std::make_pair(e.area * (1 - 1e-3), uint32_t(0)));
      for (; it != by_area.end() && it->first <= e.area * (1 + 1e-3); ++it) {
        Element& f = out[it->second];
        if (f.shape_class >= 0 || key[f.id].size() != key[e.id].size()) continue;
        bool same = true;
        for (size_t i = 0; i < key[e.id].size() && same; ++i) same = std::fabs(key[e.id][i] - key[f.id][i]) <= tol;
        if (same) f.shape_class = e.shape_class;
      }
    }
  }
  parallel_for(first.size(), [&](size_t c) {
    Element& e = out[first[c]];
    Random local(o.seed);
    sample_surface(scene, e.triangles, o.samples, local);  // the same stream position as before
    const std::vector<Point3> d2s = sample_surface(scene, e.triangles, o.d2_samples, local);
    std::vector<double> d(o.d2_pairs);
    for (double& x : d) {
      const size_t i = size_t(local.below(d2s.size())), j = size_t(local.below(d2s.size()));
      x = std::sqrt(dist2(d2s[i], d2s[j]));
    }
    std::sort(d.begin(), d.end());
    e.d2.resize(kQuantiles);
    for (size_t q = 0; q < kQuantiles; ++q) e.d2[q] = d[std::min(d.size() - 1, size_t((q + 0.5) / kQuantiles * double(d.size())))];
  });
  for (Element& e : out)
    if (const uint32_t f = first[size_t(e.shape_class)]; f != e.id) e.d2 = out[f].d2, e.spread = out[f].spread;
  return out;
}

double shape_distance(const Element& a, const Element& b) {
  if (a.shape_class >= 0 && a.shape_class == b.shape_class) return 0;  // congruent: the same descriptors
  double ext = 0;
  for (int k = 0; k < 3; ++k) {
    const double m = std::max({a.spread[k], b.spread[k], 1e-12 * std::max(a.spread[0], b.spread[0]), 1e-300});
    ext = std::max(ext, std::fabs(a.spread[k] - b.spread[k]) / m);
  }
  double w = 0, ma = 0, mb = 0;
  const size_t n = std::min(a.d2.size(), b.d2.size());
  for (size_t q = 0; q < n; ++q) {
    w += std::fabs(a.d2[q] - b.d2[q]);
    ma += a.d2[q];
    mb += b.d2[q];
  }
  const double mean = 0.5 * (ma + mb);
  const double d2 = mean > 0 ? w / mean : 0.0;
  return std::min(1.0, std::max(ext, d2));
}

double hausdorff_distance(const Element& a, const Element& b) {
  auto directed = [](const std::vector<Point3>& from, const std::vector<Point3>& to) {
    double worst = 0;
    for (const Point3& p : from) {
      double best = 1e300;
      for (const Point3& q : to) {
        best = std::min(best, dist2(p, q));
        if (best <= worst) break;  // cannot raise the maximum
      }
      worst = std::max(worst, best);
    }
    return worst;
  };
  return std::sqrt(std::max(directed(a.samples, b.samples), directed(b.samples, a.samples)));
}

double sample_gap(const Element& a, const Element& b) {
  // A sample of a farther from b's box than the best pair so far cannot improve it: most of an
  // element's samples face away from its neighbour.
  double best = 1e300;
  for (const Point3& p : a.samples) {
    double box = 0;
    for (int k = 0; k < 3; ++k) {
      const double d = std::max({0.0, double(b.bounds.min[k]) - p[k], p[k] - double(b.bounds.max[k])});
      box += d * d;
    }
    if (box >= best) continue;
    for (const Point3& q : b.samples) best = std::min(best, dist2(p, q));
  }
  return std::sqrt(best);
}

}  // namespace formwerk::gestalt
