// Self-intersection test of a triangle mesh through CGAL's Polygon Mesh Processing.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Surface_mesh.h>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"

namespace formwerk {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<K::Point_3>;
void soup(const Mesh& mesh, std::vector<K::Point_3>& pts, std::vector<std::vector<std::size_t>>& polys) {
  pts.reserve(mesh.vertex_count());
  for (size_t i = 0; i < mesh.vertex_count(); ++i)
    pts.emplace_back(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]);
  polys.reserve(mesh.triangle_count());
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    polys.push_back({mesh.triangles[3 * t], mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]});
}

// The mesh as a CGAL surface mesh with the same face order; false if it is no oriented manifold
// (`orient`: then reorient the soup, duplicating non-manifold vertices, instead).
bool to_surface_mesh(const Mesh& mesh, SM& sm, bool orient = false) {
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
}  // namespace

std::vector<std::pair<uint32_t, uint32_t>> self_intersecting_pairs(const Mesh& mesh, const std::vector<uint32_t>* faces) {
  SM sm;
  if (!to_surface_mesh(mesh, sm)) throw Error("self-intersection test: the mesh is not an oriented manifold");
  std::vector<std::pair<SM::Face_index, SM::Face_index>> pairs;
  if (faces) {
    std::vector<SM::Face_index> range;
    range.reserve(faces->size());
    for (uint32_t f : *faces)
      if (f < sm.number_of_faces()) range.push_back(SM::Face_index(f));
    CGAL::Polygon_mesh_processing::self_intersections(range, sm, std::back_inserter(pairs));
  } else {
    CGAL::Polygon_mesh_processing::self_intersections(sm, std::back_inserter(pairs));
  }
  std::vector<std::pair<uint32_t, uint32_t>> out;
  out.reserve(pairs.size());
  for (const auto& p : pairs) out.push_back({uint32_t(p.first), uint32_t(p.second)});
  return out;
}

bool self_intersects(const Mesh& mesh) {
  SM sm;
  to_surface_mesh(mesh, sm, true);
  return CGAL::Polygon_mesh_processing::does_self_intersect(sm);
}

}  // namespace formwerk
