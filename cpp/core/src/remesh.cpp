// Isotropic remeshing through CGAL's Polygon Mesh Processing (see repair.h).
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>

#include <cmath>

#include "cgal_surface_mesh.h"
#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"

namespace formwerk {

Mesh isotropic_remeshed(const Mesh& mesh, const RemeshOptions& o) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  using cgal_mesh::SM;
  if (!(o.edge_length > 0) || !std::isfinite(o.edge_length)) throw Error("remeshing: the edge length must be > 0");
  if (!(o.feature_angle_deg > 0 && o.feature_angle_deg < 180)) throw Error("remeshing: the feature angle must be in (0, 180) degrees");
  if (o.iterations < 1 || o.iterations > 20) throw Error("remeshing: iterations must be in [1, 20]");
  if (o.max_triangles < 12) throw Error("remeshing: at least 12 triangles must be allowed");
  check_consistent(mesh);
  if (mesh.triangle_count() == 0) throw Error("remeshing: the mesh has no triangles");
  Mesh welded;
  welded.positions = mesh.positions;
  welded.triangles = mesh.triangles;
  const std::vector<uint32_t> w = exact_weld_map(welded);
  for (uint32_t& v : welded.triangles) v = w[v];
  SM sm;
  if (!cgal_mesh::to_surface_mesh(welded, sm) || !CGAL::is_closed(sm))
    throw Error("remeshing: the mesh must be a closed, oriented manifold");
  // About area / (sqrt(3) / 4 L^2) triangles at edge length L.
  const double area = PMP::area(sm);
  const double L = std::max(o.edge_length, std::sqrt(area / (0.4330127 * double(o.max_triangles))));
  auto ecm = sm.add_property_map<SM::Edge_index, bool>("e:is_feature", false).first;
  PMP::detect_sharp_edges(sm, o.feature_angle_deg, ecm);
  std::vector<SM::Edge_index> features;
  for (auto e : sm.edges())
    if (ecm[e]) features.push_back(e);
  // Feature edges are split first: protected edges are not split by the remeshing itself.
  PMP::split_long_edges(features, L, sm, CGAL::parameters::edge_is_constrained_map(ecm));
  PMP::isotropic_remeshing(sm.faces(), L, sm,
                           CGAL::parameters::number_of_iterations(unsigned(o.iterations)).edge_is_constrained_map(ecm).protect_constraints(true));
  sm.collect_garbage();
  Mesh out;
  std::vector<uint32_t> index(sm.number_of_vertices());
  uint32_t n = 0;
  for (auto v : sm.vertices()) {
    index[v] = n++;
    const auto& p = sm.point(v);
    out.positions.insert(out.positions.end(), {float(p.x()), float(p.y()), float(p.z())});
  }
  for (auto f : sm.faces())
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) out.triangles.push_back(index[v]);
  return out;
}

}  // namespace formwerk
