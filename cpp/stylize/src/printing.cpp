// GCC sees a maybe-uninitialised temporary inside CGAL's self-intersection test on exact meshes
// (a false positive, at instantiation, so for the whole file).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "formwerk/stylize/printing.h"

#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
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
#include "alpha_wrap.h"
#include "printing_internal.h"
#include "surface_mesh.h"
#include "formwerk/core/vec.h"

namespace formwerk::stylize {

namespace PMP = CGAL::Polygon_mesh_processing;

namespace {
// Rounds exact points to doubles.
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

ExactMesh exact_slabs(const Mesh& solid, const std::vector<Slab>& slabs, const PatternFrame& f) {
  if (slabs.empty()) throw Error("the plane pattern leaves the segment empty");
  const Bounds sb = bounds(solid);
  const double pad = 0.01 * sb.diagonal();
  std::vector<ExactMesh> boxes;
  for (const Slab& b : slabs) {
    // The slab's normal and the two frame axes least along it bound a parallelepiped.
    std::array<size_t, 3> ax{0, 1, 2};
    std::sort(ax.begin(), ax.end(), [&](size_t x, size_t y) { return std::fabs(dot(f.axes[x], b.normal)) > std::fabs(dot(f.axes[y], b.normal)); });
    const Vec3 r0 = b.normal, r1 = f.axes[ax[1]], r2 = f.axes[ax[2]];
    const double det = dot(r0, cross(r1, r2));
    if (!(std::fabs(det) > 1e-6)) throw Error("the plane pattern's families are (nearly) parallel");
    // x with r0.x = s0, r1.x = s1, r2.x = s2 (Cramer's rule).
    auto corner = [&](double s0, double s1, double s2) {
      const Vec3 x = scale(add(add(scale(cross(r1, r2), s0), scale(cross(r2, r0), s1)), scale(cross(r0, r1), s2)), 1 / det);
      return Exact::Point_3(x[0], x[1], x[2]);
    };
    const double lo1 = f.lo[ax[1]] - pad, hi1 = f.hi[ax[1]] + pad, lo2 = f.lo[ax[2]] - pad, hi2 = f.hi[ax[2]] + pad;
    ExactMesh box;
    std::array<ExactMesh::Vertex_index, 8> v;
    for (int k = 0; k < 8; ++k) v[size_t(k)] = box.add_vertex(corner(k & 1 ? b.hi : b.lo, k & 2 ? hi1 : lo1, k & 4 ? hi2 : lo2));
    // Faces outward for a right-handed (r0, r1, r2); reversed below otherwise.
    const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& q : quads) {
      if (det > 0) {
        box.add_face(v[size_t(q[0])], v[size_t(q[1])], v[size_t(q[2])]);
        box.add_face(v[size_t(q[0])], v[size_t(q[2])], v[size_t(q[3])]);
      } else {
        box.add_face(v[size_t(q[0])], v[size_t(q[2])], v[size_t(q[1])]);
        box.add_face(v[size_t(q[0])], v[size_t(q[3])], v[size_t(q[2])]);
      }
    }
    boxes.push_back(std::move(box));
  }
  ExactMesh lattice = unite(std::move(boxes));
  ExactMesh inside = to_exact(to_surface_mesh(solid));
  ExactMesh out;
  bool ok = false;
  try {
    ok = PMP::corefine_and_compute_intersection(lattice, inside, out);
  } catch (const std::exception& ex) {
    throw Error(std::string("the plane pattern could not be cut from the segment: ") + ex.what());
  }
  if (!ok || out.number_of_faces() == 0) throw Error("the plane pattern could not be cut from the segment");
  return out;
}

ExactMesh unite(std::vector<ExactMesh> level) {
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
  return std::move(level.front());
}

Mesh printable_union(const Mesh& parts) { return printable_union_with(parts, {}); }

Mesh printable_union_with(const Mesh& parts, std::vector<ExactMesh> exact_parts) {
  check_consistent(parts);
  if (parts.triangles.empty() && exact_parts.empty()) throw Error("there is nothing to print (an empty model)");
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
    if (PMP::does_self_intersect(solids.back())) {
      // A strand bent more sharply than its radius folds over, one crossing itself overlaps, a cap
      // cut with rounded arithmetic can cross its neighbour: the surface refined along its own
      // intersections, exactly, and the patches inside the solid removed (CGAL autorefinement).
      // The repair must keep the solid (outward; overlaps counted twice in the signed volume go,
      // so it may shrink, but not to less than half); else the faces involved
      // are removed and the holes filled smoothly (CGAL's self-intersection repair), and then
      // refined again.
      const double volume = signed_volume(piece);
      auto kept = [&](const ExactMesh& m) {
        if (!CGAL::is_closed(m) || m.number_of_faces() == 0) return false;
        const double got = CGAL::to_double(PMP::volume(m));
        return got >= 0.5 * volume && got <= 1.01 * volume && PMP::is_outward_oriented(m);
      };
      auto refine = [](ExactMesh& m) {
        try {
          return PMP::experimental::autorefine_and_remove_self_intersections(m);
        } catch (const std::exception&) {
          return false;
        }
      };
      ExactMesh fixed = to_exact(solids.back());
      if (!refine(fixed) || !kept(fixed)) {
        SurfaceMesh local = solids.back();
        bool repaired = false;
        try {
          repaired = PMP::experimental::remove_self_intersections(local);
        } catch (const std::exception&) {
          repaired = false;
        }
        fixed = to_exact(local);
        if (!(repaired && CGAL::is_closed(local) && !PMP::does_self_intersect(local)) && !(refine(fixed) && kept(fixed))) {
          // Last: the piece's alpha wrap, a closed manifold skin a twentieth of the ball away
          // (the ball a quarter of the piece's thinnest extent, so a strand keeps its shape).
          const auto ext = bounds(piece).extent();
          const double alpha = 0.25 * std::max(1e-12, std::min({ext[0], ext[1], ext[2]}));
          Mesh wrapped = alpha_wrap(piece, alpha, alpha / 20);
          SurfaceMesh skin;
          bool closed = false;
          try {
            skin = to_surface_mesh(wrapped);
            closed = CGAL::is_closed(skin) && !PMP::does_self_intersect(skin);
          } catch (const Error&) {
            closed = false;
          }
          if (!closed || !(signed_volume(wrapped) > 0.5 * volume))
            throw Error("part " + std::to_string(index) +
                        " intersects itself beyond repair (a strand bent too sharply?): it cannot be printed as a solid");
          fixed = to_exact(skin);
        } else if (!kept(fixed) && !(repaired && CGAL::is_closed(local) && !PMP::does_self_intersect(local))) {
          throw Error("part " + std::to_string(index) +
                      " intersects itself beyond repair (a strand bent too sharply?): it cannot be printed as a solid");
        }
      }
      solids.pop_back();
      exact_parts.push_back(std::move(fixed));
    }
    ++index;
  }
  if (solids.empty() && exact_parts.empty()) throw Error("there is nothing to print (no part has area)");
  // A balanced tree of corefinement unions (exact predicates, coplanar faces included), neighbours
  // along the longest axis first so that every union stays local.
  std::vector<ExactMesh> exact = std::move(exact_parts);
  for (const SurfaceMesh& sm : solids) exact.push_back(to_exact(sm));
  Bounds b = bounds(parts);
  for (const ExactMesh& m : exact) {
    const auto box = PMP::bbox(m);
    for (int k = 0; k < 3; ++k) {
      b.min[size_t(k)] = b.empty ? box.min(k) : std::min(b.min[size_t(k)], box.min(k));
      b.max[size_t(k)] = b.empty ? box.max(k) : std::max(b.max[size_t(k)], box.max(k));
    }
    b.empty = false;
  }
  const auto e = b.extent();
  const int axis = e[0] >= e[1] && e[0] >= e[2] ? 0 : e[1] >= e[2] ? 1 : 2;
  std::vector<std::pair<double, size_t>> order;
  for (size_t i = 0; i < exact.size(); ++i) {
    const auto box = PMP::bbox(exact[i]);
    order.push_back({0.5 * (box.min(axis) + box.max(axis)), i});
  }
  std::stable_sort(order.begin(), order.end());
  std::vector<ExactMesh> level;
  for (const auto& [c, i] : order) level.push_back(std::move(exact[i]));
  ExactMesh united = unite(std::move(level));
  return round_for_print(united, b.diagonal());
}

