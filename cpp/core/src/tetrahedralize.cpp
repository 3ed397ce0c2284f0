// Constrained Delaunay tetrahedralisation of a closed surface with TetGen 1.5 (Si, ACM TOMS 2015).
// The surface is welded and checked first (closed, manifold, no self-intersection via CGAL PMP)
// so users get a message about their mesh instead of TetGen's exit codes.
#include "formwerk/core/tetrahedralize.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <tetgen.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>
#include <unordered_map>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/vec.h"

namespace formwerk {

namespace {
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
namespace PMP = CGAL::Polygon_mesh_processing;

double signed_volume6(const double* a, const double* b, const double* c, const double* d) {
  double u[3], v[3], w[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
    w[k] = d[k] - a[k];
  }
  return (u[1] * v[2] - u[2] * v[1]) * w[0] + (u[2] * v[0] - u[0] * v[2]) * w[1] + (u[0] * v[1] - u[1] * v[0]) * w[2];
}

std::string tetgen_message(int code) {
  switch (code) {
    case 1: return "TetGen ran out of memory (lower the quality bound or raise the maximum volume)";
    case 3: return "TetGen found a self-intersection in the surface";
    case 4: return "TetGen found a very small input feature (nearly coincident vertices or edges)";
    case 5: return "TetGen found two nearly coincident input faces";
    case 10: return "TetGen found an input error";
    case 2: return "TetGen failed on an internal inconsistency (error 2)";
    default: return "TetGen failed with internal error " + std::to_string(code);
  }
}

// One facet per triangle (3 point indices each) in TetGen's input.
void set_triangle_facets(tetgenio& in, size_t count, const std::function<const uint32_t*(size_t)>& triangle) {
  in.numberoffacets = int(count);
  in.facetlist = new tetgenio::facet[count];
  for (size_t f = 0; f < count; ++f) {
    tetgenio::facet& fa = in.facetlist[f];
    tetgenio::init(&fa);
    fa.numberofpolygons = 1;
    fa.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&fa.polygonlist[0]);
    fa.polygonlist[0].numberofvertices = 3;
    fa.polygonlist[0].vertexlist = new int[3];
    const uint32_t* t = triangle(f);
    for (int i = 0; i < 3; ++i) fa.polygonlist[0].vertexlist[i] = int(t[i]);
  }
}

// Runs TetGen with these switches; its failures become formwerk::Error, and so do empty or too
// large results.
void run_tetgen(const std::string& switches, tetgenio& in, tetgenio& out, size_t max_tets) {
  try {
    ::tetrahedralize(const_cast<char*>(switches.c_str()), &in, &out);
  } catch (int code) {
    if (code == 2) throw TetGenInternalError(tetgen_message(code));
    throw Error(tetgen_message(code));
  }
  if (out.numberoftetrahedra <= 0) throw Error("TetGen produced no tetrahedra");
  if (size_t(out.numberoftetrahedra) > max_tets) throw Error("TetGen produced more tets than the limit");
}
}  // namespace

