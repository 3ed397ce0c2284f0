// Samples for cambial growth (thesis chapter 6): a trunk with a branch fork (Fig. 6.1), a sign post
// and a fence to grow against (Fig. 6.1, 6.14), and an animal-like closed mesh to "woodify"
// (Fig. 6.15). The closed parts are united exactly with CGAL's corefinement.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/vec.h"

namespace formwerk {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

// A closed tube with `rings` rings along its axis (well-shaped side triangles) and closed caps made of
// concentric rings (rounded by `dome` x radius).
Mesh ring_tube(std::array<float, 3> a, std::array<float, 3> c, float ra, float rb, int segments, int rings, float dome) {
  std::array<float, 3> w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const float len = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  for (float& x : w) x /= len;
  std::array<float, 3> h = std::fabs(w[1]) < 0.9f ? std::array<float, 3>{0, 1, 0} : std::array<float, 3>{1, 0, 0};
  std::array<float, 3> u{h[1] * w[2] - h[2] * w[1], h[2] * w[0] - h[0] * w[2], h[0] * w[1] - h[1] * w[0]};
  const float ul = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (float& x : u) x /= ul;
  std::array<float, 3> v{w[1] * u[2] - w[2] * u[1], w[2] * u[0] - w[0] * u[2], w[0] * u[1] - w[1] * u[0]};
  Mesh m;
  auto vertex = [&](float t, float r, float ph, float axial) {
    for (int k = 0; k < 3; ++k)
      m.positions.push_back(a[size_t(k)] + w[size_t(k)] * (t * len + axial) + r * (std::cos(ph) * u[size_t(k)] + std::sin(ph) * v[size_t(k)]));
    return uint32_t(m.vertex_count() - 1);
  };
  // Profile: bottom dome rings, side rings, top dome rings.
  std::vector<std::pair<float, float>> profile;  // (axial offset from a along w, radius)
  const int cap_rings = 4;
  for (int i = cap_rings; i >= 1; --i) {
    const float ang = 0.5f * kPif * float(i) / float(cap_rings + 1);
    profile.push_back({-dome * ra * std::sin(ang), ra * std::cos(ang)});
  }
  for (int i = 0; i <= rings; ++i) {
    const float t = float(i) / float(rings);
    profile.push_back({t * len, ra + (rb - ra) * t});
  }
  for (int i = 1; i <= cap_rings; ++i) {
    const float ang = 0.5f * kPif * float(i) / float(cap_rings + 1);
    profile.push_back({len + dome * rb * std::sin(ang), rb * std::cos(ang)});
  }
  std::vector<std::vector<uint32_t>> ring_ids;
  for (size_t i = 0; i < profile.size(); ++i) {
    std::vector<uint32_t> ids;
    for (int s = 0; s < segments; ++s)
      ids.push_back(vertex(0, profile[i].second, 2 * kPif * (float(s) + 0.5f * float(i % 2)) / float(segments), profile[i].first));
    ring_ids.push_back(ids);
  }
  const uint32_t bottom = vertex(0, 0, 0, -dome * ra), top = vertex(0, 0, 0, len + dome * rb);
  for (size_t i = 0; i + 1 < ring_ids.size(); ++i)
    for (int s = 0; s < segments; ++s) {
      const int s1 = (s + 1) % segments;
      const uint32_t p0 = ring_ids[i][size_t(s)], p1 = ring_ids[i][size_t(s1)], q0 = ring_ids[i + 1][size_t(s)], q1 = ring_ids[i + 1][size_t(s1)];
      if (i % 2 == 0) m.triangles.insert(m.triangles.end(), {p0, p1, q0, p1, q1, q0});
      else m.triangles.insert(m.triangles.end(), {p0, p1, q1, p0, q1, q0});
    }
  for (int s = 0; s < segments; ++s) {
    const int s1 = (s + 1) % segments;
    m.triangles.insert(m.triangles.end(), {bottom, ring_ids.front()[size_t(s1)], ring_ids.front()[size_t(s)]});
    m.triangles.insert(m.triangles.end(), {top, ring_ids.back()[size_t(s)], ring_ids.back()[size_t(s1)]});
  }
  return m;
}

SM to_sm(const Mesh& m) {
  SM sm;
  std::vector<SM::Vertex_index> vs;
  for (size_t i = 0; i < m.vertex_count(); ++i) vs.push_back(sm.add_vertex(K::Point_3(m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2])));
  for (size_t t = 0; t < m.triangle_count(); ++t) sm.add_face(vs[m.triangles[3 * t]], vs[m.triangles[3 * t + 1]], vs[m.triangles[3 * t + 2]]);
  return sm;
}

