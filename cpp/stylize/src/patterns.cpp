// Clipping patterns (thesis Sec. 4.2 and 4.5, Fig. 4.2 and 4.4): thickened primitives intersected
// with the segment's volume. Plane patterns are slabs, each the solid cut by two parallel planes
// (CGAL Polygon_mesh_processing::clip with clip_volume, which keeps the pieces closed): plane cuts
// are exact enough and much cheaper than general corefinement, above all in wasm.
#include "formwerk/stylize/patterns.h"

#include <CGAL/Polygon_mesh_processing/clip.h>

#include <algorithm>
#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/stylize/analysis.h"
#include "surface_mesh.h"

namespace formwerk::stylize {

namespace {

using K = Kernel;
using SM = SurfaceMesh;
namespace PMP = CGAL::Polygon_mesh_processing;
using V3 = std::array<double, 3>;

double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The solid between the planes n.x = lo and n.x = hi (n unit).
SM slab(const SM& solid, const V3& n, double lo, double hi) {
  SM piece = solid;
  PMP::clip(piece, K::Plane_3(n[0], n[1], n[2], -hi), CGAL::parameters::clip_volume(true));
  if (piece.number_of_faces() == 0) return piece;
  PMP::clip(piece, K::Plane_3(-n[0], -n[1], -n[2], lo), CGAL::parameters::clip_volume(true));
  return piece;
}

}  // namespace

const char* pattern_name(PatternKind k) {
  switch (k) {
    case PatternKind::parallel_planes: return "parallel_planes";
    case PatternKind::crossed_planes: return "crossed_planes";
    case PatternKind::orthogonal_planes: return "orthogonal_planes";
    case PatternKind::tubes: return "tubes";
    case PatternKind::rings: return "rings";
    case PatternKind::spheres: return "spheres";
    case PatternKind::spirals: return "spirals";
    case PatternKind::random_splines: return "random_splines";
    case PatternKind::space_colonization: return "space_colonization";
    case PatternKind::voronoi: return "voronoi";
  }
  return "?";
}

PatternKind pattern_from_name(const std::string& name) {
  for (int i = 0; i <= int(PatternKind::voronoi); ++i)
    if (name == pattern_name(PatternKind(i))) return PatternKind(i);
  std::string all;
  for (int i = 0; i <= int(PatternKind::voronoi); ++i) all += std::string(i ? ", " : "") + pattern_name(PatternKind(i));
  throw Error("unknown fill pattern '" + name + "' (" + all + ")");
}

bool pattern_available(PatternKind k) {
  return k == PatternKind::parallel_planes || k == PatternKind::crossed_planes || k == PatternKind::orthogonal_planes;
}

Mesh apply_pattern(const Mesh& solid, const SegmentAnalysis& a, PatternKind kind, const PatternOptions& o, const std::string& name) {
  if (o.count < 0 || o.count > 256) throw Error("a pattern has between 1 and 256 primitives per family (0 = proposed)");
  if (!(o.spacing >= 0) || !std::isfinite(o.spacing)) throw Error("the pattern spacing must be >= 0 (0 = from the count)");
  if (!(o.thickness > 0 && o.thickness < 1)) throw Error("the pattern thickness must be in (0, 1) of the segment's size");
  if (!std::isfinite(o.orientation)) throw Error("the pattern orientation must be finite");
  if (!pattern_available(kind)) throw Error(std::string("the ") + pattern_name(kind) + " pattern is not built yet");
  check_consistent(solid);
  if (solid.triangles.empty() || !(a.diagonal > 0)) throw Error("the segment is empty");
  const SM sm = to_surface_mesh(solid);
  if (!CGAL::is_closed(sm)) throw Error("the segment's solid is not closed");
  // Families: normals along the PCA axes, the second and third turned about the main axis.
  const V3& e0 = a.pca.axes[0];
  V3 e1 = a.pca.axes[1], e2 = a.pca.axes[2];
  const double c = std::cos(o.orientation), s = std::sin(o.orientation);
  for (int d = 0; d < 3; ++d) {
    const double x = e1[size_t(d)], y = e2[size_t(d)];
    e1[size_t(d)] = c * x + s * y, e2[size_t(d)] = -s * x + c * y;
  }
  std::vector<std::pair<V3, int>> families;  // normal, axis index (for the proposed count)
  families.push_back({e0, 0});
  if (kind != PatternKind::parallel_planes) families.push_back({e1, 1});
  if (kind == PatternKind::orthogonal_planes) families.push_back({e2, 2});
  const double t = o.thickness * a.diagonal;
  Mesh out;
  size_t part = 0;
  for (const auto& [n, axis] : families) {
    double lo = 1e300, hi = -1e300;
    for (size_t v = 0; v < solid.vertex_count(); ++v) {
      const double x = dot(n, V3{solid.positions[3 * v], solid.positions[3 * v + 1], solid.positions[3 * v + 2]});
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    const double length = hi - lo;
    int count = o.count > 0 ? o.count : a.counts[size_t(axis)];
    if (o.spacing > 0) count = std::max(1, int(std::floor(length / o.spacing)));
    if (count > 256) throw Error("the spacing gives more than 256 primitives in a family");
    const double pitch = o.spacing > 0 ? o.spacing : length / count;
    const double first = lo + 0.5 * (length - pitch * (count - 1));  // centred in the extent
    for (int i = 0; i < count; ++i) {
      const double d = first + i * pitch;
      SM piece = slab(sm, n, d - t / 2, d + t / 2);
      if (piece.number_of_faces() == 0) continue;
      append_surface_mesh(out, piece, name + "_" + pattern_name(kind) + "_" + std::to_string(part++));
    }
  }
  if (out.triangles.empty()) throw Error(std::string("the ") + pattern_name(kind) + " pattern leaves the segment '" + name + "' empty");
  return out;
}

}  // namespace formwerk::stylize
