#include "formwerk/gestalt/operators.h"

#include <CGAL/Alpha_shape_3.h>
#include <CGAL/Alpha_shape_cell_base_3.h>
#include <CGAL/Alpha_shape_vertex_base_3.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/pca.h"
#include "formwerk/core/vec.h"

namespace formwerk::gestalt {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;


void check_members(const std::vector<Element>& el, const std::vector<uint32_t>& members) {
  if (members.empty()) throw Error("an abstraction needs a group with at least one element");
  for (uint32_t m : members)
    if (m >= el.size()) throw Error("a group refers to an element that does not exist");
}

// The scene without the given elements: every other element copied in id order as its own
// element (vertices compacted, attributes and materials kept).
Mesh without(const Mesh& scene, const std::vector<Element>& el, const std::vector<uint32_t>& removed) {
  std::vector<uint8_t> gone(el.size(), 0);
  for (uint32_t m : removed) gone[m] = 1;
  Mesh out;
  out.materials = scene.materials;
  out.textures = scene.textures;
  const bool normals = !scene.normals.empty(), uvs = !scene.uvs.empty();
  std::vector<int64_t> remap(scene.vertex_count(), -1);
  for (const Element& e : el) {
    if (gone[e.id]) continue;
    const uint32_t id = uint32_t(out.element_names.size());
    out.element_names.push_back(e.name);
    for (uint32_t t : e.triangles) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = scene.triangles[3 * size_t(t) + k];
        if (remap[v] < 0) {
          remap[v] = int64_t(out.vertex_count());
          out.positions.insert(out.positions.end(), &scene.positions[3 * size_t(v)], &scene.positions[3 * size_t(v)] + 3);
          if (normals) out.normals.insert(out.normals.end(), &scene.normals[3 * size_t(v)], &scene.normals[3 * size_t(v)] + 3);
          if (uvs) out.uvs.insert(out.uvs.end(), &scene.uvs[2 * size_t(v)], &scene.uvs[2 * size_t(v)] + 2);
        }
        out.triangles.push_back(uint32_t(remap[v]));
      }
      out.element_ids.push_back(id);
      out.material_ids.push_back(scene.material_of(t));
    }
  }
  return out;
}

// Appends triangles given as corner positions (3 per triangle) as one new element with flat
// normals and the given material.
void add_element(Mesh& out, const std::vector<Point3>& corners, const std::string& name, uint32_t material) {
  if (out.materials.empty()) {
    out.materials.push_back(Material{"default"});
    out.material_ids.assign(out.triangle_count(), 0);
  }
  if (out.normals.empty() && out.vertex_count() > 0) out.normals = compute_vertex_normals(out);
  const bool uvs = !out.uvs.empty();
  const uint32_t id = uint32_t(out.element_names.size());
  out.element_names.push_back(name);
  for (size_t i = 0; i + 2 < corners.size(); i += 3) {
    Point3 n = cross(sub(corners[i + 1], corners[i]), sub(corners[i + 2], corners[i]));
    const double l = norm(n);
    if (!(l > 0)) continue;
    for (double& c : n) c /= l;
    for (int k = 0; k < 3; ++k) {
      out.triangles.push_back(uint32_t(out.vertex_count()));
      for (int c = 0; c < 3; ++c) out.positions.push_back(float(corners[i + k][c]));
      for (int c = 0; c < 3; ++c) out.normals.push_back(float(n[c]));
      if (uvs) out.uvs.insert(out.uvs.end(), {0.f, 0.f});
    }
    out.element_ids.push_back(id);
    out.material_ids.push_back(std::min<uint32_t>(material, uint32_t(out.materials.size() - 1)));
  }
}

// A member element's triangles as corner positions, mapped through f.
template <class F>
std::vector<Point3> element_corners(const Mesh& scene, const Element& e, F f) {
  std::vector<Point3> out;
  for (uint32_t t : e.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = scene.triangles[3 * size_t(t) + k];
      out.push_back(f(Point3{scene.positions[3 * size_t(v)], scene.positions[3 * size_t(v) + 1], scene.positions[3 * size_t(v) + 2]}));
    }
  return out;
}

}  // namespace