TetMesh tetrahedralize(const Mesh& input, const TetrahedralizeOptions& o) {
  if (!(o.quality == 0 || (o.quality >= 1.0 && o.quality <= 100.0)))
    throw Error("quality (radius-edge ratio) must be 0 (off) or between 1.0 and 100; smaller bounds do not terminate");
  if (!(o.max_volume >= 0) || !std::isfinite(o.max_volume)) throw Error("maximum tet volume must be a finite number >= 0");
  if (input.triangles.empty()) throw Error("cannot tetrahedralise an empty mesh");

  Mesh mesh;
  mesh.positions = input.positions;
  mesh.triangles = input.triangles;
  RepairOptions ro;
  ro.keep_attribute_seams = false;
  RepairReport rep = repair(mesh, ro);
  const ValidationReport& v = rep.after;
  // Holes first: where two holes touch, their vertices are non-manifold too, and "not manifold"
  // would hide that the surface is simply open.
  if (v.non_manifold_edges > 0)
    throw Error("the mesh is not manifold (" + std::to_string(v.non_manifold_edges) + " non-manifold edges, " +
                std::to_string(v.non_manifold_vertices) + " non-manifold vertices); tetrahedralisation needs a watertight surface");
  if (!v.closed)
    throw Error("the mesh is not closed (" + std::to_string(v.boundary_edges) + " boundary edges in " +
                std::to_string(v.boundary_loops) + (v.boundary_loops == 1 ? " hole" : " holes") +
                "); tetrahedralisation needs a watertight surface");
  if (v.non_manifold_vertices > 0)
    throw Error("the mesh is not manifold (" + std::to_string(v.non_manifold_vertices) +
                " vertices where parts of the surface touch at a point); tetrahedralisation needs a watertight surface");

  // Oriented copy for CGAL checks and the volume estimate.
  std::vector<Epick::Point_3> pts;
  for (size_t i = 0; i < mesh.vertex_count(); ++i)
    pts.emplace_back(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]);
  std::vector<std::vector<std::size_t>> polys;
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    polys.push_back({mesh.triangles[3 * t], mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]});
  if (o.check_self_intersections) {
    std::vector<Epick::Point_3> soup_pts = pts;
    std::vector<std::vector<std::size_t>> soup = polys;
    PMP::orient_polygon_soup(soup_pts, soup);
    CGAL::Surface_mesh<Epick::Point_3> sm;
    PMP::polygon_soup_to_polygon_mesh(soup_pts, soup, sm);
    if (PMP::does_self_intersect(sm)) throw Error("the mesh intersects itself; tetrahedralisation needs a surface without self-intersections");
  }
  if (o.max_volume > 0) {
    double vol6 = 0;
    const double origin[3] = {0, 0, 0};
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      double p[3][3];
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) p[i][k] = mesh.positions[3 * mesh.triangles[3 * t + i] + k];
      vol6 += signed_volume6(origin, p[0], p[1], p[2]);
    }
    double estimate = std::fabs(vol6 / 6.0) / o.max_volume;
    if (estimate > double(o.max_tets))
      throw Error("the maximum tet volume is too small for this mesh: about " + std::to_string(size_t(estimate)) +
                  " tets, above the limit of " + std::to_string(o.max_tets));
  }

  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = int(mesh.vertex_count());
  in.pointlist = new REAL[mesh.positions.size()];
  for (size_t i = 0; i < mesh.positions.size(); ++i) in.pointlist[i] = mesh.positions[i];
  set_triangle_facets(in, mesh.triangle_count(), [&](size_t f) { return &mesh.triangles[3 * f]; });
  std::ostringstream sw;
  sw << "pzQ";
  if (o.quality > 0) sw << "q" << o.quality;
  if (o.max_volume > 0) sw << "a" << o.max_volume;
  run_tetgen(sw.str(), in, out, o.max_tets);

  TetMesh r;
  r.points.assign(out.pointlist, out.pointlist + 3 * size_t(out.numberofpoints));
  r.tets.resize(4 * size_t(out.numberoftetrahedra));
  const int corners = out.numberofcorners;
  for (int t = 0; t < out.numberoftetrahedra; ++t) {
    uint32_t* q = &r.tets[4 * size_t(t)];
    for (int i = 0; i < 4; ++i) q[i] = uint32_t(out.tetrahedronlist[size_t(t) * corners + i]);
    if (signed_volume6(&r.points[3 * q[0]], &r.points[3 * q[1]], &r.points[3 * q[2]], &r.points[3 * q[3]]) < 0)
      std::swap(q[2], q[3]);
  }
  // Boundary faces: faces of exactly one tet, oriented away from its fourth vertex.
  std::map<std::array<uint32_t, 3>, std::pair<int, std::array<uint32_t, 3>>> faces;
  static const int F[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};  // outward for positive tets
  for (size_t t = 0; t < r.tet_count(); ++t) {
    const uint32_t* q = &r.tets[4 * t];
    for (const auto& f : F) {
      std::array<uint32_t, 3> face{q[f[0]], q[f[1]], q[f[2]]};
      std::array<uint32_t, 3> key = face;
      std::sort(key.begin(), key.end());
      auto [it, inserted] = faces.emplace(key, std::make_pair(1, face));
      if (!inserted) ++it->second.first;
    }
  }
  for (const auto& [key, val] : faces)
    if (val.first == 1) r.boundary_faces.insert(r.boundary_faces.end(), val.second.begin(), val.second.end());
  return r;
}

