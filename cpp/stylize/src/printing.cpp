#include "formwerk/stylize/printing.h"

#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <nlohmann/json.hpp>

#include "formwerk/core/aabb_tree.h"
#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/surface_sampling.h"
#include "formwerk/core/union_find.h"
#include "formwerk/stylize/segments.h"
#include "surface_mesh.h"
#include "vec3.h"

namespace formwerk::stylize {

namespace PMP = CGAL::Polygon_mesh_processing;
// Unions with exact constructions: with rounded intersection points an intermediate union can
// intersect itself, which the next corefinement does not survive.
using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactMesh = CGAL::Surface_mesh<Exact::Point_3>;

namespace {
ExactMesh to_exact(const SurfaceMesh& sm) {
  ExactMesh out;
  std::map<SurfaceMesh::Vertex_index, ExactMesh::Vertex_index> map;
  for (auto v : sm.vertices()) {
    const Kernel::Point_3& p = sm.point(v);
    map[v] = out.add_vertex(Exact::Point_3(p.x(), p.y(), p.z()));
  }
  for (auto f : sm.faces()) {
    std::vector<ExactMesh::Vertex_index> poly;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) poly.push_back(map[v]);
    out.add_face(poly);
  }
  return out;
}
SurfaceMesh to_inexact(const ExactMesh& sm) {
  SurfaceMesh out;
  std::map<ExactMesh::Vertex_index, SurfaceMesh::Vertex_index> map;
  for (auto v : sm.vertices()) {
    const Exact::Point_3& p = sm.point(v);
    map[v] = out.add_vertex(Kernel::Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())));
  }
  for (auto f : sm.faces()) {
    std::vector<SurfaceMesh::Vertex_index> poly;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) poly.push_back(map[v]);
    out.add_face(poly);
  }
  return out;
}
}  // namespace

