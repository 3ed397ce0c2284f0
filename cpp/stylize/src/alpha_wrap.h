// Inside the stylize module only: CGAL's alpha wrap (Portaneri et al., "Alpha Wrapping with an
// Offset", SIGGRAPH 2022) of a mesh: a closed, manifold surface around it.
#pragma once
#include <CGAL/alpha_wrap_3.h>

#include <array>
#include <vector>

#include "formwerk/core/mesh.h"
#include "surface_mesh.h"

namespace formwerk::stylize {

// The wrap with ball radius `alpha` at distance `offset` from the input (mesh units).
inline Mesh alpha_wrap(const Mesh& part, double alpha, double offset) {
  std::vector<Kernel::Point_3> pts;
  for (size_t v = 0; v < part.vertex_count(); ++v) pts.emplace_back(part.positions[3 * v], part.positions[3 * v + 1], part.positions[3 * v + 2]);
  std::vector<std::array<size_t, 3>> faces;
  for (size_t t = 0; t < part.triangle_count(); ++t)
    faces.push_back({part.triangles[3 * t], part.triangles[3 * t + 1], part.triangles[3 * t + 2]});
  SurfaceMesh wrap;
  CGAL::alpha_wrap_3(pts, faces, alpha, offset, wrap);
  Mesh out;
  append_surface_mesh(out, wrap);
  return out;
}

}  // namespace formwerk::stylize