TetQuality tet_quality(const TetMesh& m) {
  TetQuality q;
  q.min_dihedral_deg = 180;
  q.max_dihedral_deg = 0;
  q.min_volume = m.tet_count() ? 1e300 : 0;
  const double rad2deg = 180.0 / kPi;
  static const int F[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (size_t t = 0; t < m.tet_count(); ++t) {
    const double* p[4];
    for (int i = 0; i < 4; ++i) p[i] = &m.points[3 * m.tets[4 * t + i]];
    double vol = signed_volume6(p[0], p[1], p[2], p[3]) / 6.0;
    q.total_volume += vol;
    q.min_volume = std::min(q.min_volume, vol);
    double n[4][3];
    for (int f = 0; f < 4; ++f) {
      const double *a = p[F[f][0]], *b = p[F[f][1]], *c = p[F[f][2]];
      double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      double x[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
      double len = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
      for (int k = 0; k < 3; ++k) n[f][k] = len > 0 ? x[k] / len : 0;
    }
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        double c = n[a][0] * n[b][0] + n[a][1] * n[b][1] + n[a][2] * n[b][2];
        double ang = 180.0 - std::acos(std::max(-1.0, std::min(1.0, c))) * rad2deg;
        q.min_dihedral_deg = std::min(q.min_dihedral_deg, ang);
        q.max_dihedral_deg = std::max(q.max_dihedral_deg, ang);
      }
  }
  if (m.tet_count() == 0) q.min_dihedral_deg = 0;
  return q;
}

Mesh boundary_mesh(const TetMesh& m) {
  Mesh out;
  out.positions.reserve(m.points.size());
  for (double x : m.points) out.positions.push_back(float(x));
  out.triangles = m.boundary_faces;
  Mesh compact = out;
  RepairOptions ro;
  ro.drop_degenerate = false;
  ro.drop_duplicates = false;
  repair(compact, ro);  // drops interior (Steiner) points that no boundary face uses
  compact.element_names = {"boundary"};
  compact.element_ids.assign(compact.triangle_count(), 0);
  return compact;
}

}  // namespace formwerk

// ---- Labelled domain ----------------------------------------------------------------------------
namespace formwerk {

namespace {
struct FaceKey {
  uint32_t v[3];
  bool operator==(const FaceKey& o) const { return v[0] == o.v[0] && v[1] == o.v[1] && v[2] == o.v[2]; }
};
struct FaceKeyHash {
  size_t operator()(const FaceKey& k) const {
    uint64_t h = k.v[0] * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t(k.v[1]) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2));
    h ^= (uint64_t(k.v[2]) + 0x85EBCA77C2B2AE63ull + (h << 6) + (h >> 2));
    return size_t(h);
  }
};
FaceKey sorted_key(uint32_t a, uint32_t b, uint32_t c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return {{a, b, c}};
}
}  // namespace