namespace {

// The regularized alpha shape's boundary facets, oriented away from its interior cells.
std::vector<Point3> alpha_shape_corners(const std::vector<Point3>& pts, double alpha) {
  using Vb = CGAL::Alpha_shape_vertex_base_3<K>;
  using Cb = CGAL::Alpha_shape_cell_base_3<K>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
  using Delaunay = CGAL::Delaunay_triangulation_3<K, Tds>;
  using Shape = CGAL::Alpha_shape_3<Delaunay>;
  std::vector<K::Point_3> cp;
  for (const Point3& q : pts) cp.emplace_back(q[0], q[1], q[2]);
  Shape shape(cp.begin(), cp.end(), 0, Shape::REGULARIZED);
  if (shape.dimension() < 3) throw Error("the group has no volume to embrace with an alpha shape");
  if (alpha > 0) {
    shape.set_alpha(alpha * alpha);  // CGAL's alpha is the squared radius
  } else {
    auto optimal = shape.find_optimal_alpha(1);
    if (optimal == shape.alpha_end()) throw Error("no alpha shape holds all of the group's points");
    shape.set_alpha(*optimal);
  }
  std::vector<Shape::Facet> facets;
  shape.get_alpha_shape_facets(std::back_inserter(facets), Shape::REGULAR);
  std::vector<Point3> corners;
  for (Shape::Facet f : facets) {
    if (shape.classify(f.first) != Shape::INTERIOR) f = shape.mirror_facet(f);
    const auto c = f.first;
    const int i = f.second;
    Point3 v[3];
    for (int k = 0; k < 3; ++k) {
      const K::Point_3& q = c->vertex((i + 1 + k) % 4)->point();
      v[k] = {q.x(), q.y(), q.z()};
    }
    const K::Point_3& o = c->vertex(i)->point();
    const Point3 away = sub(v[0], {o.x(), o.y(), o.z()});
    if (dot(cross(sub(v[1], v[0]), sub(v[2], v[0])), away) < 0) std::swap(v[1], v[2]);
    corners.insert(corners.end(), {v[0], v[1], v[2]});
  }
  if (corners.size() < 12) throw Error("the group's alpha shape has no volume");
  return corners;
}

}  // namespace

const char* abstraction_operator_name(AbstractionOperator op) {
  switch (op) {
    case AbstractionOperator::embrace: return "embrace";
    case AbstractionOperator::summarize: return "summarize";
    case AbstractionOperator::base_shape: return "base_shape";
  }
  return "embrace";
}

const char* embrace_shape_name(EmbraceShape shape) {
  switch (shape) {
    case EmbraceShape::box: return "box";
    case EmbraceShape::convex_hull: return "hull";
    case EmbraceShape::alpha_shape: return "alpha";
  }
  return "box";
}

EmbraceShape embrace_shape_from_name(const std::string& name) {
  for (EmbraceShape s : {EmbraceShape::box, EmbraceShape::convex_hull, EmbraceShape::alpha_shape})
    if (name == embrace_shape_name(s)) return s;
  throw Error("the embracing shape must be box, hull or alpha");
}

namespace {
// Signed volume of closed triangles given as corners (positive when they face outwards).
double signed_volume(const std::vector<Point3>& c) {
  double v = 0;
  for (size_t i = 0; i + 2 < c.size(); i += 3) v += dot(c[i], cross(c[i + 1], c[i + 2])) / 6;
  return v;
}
}  // namespace

