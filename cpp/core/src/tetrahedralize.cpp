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
#include <map>
#include <sstream>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"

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
    default: return "TetGen failed with internal error " + std::to_string(code);
  }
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
  if (v.non_manifold_edges > 0 || v.non_manifold_vertices > 0)
    throw Error("the mesh is not manifold (" + std::to_string(v.non_manifold_edges) + " non-manifold edges, " +
                std::to_string(v.non_manifold_vertices) + " non-manifold vertices); tetrahedralisation needs a watertight surface");
  if (!v.closed)
    throw Error("the mesh is not closed (" + std::to_string(v.boundary_edges) + " boundary edges in " +
                std::to_string(v.boundary_loops) + (v.boundary_loops == 1 ? " hole" : " holes") +
                "); tetrahedralisation needs a watertight surface");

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
  in.numberoffacets = int(mesh.triangle_count());
  in.facetlist = new tetgenio::facet[in.numberoffacets];
  for (int f = 0; f < in.numberoffacets; ++f) {
    tetgenio::facet& fa = in.facetlist[f];
    tetgenio::init(&fa);
    fa.numberofpolygons = 1;
    fa.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&fa.polygonlist[0]);
    fa.polygonlist[0].numberofvertices = 3;
    fa.polygonlist[0].vertexlist = new int[3];
    for (int i = 0; i < 3; ++i) fa.polygonlist[0].vertexlist[i] = int(mesh.triangles[3 * size_t(f) + i]);
  }
  std::ostringstream sw;
  sw << "pzQ";
  if (o.quality > 0) sw << "q" << o.quality;
  if (o.max_volume > 0) sw << "a" << o.max_volume;
  std::string switches = sw.str();
  try {
    ::tetrahedralize(const_cast<char*>(switches.c_str()), &in, &out);
  } catch (int code) {
    throw Error(tetgen_message(code));
  }
  if (out.numberoftetrahedra <= 0) throw Error("TetGen produced no tetrahedra");
  if (size_t(out.numberoftetrahedra) > o.max_tets) throw Error("TetGen produced more tets than the limit");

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
  const double rad2deg = 180.0 / 3.14159265358979323846;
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
