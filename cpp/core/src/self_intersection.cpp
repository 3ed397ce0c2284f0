// Self-intersection test of a triangle mesh through CGAL's Polygon Mesh Processing.
#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "cgal_surface_mesh.h"

namespace formwerk {

using cgal_mesh::SM;
using cgal_mesh::to_surface_mesh;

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
