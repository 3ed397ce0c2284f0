// Self-intersection test of a triangle mesh through CGAL's Polygon Mesh Processing.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include "formwerk/core/repair.h"

namespace formwerk {

bool self_intersects(const Mesh& mesh) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  namespace PMP = CGAL::Polygon_mesh_processing;
  std::vector<K::Point_3> pts;
  pts.reserve(mesh.vertex_count());
  for (size_t i = 0; i < mesh.vertex_count(); ++i)
    pts.emplace_back(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]);
  std::vector<std::vector<std::size_t>> polys;
  polys.reserve(mesh.triangle_count());
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    polys.push_back({mesh.triangles[3 * t], mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]});
  PMP::orient_polygon_soup(pts, polys);  // duplicates non-manifold vertices so the soup becomes a mesh
  CGAL::Surface_mesh<K::Point_3> sm;
  PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);
  return PMP::does_self_intersect(sm);
}

}  // namespace formwerk
