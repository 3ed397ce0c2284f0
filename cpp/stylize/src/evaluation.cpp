#include "formwerk/stylize/evaluation.h"

#include <algorithm>

#include "formwerk/core/aabb_tree.h"
#include "formwerk/core/error.h"
#include "formwerk/core/rasterizer.h"
#include "formwerk/core/sphere_sampling.h"

namespace formwerk::stylize {

StylizationFidelity stylization_fidelity(const Mesh& solid, const Mesh& parts, int views, int resolution) {
  if (views < 1 || views > 2000) throw Error("fidelity views must be between 1 and 2000");
  if (resolution < 16 || resolution > 4096) throw Error("fidelity resolution must be between 16 and 4096");
  if (solid.triangles.empty() || parts.triangles.empty()) throw Error("fidelity needs a segment and its parts");
  StylizationFidelity f;
  const Bounds b = bounds(solid);
  std::vector<std::array<double, 3>> dirs = poisson_disk_sphere();
  if (dirs.size() > size_t(views)) dirs.resize(size_t(views));
  RasterOptions ro;
  ro.width = ro.height = resolution;
  ro.alpha_test = false;
  ro.coverage_only = true;
  double sum = 0, worst = 1;
  for (const auto& d : dirs) {
    const Camera cam = Camera::orthographic_fit(b, d);
    const RasterResult a = rasterize(solid, cam, ro), p = rasterize(parts, cam, ro);
    size_t tp = 0, fp = 0, fn = 0;
    for (size_t i = 0; i < a.coverage.size(); ++i) {
      const bool x = a.coverage[i] > 0, y = p.coverage[i] > 0;
      tp += x && y, fp += !x && y, fn += x && !y;
    }
    const double f1 = tp ? 2.0 * double(tp) / double(2 * tp + fp + fn) : 0.0;
    sum += f1, worst = std::min(worst, f1);
  }
  f.silhouette_f1 = sum / double(dirs.size());
  f.silhouette_f1_min = worst;
  const AabbTree tree(solid);
  double out = 0;
  for (size_t v = 0; v < parts.vertex_count(); ++v) {
    const std::array<double, 3> q{parts.positions[3 * v], parts.positions[3 * v + 1], parts.positions[3 * v + 2]};
    if (!tree.inside(q)) out = std::max(out, tree.closest_point(q).distance);
  }
  f.outside = out / std::max(b.diagonal(), 1e-300);
  return f;
}

}  // namespace formwerk::stylize