Replacement embrace_replacement(const Mesh& scene, const std::vector<Element>& el, const std::vector<uint32_t>& members,
                                EmbraceShape shape, const std::string& name, double alpha) {
  if (!(alpha >= 0) || !std::isfinite(alpha)) throw Error("the alpha radius must be >= 0");
  check_members(el, members);
  std::vector<Point3> pts;
  std::vector<uint32_t> tris;
  for (uint32_t m : members) {
    pts.insert(pts.end(), el[m].hull_points.begin(), el[m].hull_points.end());
    tris.insert(tris.end(), el[m].triangles.begin(), el[m].triangles.end());
  }
  std::vector<Point3> corners;
  if (shape == EmbraceShape::box) {
    const PcaResult p = surface_pca(scene, tris);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (const Point3& q : pts)
      for (int k = 0; k < 3; ++k) {
        const double s = dot(sub(q, p.mean), p.axes[k]);
        lo[k] = std::min(lo[k], s), hi[k] = std::max(hi[k], s);
      }
    auto corner = [&](int i) {
      Point3 c = p.mean;
      for (int k = 0; k < 3; ++k) {
        const double s = (i >> k) & 1 ? hi[k] : lo[k];
        for (int d = 0; d < 3; ++d) c[d] += s * p.axes[k][d];
      }
      return c;
    };
    // Faces of the box (axes right-handed, so these windings face outwards).
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
      corners.insert(corners.end(), {corner(f[0]), corner(f[1]), corner(f[2])});
      corners.insert(corners.end(), {corner(f[0]), corner(f[2]), corner(f[3])});
    }
  } else if (shape == EmbraceShape::alpha_shape) {
    corners = alpha_shape_corners(pts, alpha);
  } else {
    std::vector<K::Point_3> cp;
    for (const Point3& q : pts) cp.emplace_back(q[0], q[1], q[2]);
    CGAL::Surface_mesh<K::Point_3> hull;
    if (cp.size() >= 4) CGAL::convex_hull_3(cp.begin(), cp.end(), hull);
    if (hull.number_of_faces() < 4 || !CGAL::is_closed(hull)) throw Error("the group has no volume to embrace with a hull");
    for (auto f : hull.faces()) {
      std::vector<Point3> poly;
      for (auto v : CGAL::vertices_around_face(hull.halfedge(f), hull)) {
        const K::Point_3& q = hull.point(v);
        poly.push_back({q.x(), q.y(), q.z()});
      }
      for (size_t i = 1; i + 1 < poly.size(); ++i) corners.insert(corners.end(), {poly[0], poly[i], poly[i + 1]});
    }
  }
  const uint32_t material = el[members[0]].triangles.empty() ? 0 : scene.material_of(el[members[0]].triangles[0]);
  Replacement r;
  r.removed = members;
  r.parts.push_back({name, material, std::move(corners)});
  return r;
}

