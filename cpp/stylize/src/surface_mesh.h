// Inside the stylize module only: conversions between the project's Mesh and CGAL's Surface_mesh
// (CGAL types never reach the public headers).
#pragma once
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <map>
#include <string>

#include "formwerk/core/error.h"
#include "formwerk/core/mesh.h"

namespace formwerk::stylize {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

// Throws formwerk::Error for a mesh that is not a manifold surface.
inline SurfaceMesh to_surface_mesh(const Mesh& m) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> v;
  for (size_t i = 0; i < m.vertex_count(); ++i)
    v.push_back(sm.add_vertex(Kernel::Point_3(m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2])));
  for (size_t t = 0; t < m.triangle_count(); ++t)
    if (sm.add_face(v[m.triangles[3 * t]], v[m.triangles[3 * t + 1]], v[m.triangles[3 * t + 2]]) == SurfaceMesh::null_face())
      throw Error("the segment's solid is not a manifold surface");
  return sm;
}

// Appends the surface (faces fanned into triangles) to `out` as one element of the given name
// (`name` empty: no element bookkeeping). Nothing for an empty surface.
inline void append_surface_mesh(Mesh& out, const SurfaceMesh& sm, const std::string& name = "") {
  if (sm.number_of_faces() == 0) return;
  const uint32_t element = uint32_t(out.element_names.size());
  if (!name.empty()) out.element_names.push_back(name);
  std::map<SurfaceMesh::Vertex_index, uint32_t> index;
  for (auto v : sm.vertices()) {
    index[v] = uint32_t(out.vertex_count());
    const Kernel::Point_3& p = sm.point(v);
    out.positions.insert(out.positions.end(), {float(p.x()), float(p.y()), float(p.z())});
  }
  for (auto f : sm.faces()) {
    std::vector<uint32_t> poly;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) poly.push_back(index[v]);
    for (size_t i = 1; i + 1 < poly.size(); ++i) {
      out.triangles.insert(out.triangles.end(), {poly[0], poly[i], poly[i + 1]});
      if (!name.empty()) out.element_ids.push_back(element);
    }
  }
}

}  // namespace formwerk::stylize
