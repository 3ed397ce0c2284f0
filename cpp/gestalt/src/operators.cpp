#include "formwerk/gestalt/operators.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/pca.h"

namespace formwerk::gestalt {

namespace {

Point3 sub(const Point3& a, const Point3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Point3 cross(const Point3& a, const Point3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double norm(const Point3& a) { return std::sqrt(dot(a, a)); }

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

Mesh embrace(const Mesh& scene, const std::vector<Element>& el, const std::vector<uint32_t>& members, EmbraceShape shape,
             const std::string& name) {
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
  } else {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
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
  Mesh out = without(scene, el, members);
  const uint32_t material = el[members[0]].triangles.empty() ? 0 : scene.material_of(el[members[0]].triangles[0]);
  add_element(out, corners, name, material);
  return out;
}

Mesh summarize(const Mesh& scene, const std::vector<Element>& el, const Candidate& g, const SummarizeOptions& o) {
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
  double scale = 0, pitch = 0;
  while (true) {
    scale = double(m) / double(k);
    const double w = scale * width, span = length + width;  // centre of first to centre of last + one width
    pitch = (span - w) / double(k - 1);
    if (pitch - w < 0) {  // exemplars would overlap: shrink them to touch
      scale = std::max(1.0, (span / double(k)) / std::max(width, 1e-300));
      pitch = (span - scale * width) / double(k - 1);
    }
    if (k == 2 || pitch - scale * width >= o.min_feature) break;
    --k;
  }
  Mesh out = without(scene, el, g.path);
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
    add_element(out, corners, e.name + "_summary_" + std::to_string(j), scene.material_of(e.triangles[0]));
  }
  return out;
}

}  // namespace formwerk::gestalt