TetDomain tetrahedralize_domain(const std::vector<DomainSurface>& surfaces, const DomainOptions& o) {
  if (surfaces.empty()) throw Error("no surface to embed");
  if (!(o.padding > 0 && o.padding <= 10)) throw Error("domain padding must be in (0, 10] (fraction of the model's diagonal)");
  if (!(o.edge_length >= 0) || !std::isfinite(o.edge_length)) throw Error("edge length must be a finite number >= 0");
  if (!(o.box_edge_factor >= 1 && o.box_edge_factor <= 20)) throw Error("box edge factor must be in [1, 20]");
  if (!(o.quality == 0 || (o.quality >= 1.1 && o.quality <= 100))) throw Error("domain quality must be 0 (off) or in [1.1, 100]");
  if (!(o.volume_factor == 0 || (o.volume_factor >= 1 && o.volume_factor <= 100))) throw Error("volume factor must be 0 (off) or in [1, 100]");

  TetDomain d;
  std::vector<double> pts;
  std::vector<uint32_t> tris;          // all surface triangles, outward, global point indices
  std::vector<uint8_t> tri_label;      // per surface triangle
  double edge_sum = 0;
  size_t edge_count = 0;
  Bounds all;
  for (size_t s = 0; s < surfaces.size(); ++s) {
    const Mesh& in = surfaces[s].mesh;
    const std::string who = surfaces.size() > 1 ? "surface " + std::to_string(s + 1) + ": " : "";
    if (surfaces[s].label == 0) throw Error(who + "label 0 is reserved for the outside");
    check_consistent(in);
    if (in.triangles.empty()) throw Error(who + "the mesh has no triangles");
    const std::vector<uint32_t> w = exact_weld_map(in);
    std::vector<uint32_t> local(in.vertex_count(), UINT32_MAX);
    Mesh welded;
    for (size_t t = 0; t < in.triangle_count(); ++t)
      for (int i = 0; i < 3; ++i) {
        uint32_t v = w[in.triangles[3 * t + i]];
        if (local[v] == UINT32_MAX) {
          local[v] = uint32_t(welded.vertex_count());
          for (int k = 0; k < 3; ++k) welded.positions.push_back(in.positions[3 * v + k]);
        }
        welded.triangles.push_back(local[v]);
      }
    ValidationReport rep = validate(welded);
    if (rep.degenerate_triangles > 0)
      throw Error(who + "the mesh has " + std::to_string(rep.degenerate_triangles) + " degenerate (zero-area) triangles");
    // Holes before pinched vertices, which an open surface has where two holes touch.
    if (rep.non_manifold_edges > 0)
      throw Error(who + "the mesh is not manifold (" + std::to_string(rep.non_manifold_edges) + " non-manifold edges, " +
                  std::to_string(rep.non_manifold_vertices) + " non-manifold vertices)");
    if (!rep.closed)
      throw Error(who + "the mesh is not closed (" + std::to_string(rep.boundary_edges) + " boundary edges in " +
                  std::to_string(rep.boundary_loops) + (rep.boundary_loops == 1 ? " hole" : " holes") + "); growth needs a watertight surface");
    if (!rep.manifold)
      throw Error(who + "the mesh is not manifold (" + std::to_string(rep.non_manifold_vertices) +
                  " vertices where parts of the surface touch at a point)");
    if (!rep.oriented) throw Error(who + "the mesh is not consistently oriented");
    double vol6 = 0;
    const double origin[3] = {0, 0, 0};
    for (size_t t = 0; t < welded.triangle_count(); ++t) {
      double p[3][3];
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) p[i][k] = welded.positions[3 * welded.triangles[3 * t + i] + k];
      vol6 += signed_volume6(origin, p[0], p[1], p[2]);
      for (int i = 0; i < 3; ++i) {
        double e2 = 0;
        for (int k = 0; k < 3; ++k) e2 += (p[i][k] - p[(i + 1) % 3][k]) * (p[i][k] - p[(i + 1) % 3][k]);
        edge_sum += std::sqrt(e2);
        ++edge_count;
      }
    }
    const bool flip = vol6 < 0;
    const uint32_t base = uint32_t(pts.size() / 3);
    for (float x : welded.positions) pts.push_back(x);
    for (size_t t = 0; t < welded.triangle_count(); ++t) {
      uint32_t a = welded.triangles[3 * t], b = welded.triangles[3 * t + 1], c = welded.triangles[3 * t + 2];
      if (flip) std::swap(b, c);
      tris.insert(tris.end(), {base + a, base + b, base + c});
      tri_label.push_back(surfaces[s].label);
    }
    std::vector<uint32_t> map(in.vertex_count());
    for (size_t v = 0; v < in.vertex_count(); ++v) map[v] = local[w[v]] == UINT32_MAX ? UINT32_MAX : base + local[w[v]];
    d.vertex_map.push_back(std::move(map));
    Bounds b = bounds(welded);
    for (int k = 0; k < 3; ++k) {
      all.min[k] = all.empty ? b.min[k] : std::min(all.min[k], b.min[k]);
      all.max[k] = all.empty ? b.max[k] : std::max(all.max[k], b.max[k]);
    }
    all.empty = false;
  }
  const size_t surface_points = pts.size() / 3;
  {  // surfaces must not intersect themselves or each other
    std::vector<Epick::Point_3> soup_pts;
    for (size_t i = 0; i < surface_points; ++i) soup_pts.emplace_back(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]);
    std::vector<std::vector<std::size_t>> soup;
    for (size_t t = 0; t < tris.size() / 3; ++t) soup.push_back({tris[3 * t], tris[3 * t + 1], tris[3 * t + 2]});
    CGAL::Surface_mesh<Epick::Point_3> sm;
    PMP::polygon_soup_to_polygon_mesh(soup_pts, soup, sm);
    if (PMP::does_self_intersect(sm))
      throw Error(surfaces.size() > 1 ? "the surfaces intersect themselves or each other (obstacles must not touch the model)"
                                      : "the mesh intersects itself; growth needs a surface without self-intersections");
  }
  const double diag = all.diagonal();
  if (!(diag > 0)) throw Error("the surfaces have no extent");
  const double L = o.edge_length > 0 ? o.edge_length : edge_sum / double(std::max<size_t>(edge_count, 1));
  if (L < diag * 1e-5) throw Error("the edge length is too small for the model's size");
  d.edge_length = L;
  const double pad = o.padding * diag;
  double side_max = 0;
  for (int k = 0; k < 3; ++k) {
    d.box_min[k] = all.min[k] - pad;
    d.box_max[k] = all.max[k] + pad;
    side_max = std::max(side_max, d.box_max[k] - d.box_min[k]);
  }
  const double h = std::max(o.box_edge_factor * L, side_max / 48.0);
  int n[3];
  for (int k = 0; k < 3; ++k) n[k] = std::max(1, int(std::ceil((d.box_max[k] - d.box_min[k]) / h)));
  // Lattice points on the box surface, then two triangles per cell of each face.
  std::map<std::array<int, 3>, uint32_t> lattice;
  auto point = [&](int i, int j, int k) {
    std::array<int, 3> key{i, j, k};
    auto it = lattice.find(key);
    if (it != lattice.end()) return it->second;
    uint32_t id = uint32_t(pts.size() / 3);
    const int ijk[3] = {i, j, k};
    for (int a = 0; a < 3; ++a) {
      double t = double(ijk[a]) / n[a];
      pts.push_back(ijk[a] == n[a] ? d.box_max[a] : d.box_min[a] + t * (d.box_max[a] - d.box_min[a]));
    }
    lattice.emplace(key, id);
    return id;
  };
  std::vector<uint32_t> box_tris;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side)
      for (int a = 0; a < n[u]; ++a)
        for (int b = 0; b < n[v]; ++b) {
          uint32_t q[4];
          const int da[4] = {0, 1, 1, 0}, db[4] = {0, 0, 1, 1};
          for (int c = 0; c < 4; ++c) {
            int ijk[3];
            ijk[axis] = side ? n[axis] : 0;
            ijk[u] = a + da[c];
            ijk[v] = b + db[c];
            q[c] = point(ijk[0], ijk[1], ijk[2]);
          }
          box_tris.insert(box_tris.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
        }
  }
  const double box_volume = (d.box_max[0] - d.box_min[0]) * (d.box_max[1] - d.box_min[1]) * (d.box_max[2] - d.box_min[2]);
  // Far-field tets no larger than a regular tet with the box's spacing (or volume_factor x L if larger).
  const double max_vol = std::pow(std::max(o.volume_factor * L, h), 3) / (6.0 * std::sqrt(2.0));
  if (o.volume_factor > 0 && box_volume / max_vol > double(o.max_tets))
    throw Error("the domain would need about " + std::to_string(size_t(box_volume / max_vol)) + " tets, above the limit of " +
                std::to_string(o.max_tets) + "; use a longer edge length or less padding");

  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = int(pts.size() / 3);
  in.pointlist = new REAL[pts.size()];
  std::copy(pts.begin(), pts.end(), in.pointlist);
  const size_t nsurf = tris.size() / 3, nbox = box_tris.size() / 3;
  set_triangle_facets(in, nsurf + nbox, [&](size_t f) { return f < nsurf ? &tris[3 * f] : &box_tris[3 * (f - nsurf)]; });
  std::ostringstream sw;
  sw << "pzQY";
  if (o.quality > 0) sw << "q" << o.quality;
  if (o.volume_factor > 0) sw << "a" << max_vol;
  run_tetgen(sw.str(), in, out, o.max_tets);

  TetMesh& r = d.tets;
  r.points.assign(out.pointlist, out.pointlist + 3 * size_t(out.numberofpoints));
  const size_t nt = size_t(out.numberoftetrahedra);
  r.tets.resize(4 * nt);
  const int corners = out.numberofcorners;
  auto P = [&](uint32_t i) { return Epick::Point_3(r.points[3 * i], r.points[3 * i + 1], r.points[3 * i + 2]); };
  for (size_t t = 0; t < nt; ++t) {
    uint32_t* q = &r.tets[4 * t];
    for (int i = 0; i < 4; ++i) q[i] = uint32_t(out.tetrahedronlist[t * corners + i]);
    CGAL::Orientation ori = CGAL::orientation(P(q[0]), P(q[1]), P(q[2]), P(q[3]));
    if (ori == CGAL::COPLANAR) throw Error("TetGen produced a flat tetrahedron");
    if (ori == CGAL::NEGATIVE) std::swap(q[2], q[3]);
  }
  // Faces: constrained (input) faces and tet adjacency.
  static const int F[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::unordered_map<FaceKey, uint32_t, FaceKeyHash> constrained;  // key -> surface triangle index
  constrained.reserve(nsurf * 2);
  for (size_t f = 0; f < nsurf; ++f) constrained.emplace(sorted_key(tris[3 * f], tris[3 * f + 1], tris[3 * f + 2]), uint32_t(f));
  std::unordered_map<FaceKey, uint64_t, FaceKeyHash> open;  // key -> 4 * tet + face, first seen
  open.reserve(nt * 2);
  std::vector<int64_t> nb(4 * nt, -1);
  for (size_t t = 0; t < nt; ++t)
    for (int f = 0; f < 4; ++f) {
      const uint32_t* q = &r.tets[4 * t];
      FaceKey key = sorted_key(q[F[f][0]], q[F[f][1]], q[F[f][2]]);
      auto [it, inserted] = open.emplace(key, 4 * uint64_t(t) + uint64_t(f));
      if (!inserted) {
        nb[4 * t + size_t(f)] = int64_t(it->second / 4);
        nb[it->second] = int64_t(t);
        open.erase(it);
      }
    }
  // Flood fill: regions bounded by constrained faces.
  const uint8_t unset = 255;
  std::vector<uint8_t> lab(nt, unset);
  std::vector<uint8_t> pending(nt, unset);
  std::vector<uint32_t> seeds, queue;
  for (size_t t = 0; t < nt && seeds.empty(); ++t)
    for (int f = 0; f < 4; ++f)
      if (nb[4 * t + size_t(f)] < 0) {
        seeds.push_back(uint32_t(t));
        pending[t] = 0;
        break;
      }
  if (seeds.empty()) throw Error("the domain has no boundary (internal error)");
  while (!seeds.empty()) {
    uint32_t s = seeds.back();
    seeds.pop_back();
    if (lab[s] != unset) continue;
    const uint8_t L0 = pending[s];
    lab[s] = L0;
    queue.assign(1, s);
    while (!queue.empty()) {
      uint32_t t = queue.back();
      queue.pop_back();
      const uint32_t* q = &r.tets[4 * size_t(t)];
      for (int f = 0; f < 4; ++f) {
        int64_t m = nb[4 * size_t(t) + size_t(f)];
        if (m < 0) continue;
        auto c = constrained.find(sorted_key(q[F[f][0]], q[F[f][1]], q[F[f][2]]));
        if (c == constrained.end()) {
          if (lab[size_t(m)] == unset) {
            lab[size_t(m)] = L0;
            queue.push_back(uint32_t(m));
          } else if (lab[size_t(m)] != L0) {
            throw Error("the surfaces do not separate the domain into regions (labels leak); check for gaps");
          }
          continue;
        }
        if (lab[size_t(m)] != unset) continue;
        // Which side of the outward input triangle is the neighbour on?
        const uint32_t* tri = &tris[3 * size_t(c->second)];
        const uint32_t* mq = &r.tets[4 * size_t(m)];
        uint32_t apex = mq[0] + mq[1] + mq[2] + mq[3] - tri[0] - tri[1] - tri[2];
        CGAL::Orientation side = CGAL::orientation(P(tri[0]), P(tri[1]), P(tri[2]), P(apex));
        uint8_t want = side == CGAL::NEGATIVE ? tri_label[c->second] : uint8_t(0);
        if (pending[size_t(m)] != unset && pending[size_t(m)] != want)
          throw Error("the surfaces' insides overlap (nested or inverted surfaces are not supported)");
        pending[size_t(m)] = want;
        seeds.push_back(uint32_t(m));
      }
    }
  }
  for (size_t t = 0; t < nt; ++t)
    if (lab[t] == unset) throw Error("part of the domain is not reachable (internal error)");
  d.labels = std::move(lab);
  // Boundary faces of the domain (the box), outward.
  for (size_t t = 0; t < nt; ++t)
    for (int f = 0; f < 4; ++f)
      if (nb[4 * t + size_t(f)] < 0) {
        const uint32_t* q = &r.tets[4 * t];
        r.boundary_faces.insert(r.boundary_faces.end(), {q[F[f][0]], q[F[f][1]], q[F[f][2]]});
      }
  return d;
}

}  // namespace formwerk
