// Error-bounded simplification by edge collapse through CGAL's Surface Mesh Simplification with
// Garland-Heckbert plane quadrics (see repair.h).
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_filter.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Constrained_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <cmath>

#include "cgal_surface_mesh.h"
#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"

namespace formwerk {

namespace {

namespace SMS = CGAL::Surface_mesh_simplification;
using cgal_mesh::K;
using cgal_mesh::SM;

// Stops before the first collapse (they come cheapest first) whose quadric error exceeds the bound.
struct QuadricErrorStop {
  double max_cost;
  template <typename Profile>
  bool operator()(const typename Profile::FT& cost, const Profile&, std::size_t, std::size_t) const {
    return cost > max_cost;
  }
};

// Keeps each soup point's mesh vertex when the orientation duplicates non-manifold points.
struct OriginVisitor : CGAL::Polygon_mesh_processing::Default_orientation_visitor {
  std::vector<uint32_t>* origin;
  void duplicated_vertex(std::size_t old_id, std::size_t new_id) {
    if (origin->size() <= new_id) origin->resize(new_id + 1);
    (*origin)[new_id] = (*origin)[old_id];
  }
};

Mesh decimate_all(const Mesh& mesh, double max_error) {
  Mesh out;
  out.materials = mesh.materials;
  out.textures = mesh.textures;
  namespace PMP = CGAL::Polygon_mesh_processing;
  // Exact weld (core's): one soup point per distinct position used by a non-degenerate triangle,
  // remembering the first vertex there.
  const std::vector<uint32_t> weld = exact_weld_map(mesh);
  std::vector<int64_t> point_index(mesh.vertex_count(), -1);
  std::vector<K::Point_3> pts;
  std::vector<uint32_t> origin;  // soup point -> mesh vertex
  std::vector<std::vector<size_t>> polys;
  std::vector<uint32_t> poly_material;
  auto position = [&](uint32_t v) { return K::Point_3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]); };
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const uint32_t a = weld[mesh.triangles[3 * t]], b = weld[mesh.triangles[3 * t + 1]], c = weld[mesh.triangles[3 * t + 2]];
    if (a == b || b == c || a == c || CGAL::collinear(position(a), position(b), position(c))) continue;  // degenerate
    std::vector<size_t> poly;
    for (uint32_t v : {a, b, c}) {
      if (point_index[v] < 0) {
        point_index[v] = int64_t(pts.size());
        pts.push_back(position(v));
        origin.push_back(v);
      }
      poly.push_back(size_t(point_index[v]));
    }
    polys.push_back(std::move(poly));
    poly_material.push_back(mesh.material_of(t));
  }
  if (polys.empty()) return out;
  // Non-manifold or inconsistently oriented parts: reoriented, with non-manifold points duplicated
  // (appended; the visitor gives them their origin). Orientation keeps the polygons' order, so
  // their materials stay in step.
  if (!PMP::is_polygon_soup_a_polygon_mesh(polys)) {
    OriginVisitor visitor;
    visitor.origin = &origin;
    PMP::orient_polygon_soup(pts, polys, CGAL::parameters::visitor(visitor));
  }
  SM sm;
  PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);
  auto face_material = sm.add_property_map<SM::Face_index, uint32_t>("f:material", 0).first;
  {
    size_t i = 0;
    for (SM::Face_index f : sm.faces()) face_material[f] = poly_material[i++];
  }
  // Edges between materials are kept (neither collapsed nor moved), so the parts stay joined.
  auto constrained = sm.add_property_map<SM::Edge_index, bool>("e:material_border", false).first;
  for (SM::Edge_index e : sm.edges()) {
    const SM::Halfedge_index h = sm.halfedge(e), o = sm.opposite(h);
    if (!sm.is_border(h) && !sm.is_border(o) && face_material[sm.face(h)] != face_material[sm.face(o)]) constrained[e] = true;
  }
  // Every soup point is used, so the surface mesh's vertex i is soup point i.
  if (sm.number_of_vertices() != pts.size() || origin.size() != pts.size())
    throw Error("simplification: the polygon soup did not convert one to one");
  auto orig = sm.add_property_map<SM::Vertex_index, uint32_t>("v:origin", 0).first;
  for (SM::Vertex_index v : sm.vertices()) orig[v] = origin[size_t(v)];
  if (CGAL::is_triangle_mesh(sm) && sm.number_of_faces() > 1) {
    SMS::GarlandHeckbert_plane_policies<SM, K> gh(sm);
    using Placement = SMS::Constrained_placement<SMS::LindstromTurk_placement<SM>, decltype(constrained)>;
    SMS::edge_collapse(sm, QuadricErrorStop{max_error * max_error},
                       CGAL::parameters::edge_is_constrained_map(constrained)
                           .get_cost(gh.get_cost())
                           .get_placement(Placement(constrained))
                           .filter(SMS::Bounded_normal_change_filter<>()));
    sm.collect_garbage();
  }
  std::vector<uint32_t> out_index(sm.number_of_vertices());
  const bool normals = !mesh.normals.empty(), uvs = !mesh.uvs.empty();
  for (SM::Vertex_index v : sm.vertices()) {
    out_index[v] = uint32_t(out.vertex_count());
    const K::Point_3& p = sm.point(v);
    out.positions.insert(out.positions.end(), {float(p.x()), float(p.y()), float(p.z())});
    const uint32_t o = orig[v];
    if (normals) out.normals.insert(out.normals.end(), &mesh.normals[3 * size_t(o)], &mesh.normals[3 * size_t(o)] + 3);
    if (uvs) out.uvs.insert(out.uvs.end(), &mesh.uvs[2 * size_t(o)], &mesh.uvs[2 * size_t(o)] + 2);
  }
  for (SM::Face_index f : sm.faces()) {
    for (SM::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(f), sm)) out.triangles.push_back(out_index[v]);
    if (!mesh.material_ids.empty()) out.material_ids.push_back(face_material[f]);
  }
  return out;
}

}  // namespace

Mesh decimated(const Mesh& mesh, const DecimateOptions& o) {
  if (!(o.max_error > 0) || !std::isfinite(o.max_error)) throw Error("simplification: the largest error must be a finite number > 0");
  check_consistent(mesh);
  Mesh out = decimate_all(mesh, o.max_error);
  check_consistent(out);
  return out;
}

}  // namespace formwerk