Mesh round_for_print(const ExactMesh& exact, double diagonal) {
  // The union is exact, but STL (and the Mesh) hold floats: intersection curves leave needles and
  // caps whose corners round onto each other or flip, and distinct vertices can round onto one
  // point. So, in rounds: round to float and weld what lands on one point, and accept the result
  // when it is closed, manifold and free of self-intersections; else collapse almost degenerate
  // faces (edges up to 1e-6 .. 1e-3 of the diagonal), and refine exactly along what the rounding
  // made intersect, removing the patches that end up inside (CGAL autorefinement), and again.
  auto rounded_mesh = [](const SurfaceMesh& sm) {
    Mesh m;
    append_surface_mesh(m, sm, "print");
    RepairOptions weld;
    weld.keep_attribute_seams = false;
    repair(m, weld);
    return m;
  };
  auto clean = [](const Mesh& m) {
    const ValidationReport v = validate(m);
    if (!v.closed || !v.manifold || !v.oriented) return false;
    try {
      return !PMP::does_self_intersect(to_surface_mesh(m));
    } catch (const Error&) {
      return false;
    }
  };
  SurfaceMesh current = to_inexact(exact);
  Mesh best = rounded_mesh(current);
  for (int round = 1; round <= 4 && !clean(best); ++round) {
    const double collapse = std::pow(10.0, round - 7) * diagonal;
    PMP::experimental::remove_almost_degenerate_faces(current, std::cos((176.0 - 4 * round) / 180 * kPi),
                                                      std::max(20.0, 1000.0 / std::pow(4.0, round)), collapse);
    current.collect_garbage();
    Mesh candidate = rounded_mesh(current);
    if (!clean(candidate)) {
      // Refine the rounded surface along its own intersections.
      try {
        SurfaceMesh on_floats = to_surface_mesh(candidate);
        ExactMesh refined = to_exact(on_floats);
        const double before = signed_volume(candidate);
        if (PMP::experimental::autorefine_and_remove_self_intersections(refined) && CGAL::is_closed(refined)) {
          Mesh repaired = rounded_mesh(to_inexact(refined));
          // Only local repairs: the refinement must keep the solid (it drops whole shells when
          // the rounded surface is not consistently oriented).
          if (std::fabs(signed_volume(repaired) - before) <= 1e-3 * std::fabs(before)) {
            current = to_inexact(refined);
            candidate = std::move(repaired);
          }
        }
      } catch (const std::exception&) {
        // not a manifold surface after welding: try the next collapse length
      }
    }
    best = std::move(candidate);
  }
  return best;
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
    const Vec3 inward = scale(normalized(cross(sub(p1, a), sub(p2, a))), r.volume < 0 ? 1 : -1);
    if (norm(inward) == 0) continue;
    const auto hit = tree.first_hit(add(samples[i], scale(inward, eps)), inward);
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