Replacement summarize_replacement(const Mesh& scene, const std::vector<Element>& el, const Candidate& g, const SummarizeOptions& o) {
  if (is_grid(g)) {
    // A grid: each run of a row without holes (members one lattice step apart), of three or more
    // members, is summarised on its own with the same count (at most its length - 1); shorter
    // runs stay.
    check_members(el, g.members);
    Replacement out;
    for (const std::vector<uint32_t>& row : g.rows) {
      std::vector<Point3> at;
      for (uint32_t m : row) {
        const Point3* q = ideal_position(g, m);
        if (!q) throw Error("a grid row member has no lattice position");
        at.push_back(*q);
      }
      for (size_t first = 0; first < row.size();) {
        size_t last = first + 1;
        while (last < row.size() && std::fabs(norm(sub(at[last], at[last - 1])) - g.mean_step) <= 0.25 * g.mean_step) ++last;
        const size_t len = last - first;
        if (len >= 3) {
          Candidate k;
          k.type = GroupType::regularity;
          k.path.assign(row.begin() + long(first), row.begin() + long(last));
          k.ideal.assign(at.begin() + long(first), at.begin() + long(last));
          k.members = k.path;
          std::sort(k.members.begin(), k.members.end());
          SummarizeOptions ro = o;
          if (ro.count) ro.count = std::min(ro.count, len - 1);
          if (ro.exemplar_scale > double(len)) ro.exemplar_scale = double(len);
          Replacement r = summarize_replacement(scene, el, k, ro);
          out.removed.insert(out.removed.end(), r.removed.begin(), r.removed.end());
          for (auto& part : r.parts) out.parts.push_back(std::move(part));
        }
        first = last;
      }
    }
    if (out.removed.empty()) throw Error("the grid has no run of at least 3 elements along a row to summarise");
    return out;
  }
  if (g.type != GroupType::regularity || g.path.size() < 3 || g.ideal.size() != g.path.size())
    throw Error("summarization needs a regularity group of at least 3 elements");
  check_members(el, g.path);
  if (!(o.min_feature >= 0) || !std::isfinite(o.min_feature)) throw Error("the minimum feature size must be >= 0");
  const size_t m = g.path.size();
  size_t k = o.count ? o.count : std::max<size_t>(2, m / 2);
  if (k < 2 || k >= m) throw Error("summarization keeps between 2 and " + std::to_string(m - 1) + " exemplars");
  // The ideal path as a polyline, with arc lengths.
  std::vector<double> arc(m, 0.0);
  for (size_t i = 1; i < m; ++i) arc[i] = arc[i - 1] + norm(sub(g.ideal[i], g.ideal[i - 1]));
  const double length = arc.back();
  if (!(length > 0)) throw Error("the group's path has no length");
  auto at = [&](double a, Point3& pos, Point3& dir) {
    a = std::clamp(a, 0.0, length);
    size_t i = 1;
    while (i + 1 < m && arc[i] < a) ++i;
    const double seg = arc[i] - arc[i - 1], t = seg > 0 ? (a - arc[i - 1]) / seg : 0.0;
    dir = sub(g.ideal[i], g.ideal[i - 1]);
    const double l = norm(dir);
    for (int c = 0; c < 3; ++c) pos[c] = g.ideal[i - 1][c] + t * dir[c], dir[c] = l > 0 ? dir[c] / l : 0.0;
  };
  // Width of the members along the path (their mean vertex extent along the local direction).
  double width = 0;
  for (size_t i = 0; i < m; ++i) {
    Point3 pos, dir;
    at(arc[i], pos, dir);
    double lo = 1e300, hi = -1e300;
    for (const Point3& q : el[g.path[i]].hull_points) lo = std::min(lo, dot(q, dir)), hi = std::max(hi, dot(q, dir));
    width += (hi - lo) / double(m);
  }
  // k exemplars, scaled by m / k along the path, the first and last flush with the group's ends;
  // fewer while the gaps would fall below the minimum feature size.
  if (!(o.exemplar_scale >= 0) || !std::isfinite(o.exemplar_scale) || o.exemplar_scale > double(m))
    throw Error("the exemplar scale must be between 0 and the group's size");
  double scale = 0, pitch = 0;
  while (true) {
    scale = o.exemplar_scale > 0 ? o.exemplar_scale : double(m) / double(k);
    const double w = scale * width, span = length + width;  // centre of first to centre of last + one width
    pitch = (span - w) / double(k - 1);
    if (pitch - w < 0) {  // exemplars would overlap: shrink them to touch
      scale = std::max(1.0, (span / double(k)) / std::max(width, 1e-300));
      pitch = (span - scale * width) / double(k - 1);
    }
    if (k == 2 || pitch - scale * width >= o.min_feature) break;
    --k;
  }
  Replacement out;
  out.removed = g.path;
  for (size_t j = 0; j < k; ++j) {
    // Arc position of the exemplar's centre (the first is centred half a new width from the start).
    const double a = (scale * width - width) / 2 + double(j) * pitch;
    Point3 centre, dir;
    at(a, centre, dir);
    const size_t src = std::min(m - 1, size_t(std::lround(a / length * double(m - 1))));
    const Element& e = el[g.path[src]];
    const Point3 from = e.centroid;
    const std::vector<Point3> corners = element_corners(scene, e, [&](const Point3& q) {
      const Point3 d = sub(q, from);
      const double along = dot(d, dir);
      Point3 r;
      for (int c = 0; c < 3; ++c) r[c] = centre[c] + d[c] + (scale - 1) * along * dir[c];
      return r;
    });
    out.parts.push_back({e.name + "_summary_" + std::to_string(j), scene.material_of(e.triangles[0]), corners});
  }
  return out;
}

}  // namespace formwerk::gestalt