Mesh printable_union(const Mesh& parts) {
  check_consistent(parts);
  if (parts.triangles.empty()) throw Error("there is nothing to print (an empty model)");
  // Pieces: per element (parts may touch or overlap one another), triangles connected across
  // edges (`by_index`: through shared vertex indices, then welded each on its own, as the growth
  // patterns build their strands and joints; else welded as a whole, as files store faces with
  // their own corners).
  auto split = [](const Mesh& m, bool by_index) {
    Mesh welded = m;
    welded.normals.clear(), welded.uvs.clear(), welded.element_ids.clear(), welded.element_names.clear();
    welded.material_ids.clear(), welded.materials.clear(), welded.textures.clear();
    RepairOptions weld;
    weld.keep_attribute_seams = false;
    if (!by_index) repair(welded, weld);
    UnionFind uf(welded.triangle_count());
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge_owner;
    for (uint32_t t = 0; t < welded.triangle_count(); ++t)
      for (int k = 0; k < 3; ++k) {
        uint32_t a0 = welded.triangles[3 * t + size_t(k)], a1 = welded.triangles[3 * t + size_t(k + 1) % 3];
        if (a0 > a1) std::swap(a0, a1);
        const auto [it, fresh] = edge_owner.insert({{a0, a1}, t});
        if (!fresh) uf.unite(it->second, t);
      }
    std::map<uint32_t, std::vector<uint32_t>> by_root;  // root -> index buffer
    for (uint32_t t = 0; t < welded.triangle_count(); ++t)
      for (int k = 0; k < 3; ++k) by_root[uf.find(t)].push_back(welded.triangles[3 * t + size_t(k)]);
    std::vector<Mesh> out;
    for (const auto& [root, idx] : by_root) {
      out.push_back(with_triangles(welded, idx));
      repair(out.back(), weld);
    }
    return out;
  };
  std::vector<Mesh> pieces;
  for (uint32_t e = 0; e < std::max<size_t>(1, parts.element_names.size()); ++e) {
    const Mesh element = parts.element_names.empty() ? parts : extract_element(parts, e);
    std::vector<Mesh> own = split(element, true);
    if (!std::all_of(own.begin(), own.end(), [](const Mesh& p) { return p.triangles.empty() || validate(p).closed; }))
      own = split(element, false);
    for (Mesh& p : own) pieces.push_back(std::move(p));
  }
  std::vector<SurfaceMesh> solids;
  size_t index = 0;
  for (Mesh& piece : pieces) {
    repair(piece);
    if (piece.triangles.empty()) continue;
    const ValidationReport v = validate(piece);
    if (!v.closed || !v.oriented)
      throw Error("part " + std::to_string(index) + " is not a closed, consistently oriented surface (" +
                  std::to_string(v.boundary_edges) + " boundary edges, " + std::to_string(v.non_manifold_edges) +
                  " non-manifold edges): it cannot be printed as a solid");
    if (signed_volume(piece) < 0)
      for (size_t t = 0; t < piece.triangle_count(); ++t) std::swap(piece.triangles[3 * t + 1], piece.triangles[3 * t + 2]);
    solids.push_back(to_surface_mesh(piece));
    if (PMP::does_self_intersect(solids.back()))
      throw Error("part " + std::to_string(index) + " intersects itself (a strand bent too sharply?): it cannot be printed as a solid");
    ++index;
  }
  if (solids.empty()) throw Error("there is nothing to print (no part has area)");
  // A balanced tree of corefinement unions (exact predicates, coplanar faces included), neighbours
  // along the longest axis first so that every union stays local.
  const Bounds b = bounds(parts);
  const auto e = b.extent();
  const int axis = e[0] >= e[1] && e[0] >= e[2] ? 0 : e[1] >= e[2] ? 1 : 2;
  auto centre = [&](const ExactMesh& sm) {
    const auto box = CGAL::Polygon_mesh_processing::bbox(sm);
    return 0.5 * (box.min(axis) + box.max(axis));
  };
  std::vector<std::pair<double, size_t>> order;
  for (size_t i = 0; i < solids.size(); ++i) order.push_back({centre(to_exact(solids[i])), i});
  std::sort(order.begin(), order.end());
  std::vector<ExactMesh> level;
  for (const auto& [c, i] : order) level.push_back(to_exact(solids[i]));
  while (level.size() > 1) {
    std::vector<ExactMesh> next;
    for (size_t i = 0; i + 1 < level.size(); i += 2) {
      ExactMesh& x = level[i];
      ExactMesh& y = level[i + 1];
      ExactMesh u;
      bool ok = false;
      try {
        ok = PMP::corefine_and_compute_union(x, y, u);
      } catch (const std::exception& ex) {
        throw Error(std::string("the parts' union could not be computed: ") + ex.what());
      }
      if (!ok) throw Error("the parts' union could not be computed (touching parts whose union is not a manifold surface)");
      next.push_back(std::move(u));
    }
    if (level.size() % 2) next.push_back(std::move(level.back()));
    level = std::move(next);
  }
  SurfaceMesh all = to_inexact(level.front());
  // The union is clean in double precision, but STL (and the Mesh) hold floats: intersection
  // curves leave needles and caps whose corners round onto each other or flip. So: collapse
  // almost degenerate faces (edges up to 1e-4 of the diagonal), round to float, remove the faces
  // that rounding made degenerate, and repair what still intersects.
  const double diagonal = b.diagonal();
  auto round_to_float = [](SurfaceMesh& sm) {
    for (auto v : sm.vertices()) {
      const Kernel::Point_3 p = sm.point(v);
      sm.point(v) = Kernel::Point_3(double(float(p.x())), double(float(p.y())), double(float(p.z())));
    }
  };
  // Rounded as it is if that stays clean; else after collapsing needles and caps in double
  // precision with growing collapse lengths (1e-6 .. 1e-3 of the diagonal).
  for (int pass = 0; pass < 5; ++pass) {
    if (pass > 0) {
      const double collapse = std::pow(10.0, pass - 7) * diagonal;
      PMP::experimental::remove_almost_degenerate_faces(all, std::cos((176.0 - 4 * pass) / 180 * 3.14159265358979),
                                                        std::max(20.0, 1000.0 / std::pow(4.0, pass)), collapse);
      all.collect_garbage();
    }
    SurfaceMesh rounded = all;
    round_to_float(rounded);
    PMP::remove_degenerate_edges(rounded);
    PMP::remove_degenerate_faces(rounded);
    rounded.collect_garbage();
    const bool clean = CGAL::is_closed(rounded) && !PMP::does_self_intersect(rounded);
    if (clean || pass == 4) {
      all = std::move(rounded);
      break;
    }
  }
  Mesh out;
  append_surface_mesh(out, all, "print");
  return out;
}

