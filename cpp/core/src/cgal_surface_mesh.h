// A formwerk::Mesh as a CGAL surface mesh (Epick), for the CGAL Polygon Mesh Processing wrappers.
#pragma once
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk::cgal_mesh {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<K::Point_3>;

inline void soup(const Mesh& mesh, std::vector<K::Point_3>& pts, std::vector<std::vector<std::size_t>>& polys) {
  pts.reserve(mesh.vertex_count());
  for (size_t i = 0; i < mesh.vertex_count(); ++i)
    pts.emplace_back(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]);
  polys.reserve(mesh.triangle_count());
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    polys.push_back({mesh.triangles[3 * t], mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]});
}

// The mesh as a CGAL surface mesh with the same face order; false if it is no oriented manifold
// (`orient`: then reorient the soup, duplicating non-manifold vertices, instead).
inline bool to_surface_mesh(const Mesh& mesh, SM& sm, bool orient = false) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  std::vector<K::Point_3> pts;
  std::vector<std::vector<std::size_t>> polys;
  soup(mesh, pts, polys);
  if (!PMP::is_polygon_soup_a_polygon_mesh(polys)) {
    if (!orient) return false;
    PMP::orient_polygon_soup(pts, polys);
  }
  PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);
  return true;
}
}  // namespace formwerk::cgal_mesh