namespace formwerk::gestalt {

Replacement base_shape_replacement(const Mesh& scene, const std::vector<Element>& el, const std::vector<uint32_t>& members,
                                   const BaseShapeOptions& o, const std::string& name) {
  check_members(el, members);
  if (members.size() < 2) throw Error("base-shape substitution needs a group of at least 2 elements");
  if (!(o.relief > 0 && o.relief <= 1)) throw Error("the relief factor must be in (0, 1]");
  if (!(o.thickness >= 0) || !std::isfinite(o.thickness)) throw Error("the plate thickness must be >= 0");
  if (!(o.margin >= 0) || !std::isfinite(o.margin)) throw Error("the plate margin must be >= 0");
  for (double c : o.toward_viewer)
    if (!std::isfinite(c)) throw Error("the viewer direction must be finite");
  std::vector<uint32_t> tris;
  std::vector<Point3> pts;
  std::vector<uint8_t> member(el.size(), 0);
  for (uint32_t m : members) {
    member[m] = 1;
    tris.insert(tris.end(), el[m].triangles.begin(), el[m].triangles.end());
    pts.insert(pts.end(), el[m].hull_points.begin(), el[m].hull_points.end());
  }
  const PcaResult p = surface_pca(scene, tris);
  const Point3 u = p.axes[0], v = p.axes[1];
  Point3 f = p.axes[2];
  // The plate goes behind the members: away from the viewer, else towards the rest of the scene,
  // else below.
  double side = dot(o.toward_viewer, f);
  if (side == 0) {
    Point3 rest{0, 0, 0};
    double area = 0;
    for (const Element& e : el)
      if (!member[e.id])
        for (int c = 0; c < 3; ++c) rest[c] += e.area * e.centroid[c];
    for (const Element& e : el)
      if (!member[e.id]) area += e.area;
    if (area > 0) {
      for (double& c : rest) c /= area;
      side = -dot(sub(rest, p.mean), f);
    }
    if (std::fabs(side) < 1e-12) side = f[1] != 0 ? f[1] : 1.0;
  }
  if (side < 0)
    for (double& c : f) c = -c;
  double hmin = 1e300, hmax = -1e300;
  std::vector<K::Point_2> flat;
  for (const Point3& q : pts) {
    const Point3 d = sub(q, p.mean);
    hmin = std::min(hmin, dot(d, f)), hmax = std::max(hmax, dot(d, f));
    flat.emplace_back(dot(d, u), dot(d, v));
  }
  std::vector<K::Point_2> hull;
  CGAL::convex_hull_2(flat.begin(), flat.end(), std::back_inserter(hull));
  if (hull.size() < 3) throw Error("the group has no extent in its plane for a base shape");
  // In-plane extent along the hull's own axes (for the default thickness).
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (const K::Point_2& q : hull) umin = std::min(umin, q.x()), umax = std::max(umax, q.x()), vmin = std::min(vmin, q.y()), vmax = std::max(vmax, q.y());
  const double thickness = o.thickness > 0 ? o.thickness : 0.04 * std::min(umax - umin, vmax - vmin);
  if (!(thickness > 0)) throw Error("the group has no extent in its plane for a base shape");
  // The hull grown by the margin (each edge moved out by it; CGAL returns it counter-clockwise).
  std::vector<std::array<double, 2>> poly;
  const size_t h = hull.size();
  for (size_t i = 0; i < h; ++i) {
    const K::Point_2 &a = hull[(i + h - 1) % h], &b = hull[i], &c = hull[(i + 1) % h];
    auto normal = [](const K::Point_2& x, const K::Point_2& y) {
      const double dx = y.x() - x.x(), dy = y.y() - x.y(), l = std::hypot(dx, dy);
      return std::array<double, 2>{dy / l, -dx / l};
    };
    const auto n1 = normal(a, b), n2 = normal(b, c);
    const double k = o.margin / std::max(1e-6, 1 + n1[0] * n2[0] + n1[1] * n2[1]);
    poly.push_back({b.x() + k * (n1[0] + n2[0]), b.y() + k * (n1[1] + n2[1])});
  }
  // The plate: its front slightly above the members' backs, so they sink into it.
  const double depth = hmax - hmin;
  const double front = hmin + 0.1 * o.relief * depth, back = hmin - thickness;
  auto at = [&](const std::array<double, 2>& q, double hh) {
    Point3 r;
    for (int c = 0; c < 3; ++c) r[c] = p.mean[c] + q[0] * u[c] + q[1] * v[c] + hh * f[c];
    return r;
  };
  std::vector<Point3> plate;
  for (size_t i = 1; i + 1 < poly.size(); ++i) {
    plate.insert(plate.end(), {at(poly[0], front), at(poly[i], front), at(poly[i + 1], front)});
    plate.insert(plate.end(), {at(poly[0], back), at(poly[i + 1], back), at(poly[i], back)});
  }
  for (size_t i = 0; i < poly.size(); ++i) {
    const auto &a = poly[i], &b = poly[(i + 1) % poly.size()];
    plate.insert(plate.end(), {at(a, back), at(b, back), at(b, front)});
    plate.insert(plate.end(), {at(a, back), at(b, front), at(a, front)});
  }
  if (signed_volume(plate) < 0)
    for (size_t i = 0; i + 2 < plate.size(); i += 3) std::swap(plate[i + 1], plate[i + 2]);
  // The members as bas-relief: their height above the plate's back plane scaled by the relief.
  std::vector<Point3> corners = plate;
  for (uint32_t m : members) {
    const std::vector<Point3> c = element_corners(scene, el[m], [&](const Point3& q) {
      const double hh = dot(sub(q, p.mean), f);
      const double target = hmin + o.relief * (hh - hmin);
      Point3 r;
      for (int k = 0; k < 3; ++k) r[k] = q[k] + (target - hh) * f[k];
      return r;
    });
    corners.insert(corners.end(), c.begin(), c.end());
  }
  const uint32_t material = el[members[0]].triangles.empty() ? 0 : scene.material_of(el[members[0]].triangles[0]);
  Replacement r;
  r.removed = members;
  r.parts.push_back({name, material, std::move(corners)});
  return r;
}

Mesh apply_replacements(const Mesh& scene, const std::vector<Element>& el, const std::vector<Replacement>& reps) {
  std::vector<uint32_t> removed;
  std::vector<uint8_t> seen(el.size(), 0);
  for (const Replacement& r : reps) {
    check_members(el, r.removed);
    for (uint32_t m : r.removed) {
      if (seen[m]) throw Error("two abstractions replace the same element");
      seen[m] = 1;
      removed.push_back(m);
    }
  }
  Mesh out = without(scene, el, removed);
  for (const Replacement& r : reps)
    for (const Replacement::Part& part : r.parts) add_element(out, part.corners, part.name, part.material);
  return out;
}

Mesh embrace(const Mesh& scene, const std::vector<Element>& el, const std::vector<uint32_t>& members, EmbraceShape shape,
             const std::string& name, double alpha) {
  return apply_replacements(scene, el, {embrace_replacement(scene, el, members, shape, name, alpha)});
}

Mesh summarize(const Mesh& scene, const std::vector<Element>& el, const Candidate& g, const SummarizeOptions& o) {
  return apply_replacements(scene, el, {summarize_replacement(scene, el, g, o)});
}

Mesh substitute_base_shape(const Mesh& scene, const std::vector<Element>& el, const std::vector<uint32_t>& members,
                           const BaseShapeOptions& o, const std::string& name) {
  return apply_replacements(scene, el, {base_shape_replacement(scene, el, members, o, name)});
}

}  // namespace formwerk::gestalt