PrintReport print_report(const Mesh& surface, const PrintOptions& o) {
  if (!(o.print_size > 0) || !std::isfinite(o.print_size)) throw Error("the print size must be > 0 mm");
  if (!(o.resolution > 0) || !std::isfinite(o.resolution)) throw Error("the printer resolution must be > 0 mm");
  if (o.thickness_samples < 1 || o.thickness_samples > 1000000) throw Error("thickness samples must be in [1, 1000000]");
  check_consistent(surface);
  if (surface.triangles.empty()) throw Error("there is nothing to print (an empty model)");
  PrintReport r;
  r.triangles = surface.triangle_count();
  const ValidationReport v = validate(surface);
  r.closed = v.closed;
  r.manifold = v.manifold;
  {
    Mesh welded = surface;
    RepairOptions ro;
    ro.keep_attribute_seams = false;
    repair(welded, ro);
    std::vector<uint32_t> all(welded.triangle_count());
    std::iota(all.begin(), all.end(), 0u);
    const auto shells = connected_components(welded, all);
    r.components = shells.size();
    for (const auto& shell : shells) r.voids += signed_volume(with_triangles(welded, [&] {
                                               std::vector<uint32_t> idx;
                                               for (uint32_t t : shell)
                                                 for (int k = 0; k < 3; ++k) idx.push_back(welded.triangles[3 * size_t(t) + size_t(k)]);
                                               return idx;
                                             }())) < 0;
    r.volume = signed_volume(welded);
    try {
      r.self_intersecting = PMP::does_self_intersect(to_surface_mesh(welded));
    } catch (const Error&) {
      r.self_intersecting = true;  // not even a manifold surface
    }
  }
  const Bounds b = bounds(surface);
  const auto e = b.extent();
  r.scale = o.print_size / std::max({e[0], e[1], e[2], 1e-300});
  // Wall thickness: from each sample a ray against its face normal to the next surface.
  const AabbTree tree(surface);
  Random rng(o.seed);
  std::vector<uint32_t> tris;
  const auto samples = sample_surface(surface, {}, o.thickness_samples, rng, &tris);
  std::vector<double> thickness;
  const double eps = 1e-7 * b.diagonal();
  for (size_t i = 0; i < samples.size(); ++i) {
    const uint32_t t = tris[i];
    auto corner = [&](int k) {
      const auto q = surface.vertex(surface.triangles[3 * size_t(t) + size_t(k)]);
      return Vec3{q[0], q[1], q[2]};
    };
    const Vec3 a = corner(0), p1 = corner(1), p2 = corner(2);
    const Vec3 inward = mul(unit(cross(sub(p1, a), sub(p2, a))), r.volume < 0 ? 1 : -1);
    if (norm(inward) == 0) continue;
    const auto hit = tree.first_hit(add(samples[i], mul(inward, eps)), inward);
    if (hit) thickness.push_back((hit->distance + eps) * r.scale);
  }
  if (!thickness.empty()) {
    std::sort(thickness.begin(), thickness.end());
    r.min_thickness = thickness.front();
    r.thickness_p01 = thickness[thickness.size() / 100];
    r.thin_fraction = double(std::lower_bound(thickness.begin(), thickness.end(), o.resolution) - thickness.begin()) / double(thickness.size());
  }
  r.printable = r.closed && r.manifold && !r.self_intersecting && r.volume > 0 && r.thickness_p01 >= o.resolution;
  return r;
}

std::string print_report_json(const PrintReport& r, int indent) {
  nlohmann::ordered_json j = {{"printable", r.printable},       {"closed", r.closed},
                              {"manifold", r.manifold},         {"self_intersecting", r.self_intersecting},
                              {"triangles", r.triangles},       {"components", r.components}, {"voids", r.voids},
                              {"volume", r.volume},             {"mm_per_unit", r.scale},
                              {"min_thickness_mm", r.min_thickness}, {"thickness_p01_mm", r.thickness_p01},
                              {"thin_fraction", r.thin_fraction}};
  return j.dump(indent);
}

}  // namespace formwerk::stylize