// The union of closed meshes, with planar UVs (u = x, v = y, scaled by `uv_scale`) that have no seam.
Mesh united(const std::vector<Mesh>& parts, float uv_scale, const std::string& name) {
  SM acc = to_sm(parts.at(0));
  for (size_t i = 1; i < parts.size(); ++i) {
    SM next = to_sm(parts[i]);
    SM out;
    if (!PMP::corefine_and_compute_union(acc, next, out)) throw Error("sample: the union of its parts failed (internal error)");
    acc = std::move(out);
  }
  Mesh m;
  std::vector<uint32_t> index(acc.number_of_vertices() + acc.number_of_removed_vertices(), 0);
  for (SM::Vertex_index v : acc.vertices()) {
    index[v] = uint32_t(m.vertex_count());
    const K::Point_3& p = acc.point(v);
    m.positions.insert(m.positions.end(), {float(p.x()), float(p.y()), float(p.z())});
    m.uvs.insert(m.uvs.end(), {float(p.x()) * uv_scale, 1.f - float(p.y()) * uv_scale});
  }
  for (SM::Face_index f : acc.faces())
    for (SM::Vertex_index v : acc.vertices_around_face(acc.halfedge(f))) m.triangles.push_back(index[v]);
  m.normals = compute_vertex_normals(m);
  m.element_names = {name};
  m.element_ids.assign(m.triangle_count(), 0);
  Material mat{"bark"};
  mat.base_color = {0.55f, 0.42f, 0.3f, 1.f};
  m.materials = {mat};
  m.material_ids.assign(m.triangle_count(), 0);
  return m;
}
}  // namespace

Mesh make_growth_sample(const std::string& name) {
  if (name == "trunk") {
    // A trunk 3 units tall with a branch forking off at 1.6 (Fig. 6.1's input is a plain cylinder).
    Mesh trunk = ring_tube({0, 0, 0}, {0, 3.0f, 0}, 0.32f, 0.24f, 32, 24, 0.6f);
    Mesh branch = ring_tube({0, 1.6f, 0}, {0.9f, 2.9f, 0.1f}, 0.17f, 0.12f, 24, 14, 0.8f);
    return united({trunk, branch}, 0.5f, "trunk");
  }
  if (name == "critter") {
    // An animal-like closed mesh: body, head, snout, four legs and a tail as one surface.
    std::vector<Mesh> parts;
    parts.push_back(ring_tube({-0.9f, 1.0f, 0}, {0.9f, 1.05f, 0}, 0.45f, 0.42f, 28, 14, 0.9f));  // body
    parts.push_back(ring_tube({0.85f, 1.2f, 0}, {1.35f, 1.55f, 0}, 0.3f, 0.26f, 24, 6, 0.9f));    // neck and head
    parts.push_back(ring_tube({1.35f, 1.5f, 0}, {1.75f, 1.4f, 0}, 0.16f, 0.12f, 16, 4, 0.9f));    // snout
    for (float x : {-0.6f, 0.6f})
      for (float z : {-0.25f, 0.25f}) parts.push_back(ring_tube({x, 0.9f, z}, {x * 1.05f, 0.1f, z * 1.1f}, 0.14f, 0.11f, 16, 8, 0.8f));
    parts.push_back(ring_tube({-1.2f, 1.1f, 0}, {-1.75f, 1.5f, 0}, 0.09f, 0.05f, 12, 6, 0.8f));  // tail
    return united(parts, 0.4f, "critter");
  }
  if (name == "sign" || name == "fence") {
    // Closed, separate pieces, each its own named element.
    Mesh m;
    auto piece = [&](Mesh part, const std::string& element) {
      part.element_names = {element};
      part.element_ids.assign(part.triangle_count(), 0);
      part.materials.clear();
      part.material_ids.clear();
      append(m, part);
    };
    Material mat{name == "sign" ? "sign" : "fence"};
    mat.base_color = name == "sign" ? std::array<float, 4>{0.75f, 0.16f, 0.12f, 1.f} : std::array<float, 4>{0.6f, 0.58f, 0.55f, 1.f};
    if (name == "sign") {
      // A sign plate on a post beside the trunk sample, opposite its branch (Fig. 6.1).
      piece(make_box({-0.55f, 0.0f, -0.05f}, {-0.45f, 2.2f, 0.05f}), "post");
      piece(make_box({-0.43f, 1.2f, -0.5f}, {-0.37f, 1.9f, 0.5f}), "plate");
    } else {
      // A fence of four posts and two rails touching the trunk sample's side (Fig. 6.14); the rails
      // stand in front of the posts without touching them, so each piece stays a separate solid.
      int k = 0;
      for (float x : {-0.75f, -0.25f, 0.25f, 0.75f}) piece(make_box({x - 0.05f, 0.0f, 0.4f}, {x + 0.05f, 1.4f, 0.5f}), "post_" + std::to_string(++k));
      piece(make_box({-1.0f, 0.5f, 0.52f}, {1.0f, 0.62f, 0.58f}), "rail_1");
      piece(make_box({-1.0f, 1.05f, 0.52f}, {1.0f, 1.17f, 0.58f}), "rail_2");
    }
    m.materials = {mat};
    m.material_ids.assign(m.triangle_count(), 0);
    return m;
  }
  throw Error("unknown growth sample '" + name + "'");
}

}  // namespace formwerk
