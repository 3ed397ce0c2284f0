// Error-bounded simplification by edge collapse through CGAL's Surface Mesh Simplification with
// Garland-Heckbert plane quadrics (see repair.h).
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_filter.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Constrained_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <cmath>
#include <unordered_map>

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

struct PointKey {
  float x, y, z;
  bool operator==(const PointKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PointKeyHash {
  size_t operator()(const PointKey& k) const {
    const std::hash<float> h;
    return h(k.x) * 73856093u ^ h(k.y) * 19349663u ^ h(k.z) * 83492791u;
  }
};

Mesh decimate_all(const Mesh& mesh, double max_error) {
  Mesh out;
  out.materials = mesh.materials;
  out.textures = mesh.textures;
  namespace PMP = CGAL::Polygon_mesh_processing;
  // Exact weld: one soup point per distinct position, remembering the first vertex there.
  std::unordered_map<PointKey, size_t, PointKeyHash> index;
  std::vector<K::Point_3> pts;
  std::vector<uint32_t> origin;  // soup point -> mesh vertex
  std::vector<std::vector<size_t>> polys;
  auto point_of = [&](uint32_t v) {
    const PointKey key{mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]};
    const auto [it, fresh] = index.emplace(key, pts.size());
    if (fresh) {
      pts.emplace_back(key.x, key.y, key.z);
      origin.push_back(v);
    }
    return it->second;
  };
  std::vector<uint32_t> poly_material;
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const size_t a = point_of(mesh.triangles[3 * size_t(t)]), b = point_of(mesh.triangles[3 * size_t(t) + 1]),
                 c = point_of(mesh.triangles[3 * size_t(t) + 2]);
    if (a == b || b == c || a == c || CGAL::collinear(pts[a], pts[b], pts[c])) continue;  // degenerate
    polys.push_back({a, b, c});
    poly_material.push_back(mesh.material_of(t));
  }
  if (polys.empty()) return out;
  // Non-manifold or inconsistently oriented parts: reoriented, with non-manifold points duplicated
  // (the copies are appended and keep their origin through the position).
  // Orientation keeps the polygons' order, so their materials stay in step.
  if (!PMP::is_polygon_soup_a_polygon_mesh(polys)) PMP::orient_polygon_soup(pts, polys);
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
  auto orig = sm.add_property_map<SM::Vertex_index, uint32_t>("v:origin", 0).first;
  for (SM::Vertex_index v : sm.vertices()) {
    const K::Point_3& p = sm.point(v);
    orig[v] = origin[index.at(PointKey{float(p.x()), float(p.y()), float(p.z())})];
  }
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
