// Clipping patterns (thesis Sec. 4.2 and 4.5, Fig. 4.2 and 4.4): thickened primitives intersected
// with the segment's volume. Plane patterns are slabs, each the solid cut by two parallel planes
// (CGAL Polygon_mesh_processing::clip with clip_volume, which keeps the pieces closed): plane cuts
// are exact enough and much cheaper than general corefinement, above all in wasm.
#include "formwerk/stylize/patterns.h"

#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>

#include <algorithm>
#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/stylize/analysis.h"
#include "growth_patterns.h"
#include "plane_slabs.h"
#include "surface_mesh.h"

namespace formwerk::stylize {

namespace {

using K = Kernel;
using SM = SurfaceMesh;
namespace PMP = CGAL::Polygon_mesh_processing;
using V3 = Vec3;

// The solid between the planes n.x = lo and n.x = hi (n unit).
SM slab(const SM& solid, const V3& n, double lo, double hi) {
  SM piece = solid;
  PMP::clip(piece, K::Plane_3(n[0], n[1], n[2], -hi), CGAL::parameters::clip_volume(true));
  if (piece.number_of_faces() == 0) return piece;
  PMP::clip(piece, K::Plane_3(-n[0], -n[1], -n[2], lo), CGAL::parameters::clip_volume(true));
  return piece;
}

// A closed primitive from the core's samples, welded into a surface mesh.
SM primitive_surface(Mesh m) {
  m.normals.clear();
  m.uvs.clear();
  RepairOptions ro;
  ro.keep_attribute_seams = false;
  repair(m, ro);
  return to_surface_mesh(m);
}

// Primitives (disjoint closed meshes, one surface) intersected with the solid, one part per piece.
// One corefinement for all of them (batched: fewer exact fallbacks, above all in wasm).
void clip_to_solid(const SM& solid, SM primitives, Mesh& out, const std::string& prefix, size_t& part) {
  SM inside = solid;
  if (!PMP::corefine_and_compute_intersection(primitives, inside, inside))
    throw Error("the pattern's primitives could not be intersected with the segment (a self-intersecting solid?)");
  std::vector<SM> pieces;
  PMP::split_connected_components(inside, pieces);
  for (const SM& piece : pieces)
    if (piece.number_of_faces() >= 4 && CGAL::is_closed(piece)) append_surface_mesh(out, piece, prefix + std::to_string(part++));
}

// A point plus multiples of the unit vectors.
V3 at(const V3& o, const V3& a, double x, const V3& b, double y, const V3& c, double z) {
  return {o[0] + x * a[0] + y * b[0] + z * c[0], o[1] + x * a[1] + y * b[1] + z * c[1], o[2] + x * a[2] + y * b[2] + z * c[2]};
}

// Centres of `count` primitives spread evenly over [lo, hi] (or `spacing` apart), centred.
std::vector<double> spread(double lo, double hi, int count, double spacing) {
  const double length = hi - lo;
  if (spacing > 0) count = std::max(1, int(std::floor(length / spacing)));
  if (count > 256) throw Error("the spacing gives more than 256 primitives in a family");
  const double pitch = spacing > 0 ? spacing : length / count;
  std::vector<double> out;
  for (int i = 0; i < count; ++i) out.push_back(lo + 0.5 * (length - pitch * (count - 1)) + i * pitch);
  return out;
}

// An aligned family's slab centres over [lo, hi] (the extent along its normal), slabs of
// thickness t that reach into it.
std::vector<double> lattice(const PlaneFamily& f, double lo, double hi, double t) {
  const double origin = f.origin;
  if (!(f.spacing > 0)) return {origin};
  if ((hi - lo) / f.spacing > 256) throw Error("the aligned family's spacing gives more than 256 slabs");
  std::vector<double> out;
  for (double k = std::ceil((lo - t / 2 - origin) / f.spacing); origin + k * f.spacing < hi + t / 2; k += 1) out.push_back(origin + k * f.spacing);
  return out;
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

bool is_growth_pattern(PatternKind k) {
  return k == PatternKind::spirals || k == PatternKind::random_splines || k == PatternKind::space_colonization ||
         k == PatternKind::voronoi;
}

PatternFrame pattern_frame(const Mesh& solid, const SegmentAnalysis& a, PatternKind kind, const PatternOptions& o) {
  const int max_count = kind == PatternKind::space_colonization || kind == PatternKind::voronoi ? 4096 : 256;
  if (o.count < 0 || o.count > max_count)
    throw Error(std::string("the ") + pattern_name(kind) + " pattern's count must be between 1 and " + std::to_string(max_count) +
                " (0 = proposed)");
  if (!(o.spacing >= 0) || !std::isfinite(o.spacing)) throw Error("the pattern spacing must be >= 0 (0 = from the count)");
  if (!(o.thickness > 0 && o.thickness < 1)) throw Error("the pattern thickness must be in (0, 1) of the segment's size");
  if (!std::isfinite(o.orientation)) throw Error("the pattern orientation must be finite");
  check_consistent(solid);
  if (solid.triangles.empty() || !(a.diagonal > 0)) throw Error("the segment is empty");
  // Families: normals along the PCA axes, the second and third turned about the main axis.
  V3 e0 = a.pca.axes[0], e1 = a.pca.axes[1], e2 = a.pca.axes[2];
  const double c = std::cos(o.orientation), s = std::sin(o.orientation);
  for (int d = 0; d < 3; ++d) {
    const double x = e1[size_t(d)], y = e2[size_t(d)];
    e1[size_t(d)] = c * x + s * y, e2[size_t(d)] = -s * x + c * y;
  }
  // Axes within 1e-9 of a coordinate axis are snapped onto it: PCA leaves an axis-aligned part's
  // axes tilted by ~1e-13, and planes that nearly parallel its faces' edges make the clips fall
  // back to exact arithmetic more often (twice the time natively on a subdivided box).
  for (V3* e : {&e0, &e1, &e2}) {
    for (double& x : *e)
      if (std::fabs(x) < 1e-9) x = 0;
    const double l = std::sqrt(dot(*e, *e));
    for (double& x : *e) x /= l;
  }

  const bool plane_kind = kind == PatternKind::parallel_planes || kind == PatternKind::crossed_planes || kind == PatternKind::orthogonal_planes;
  if (plane_kind && !o.families.empty()) {
    // Aligned families first; the rest from the analysis's axes, the most orthogonal first,
    // made orthogonal to those before them (Gram-Schmidt).
    std::vector<V3> chosen;
    for (const PlaneFamily& f : o.families) {
      if (chosen.size() == 3) break;
      if (!std::isfinite(f.origin) || !(f.spacing >= 0) || !std::isfinite(f.spacing))
        throw Error("an aligned plane family needs a finite origin and a spacing >= 0");
      V3 n = normalized(f.normal);
      if (!(norm(n) > 0.5)) throw Error("an aligned plane family's normal must be a non-zero vector");
      for (const V3& prev : chosen)
        if (std::fabs(dot(prev, n)) > 0.98) throw Error("two aligned plane families are (nearly) parallel");
      chosen.push_back(n);
    }
    std::vector<V3> rest{e0, e1, e2};
    while (chosen.size() < 3) {
      size_t pick = 0;
      double least = 1e300;
      for (size_t i = 0; i < rest.size(); ++i) {
        double along = 0;
        for (const V3& prev : chosen) along += std::fabs(dot(rest[i], prev));
        if (along < least) least = along, pick = i;
      }
      V3 v = rest[pick];
      rest.erase(rest.begin() + long(pick));
      for (const V3& prev : chosen) v = sub(v, scale(prev, dot(v, prev)));
      chosen.push_back(normalized(v));
    }
    e0 = chosen[0], e1 = chosen[1], e2 = chosen[2];
  }
  PatternFrame f;
  f.axes = {e0, e1, e2};
  for (int k = 0; k < 3; ++k) f.lo[size_t(k)] = 1e300, f.hi[size_t(k)] = -1e300;
  for (size_t v = 0; v < solid.vertex_count(); ++v)
    for (int k = 0; k < 3; ++k) {
      const double x = dot(f.axes[size_t(k)], V3{solid.positions[3 * v], solid.positions[3 * v + 1], solid.positions[3 * v + 2]});
      f.lo[size_t(k)] = std::min(f.lo[size_t(k)], x), f.hi[size_t(k)] = std::max(f.hi[size_t(k)], x);
    }
  return f;
}

bool is_plane_pattern(PatternKind k) {
  return k == PatternKind::parallel_planes || k == PatternKind::crossed_planes || k == PatternKind::orthogonal_planes;
}

std::vector<Slab> plane_slabs(const Mesh& solid, const SegmentAnalysis& a, PatternKind kind, const PatternOptions& o, PatternFrame* frame) {
  if (!is_plane_pattern(kind)) throw Error(std::string("the ") + pattern_name(kind) + " pattern is not a plane pattern");
  const PatternFrame f = pattern_frame(solid, a, kind, o);
  if (frame) *frame = f;
  const int families = kind == PatternKind::parallel_planes ? 1 : kind == PatternKind::crossed_planes ? 2 : 3;
  const double t = o.thickness * a.diagonal;
  std::vector<Slab> out;
  for (int k = 0; k < families; ++k) {
    const size_t axis = size_t(k);
    const std::vector<double> centres = axis < o.families.size() ? lattice(o.families[axis], f.lo[axis], f.hi[axis], t)
                                                                 : spread(f.lo[axis], f.hi[axis], o.count > 0 ? o.count : a.counts[axis], o.spacing);
    for (double d : centres) out.push_back({f.axes[axis], d - t / 2, d + t / 2});
  }
  return out;
}

Mesh apply_pattern(const Mesh& solid, const SegmentAnalysis& a, PatternKind kind, const PatternOptions& o, const std::string& name) {
  const PatternFrame pf = pattern_frame(solid, a, kind, o);
  const SM sm = to_surface_mesh(solid);
  if (!CGAL::is_closed(sm)) throw Error("the segment's solid is not closed");
  const V3 e0 = pf.axes[0], e1 = pf.axes[1], e2 = pf.axes[2];
  const double t = o.thickness * a.diagonal;
  Mesh out;
  size_t part = 0;
  const std::string prefix = name + "_" + pattern_name(kind) + "_";
  const std::array<V3, 3>& frame = pf.axes;
  const std::array<double, 3>& lo = pf.lo;
  const std::array<double, 3>& hi = pf.hi;
  auto count_along = [&](int k) { return o.count > 0 ? o.count : a.counts[size_t(k)]; };
  if (is_growth_pattern(kind)) return growth_pattern(solid, a, pf, kind, o, prefix);
  if (kind == PatternKind::tubes) {
    // Cylinders along the main axis on a grid over the cross-section, a little longer than the
    // segment, diameter 2 x thickness; the segment cuts their ends to its surface.
    const std::vector<double> u = spread(lo[1], hi[1], count_along(1), o.spacing), w = spread(lo[2], hi[2], count_along(2), o.spacing);
    const double pad = 0.02 * a.diagonal, r = t;
    Mesh tubes;
    for (double y : u)
      for (double z : w) {
        const V3 p0 = at({0, 0, 0}, e0, lo[0] - pad, e1, y, e2, z), p1 = at({0, 0, 0}, e0, hi[0] + pad, e1, y, e2, z);
        append(tubes, make_tube({float(p0[0]), float(p0[1]), float(p0[2])}, {float(p1[0]), float(p1[1]), float(p1[2])}, float(r), float(r), 24));
      }
    clip_to_solid(sm, primitive_surface(tubes), out, prefix, part);
  } else if (kind == PatternKind::spheres) {
    // Spheres on a lattice over the segment's extent, 0.9 of the spacing across; those at the
    // surface are cut to caps (hemispheres where the surface passes their centres; Fig. 4.9).
    std::array<std::vector<double>, 3> centres;
    double pitch = 1e300;
    for (int k = 0; k < 3; ++k) {
      centres[size_t(k)] = spread(lo[size_t(k)], hi[size_t(k)], count_along(k), o.spacing);
      const double p = centres[size_t(k)].size() > 1 ? centres[size_t(k)][1] - centres[size_t(k)][0] : hi[size_t(k)] - lo[size_t(k)];
      pitch = std::min(pitch, p);
    }
    if (centres[0].size() * centres[1].size() * centres[2].size() > 4096) throw Error("the spheres pattern would place more than 4096 spheres");
    const float r = float(0.45 * pitch);
    Mesh spheres;
    for (double x : centres[0])
      for (double y : centres[1])
        for (double z : centres[2]) {
          Mesh b = make_uv_sphere(r, 24, 12);
          const V3 p = at({0, 0, 0}, e0, x, e1, y, e2, z);
          for (size_t v = 0; v < b.vertex_count(); ++v)
            for (int d = 0; d < 3; ++d) b.positions[3 * v + size_t(d)] += float(p[size_t(d)]);
          append(spheres, b);
        }
    clip_to_solid(sm, primitive_surface(spheres), out, prefix, part);
  }
  if (kind == PatternKind::rings) {
    // Bands of a shell across the main axis: the solid minus a copy shrunk towards its main axis
    // (radially by the thickness at its widest, and a little along the axis so the copy stays
    // inside at the ends), cut by two planes per band.
    V3 mid{0, 0, 0};
    for (int k = 0; k < 3; ++k) mid = at(mid, frame[size_t(k)], 0.5 * (lo[size_t(k)] + hi[size_t(k)]), {0, 0, 0}, 0, {0, 0, 0}, 0);
    double radius = 0;
    for (size_t v = 0; v < solid.vertex_count(); ++v) {
      const V3 d{solid.positions[3 * v] - mid[0], solid.positions[3 * v + 1] - mid[1], solid.positions[3 * v + 2] - mid[2]};
      const double h = dot(d, e0);
      radius = std::max(radius, std::sqrt(std::max(0.0, dot(d, d) - h * h)));
    }
    if (!(radius > t)) throw Error("the segment '" + name + "' is too thin for rings of this thickness");
    const double radial = 1 - t / radius, along = 1 - t / std::max(hi[0] - lo[0], 1e-300);
    SM inner = sm;
    for (auto v : inner.vertices()) {
      const K::Point_3& p = inner.point(v);
      const V3 d{p.x() - mid[0], p.y() - mid[1], p.z() - mid[2]};
      const double h = dot(d, e0);
      const V3 r{d[0] - h * e0[0], d[1] - h * e0[1], d[2] - h * e0[2]};
      inner.point(v) = K::Point_3(mid[0] + along * h * e0[0] + radial * r[0], mid[1] + along * h * e0[1] + radial * r[1],
                                  mid[2] + along * h * e0[2] + radial * r[2]);
    }
    SM shell = sm;
    if (!PMP::corefine_and_compute_difference(shell, inner, shell))
      throw Error("the rings' shell could not be made (a self-intersecting solid?)");
    for (double d : spread(lo[0], hi[0], count_along(0), o.spacing)) {
      SM piece = slab(shell, e0, d - t / 2, d + t / 2);
      std::vector<SM> bands;
      PMP::split_connected_components(piece, bands);
      for (const SM& band : bands)
        if (band.number_of_faces() >= 4 && CGAL::is_closed(band)) append_surface_mesh(out, band, prefix + std::to_string(part++));
    }
  }
  if (is_plane_pattern(kind))
    for (const Slab& b : plane_slabs(solid, a, kind, o)) {
      SM piece = slab(sm, b.normal, b.lo, b.hi);
      if (piece.number_of_faces() == 0) continue;
      append_surface_mesh(out, piece, prefix + std::to_string(part++));
    }
  if (out.triangles.empty()) throw Error(std::string("the ") + pattern_name(kind) + " pattern leaves the segment '" + name + "' empty");
  return out;
}

}  // namespace formwerk::stylize
