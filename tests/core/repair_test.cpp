#include <algorithm>
#include <array>
#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/tree_generator.h"
#include "test_util.h"

using namespace formwerk;
using namespace formwerk::test;

TEST(Repair, SquareIsOpenWithOneBoundaryLoop) {
  ValidationReport r = validate(unit_square());
  EXPECT_FALSE(r.closed);
  EXPECT_TRUE(r.manifold);
  EXPECT_EQ(r.boundary_edges, 4u);
  EXPECT_EQ(r.boundary_loops, 1u);
}

TEST(Repair, TetrahedronIsClosedAndOriented) {
  ValidationReport r = validate(tetrahedron());
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.oriented);
  EXPECT_EQ(r.boundary_edges, 0u);
}

TEST(Repair, FlippedTriangleIsReportedAsInconsistent) {
  Mesh t = tetrahedron();
  std::swap(t.triangles[1], t.triangles[2]);
  ValidationReport r = validate(t);
  EXPECT_TRUE(r.closed);
  EXPECT_FALSE(r.oriented);
  EXPECT_EQ(r.inconsistent_edges, 3u);
}

TEST(Repair, WeldsSplitCornersAndClosesTheSurface) {
  // A tetrahedron as a triangle soup: 12 vertices, topologically closed only after welding.
  Mesh t = tetrahedron(), soup;
  for (uint32_t v : t.triangles) {
    soup.positions.insert(soup.positions.end(), &t.positions[3 * v], &t.positions[3 * v] + 3);
    soup.triangles.push_back(uint32_t(soup.triangles.size()));
  }
  EXPECT_TRUE(validate(soup).closed);  // validation welds identical positions itself
  RepairReport r = repair(soup);
  EXPECT_EQ(r.welded_vertices, 8u);
  EXPECT_EQ(soup.vertex_count(), 4u);
  EXPECT_TRUE(r.after.closed);
}

TEST(Repair, ToleranceWeldMergesNearbyVertices) {
  Mesh m = unit_square();
  // A second square sharing an edge, with its shared corners displaced by 1e-5.
  m.positions.insert(m.positions.end(), {1.00001f, 0, 0, 2, 0, 0, 2, 1, 0, 1.00001f, 1, 0});
  m.triangles.insert(m.triangles.end(), {4, 5, 6, 4, 6, 7});
  EXPECT_EQ(validate(m).boundary_edges, 8u);
  RepairOptions o;
  o.weld_tolerance = 1e-4;
  RepairReport r = repair(m, o);
  EXPECT_EQ(r.welded_vertices, 2u);
  EXPECT_EQ(r.after.boundary_edges, 6u);
  RepairOptions bad;
  bad.weld_tolerance = -1;
  EXPECT_THROW(repair(m, bad), Error);
}

TEST(Repair, DropsDegenerateAndDuplicateTriangles) {
  Mesh m = tetrahedron();
  m.triangles.insert(m.triangles.end(), {0, 0, 1});  // repeated index
  m.positions.insert(m.positions.end(), {2, 0, 0});  // vertex 4 collinear with 0 and 1
  m.triangles.insert(m.triangles.end(), {0, 1, 4});  // zero area
  m.triangles.insert(m.triangles.end(), {2, 1, 0});  // duplicate of (0 2 1), other orientation
  EXPECT_EQ(validate(m).degenerate_triangles, 2u);
  RepairReport r = repair(m);
  EXPECT_EQ(r.dropped_degenerate, 2u);
  EXPECT_EQ(r.dropped_duplicates, 1u);
  EXPECT_EQ(r.dropped_unused_vertices, 1u);
  EXPECT_EQ(m.triangle_count(), 4u);
  EXPECT_TRUE(IsClosedManifold(m));
  EXPECT_TRUE(HasNoDegenerateTriangles(m));
}

TEST(Repair, ReportsNonManifoldEdgesAndVertices) {
  // Three triangles on one edge (0,1): a "book" with three pages.
  Mesh book;
  book.positions = {0, 0, 0, 0, 0, 1, 1, 0, 0, -1, 0, 0, 0, 1, 0};
  book.triangles = {0, 1, 2, 1, 0, 3, 0, 1, 4};
  ValidationReport r = validate(book);
  EXPECT_EQ(r.non_manifold_edges, 1u);
  EXPECT_FALSE(r.manifold);
  EXPECT_FALSE(r.closed);
  // Two tetrahedra touching at one vertex: every edge is manifold, the vertex is not.
  Mesh bow = tetrahedron();
  Mesh other = tetrahedron();
  for (size_t i = 0; i < other.positions.size(); ++i) other.positions[i] = -other.positions[i];
  for (size_t t = 0; t < 4; ++t) std::swap(other.triangles[3 * t + 1], other.triangles[3 * t + 2]);
  append(bow, other);
  ValidationReport rb = validate(bow);
  EXPECT_EQ(rb.non_manifold_edges, 0u);
  EXPECT_EQ(rb.non_manifold_vertices, 1u);
  EXPECT_TRUE(rb.closed);
  EXPECT_FALSE(rb.manifold);
}

TEST(Repair, RepairKeepsUvSeamsByDefault) {
  Mesh box = make_box({0, 0, 0}, {1, 1, 1});  // 24 vertices: each corner split by its 3 faces
  Mesh copy = box;
  repair(copy);
  EXPECT_EQ(copy.vertex_count(), 24u);
  RepairOptions o;
  o.keep_attribute_seams = false;
  repair(copy, o);
  EXPECT_EQ(copy.vertex_count(), 8u);
  EXPECT_TRUE(IsClosedManifold(copy));
}

TEST(Repair, ConnectedComponentsBecomeElements) {
  Mesh m = tetrahedron();
  Mesh far = make_box({5, 5, 5}, {6, 6, 6});  // split-corner box: still one component
  append(m, far);
  m.element_ids.clear();
  m.element_names.clear();
  EXPECT_EQ(segment_connected_components(m), 2u);
  EXPECT_EQ(m.element_names[1], "component_1");
  EXPECT_EQ(m.element_ids.front(), 0u);
  EXPECT_EQ(m.element_ids.back(), 1u);
  // Every leaf quad of a generated tree is its own component; so is every (capped) branch tube.
  TreeOptions o;
  o.leaf_count = 250;
  o.branching_depth = 2;
  Mesh tree = generate_tree(o);
  EXPECT_GE(segment_connected_components(tree), 250u + 1u);
}

TEST(Repair, ConnectedComponentsOfATriangleSubset) {
  Mesh m = tetrahedron();
  append(m, make_box({5, 5, 5}, {6, 6, 6}));
  // Triangles 0-3 are the tetrahedron, 4-15 the box; a mixed, shuffled subset. Only the subset
  // connects: two box triangles on different faces would be separate components.
  auto parts = connected_components(m, {14, 2, 15, 0});  // 14 and 15: one face of the box
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0], (std::vector<uint32_t>{14, 15}));
  EXPECT_EQ(parts[1], (std::vector<uint32_t>{2, 0}));
  Bounds b = bounds(m, parts[1]);
  EXPECT_DOUBLE_EQ(b.max[0], 1.0);
  EXPECT_TRUE(bounds(m, {}).empty);
  EXPECT_THROW(connected_components(m, {99}), Error);
  // Distinct vertices of the subset: the box's split corners merge only through the weld map.
  EXPECT_EQ(triangle_vertices(m, {0, 1}), (std::vector<uint32_t>{0, 1, 2, 3}));
  const std::vector<uint32_t> weld = exact_weld_map(m);
  EXPECT_EQ(triangle_vertices(m, {4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15}).size(), 24u);
  EXPECT_EQ(triangle_vertices(m, {4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15}, &weld).size(), 8u);
  EXPECT_THROW(triangle_vertices(m, {16}), Error);
}

TEST(Repair, ElementOrComponentGroupsFollowTheFileThenTheConnectivity) {
  // Four boxes, each appended as its own element (two named "left", two "right").
  Mesh m;
  for (int i = 0; i < 4; ++i) {
    Mesh b = make_box({float(2 * i), 0, 0}, {float(2 * i + 1), 1, 1});
    b.element_ids.assign(b.triangle_count(), 0);
    b.element_names = {i < 2 ? "left" : "right"};
    append(m, b);
  }
  const TriangleGroups e = element_or_component_groups(m);
  ASSERT_EQ(e.triangles.size(), 4u);  // append keeps each box's own element
  TriangleGroups by_name;
  {
    Mesh named = m;
    for (size_t t = 0; t < named.triangle_count(); ++t) named.element_ids[t] = t < 24 ? 0 : 1;
    named.element_names = {"left", "right"};
    by_name = element_or_component_groups(named);
    ASSERT_EQ(by_name.triangles.size(), 2u);
    EXPECT_EQ(by_name.names, (std::vector<std::string>{"left", "right"}));
    EXPECT_EQ(by_name.triangles[0].size(), 24u);
    const TriangleGroups parts = element_or_component_groups(named, true);
    ASSERT_EQ(parts.triangles.size(), 4u);
    EXPECT_EQ(parts.names[3], "component_3");
  }
  Mesh flat;
  flat.positions = {0, 0, 0, 1, 0, 0, 2, 0, 0};
  flat.triangles = {0, 1, 2};
  EXPECT_TRUE(element_or_component_groups(flat).triangles.empty());
}

namespace {
double enclosed_volume(const Mesh& m) {
  double v = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const auto a = m.vertex(m.triangles[3 * t]), b = m.vertex(m.triangles[3 * t + 1]), c = m.vertex(m.triangles[3 * t + 2]);
    v += (double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) - double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
          double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) / 6;
  }
  return v;
}
}  // namespace

// A long thin post (a 12-triangle box): remeshed isotropically it keeps its shape, corners and sharp
// edges, and its triangles are well shaped (no needles).
TEST(Remesh, IsotropicRemeshingKeepsABoxAndItsCornersWithWellShapedTriangles) {
  const Mesh post = make_box({-0.05f, 0.f, -0.05f}, {0.05f, 2.2f, 0.05f});
  RemeshOptions o;
  o.edge_length = 0.09;
  const Mesh r = isotropic_remeshed(post, o);
  const ValidationReport v = validate(r);
  EXPECT_TRUE(v.closed);
  EXPECT_TRUE(v.manifold);
  EXPECT_TRUE(v.oriented);
  EXPECT_FALSE(self_intersects(r));
  EXPECT_NEAR(enclosed_volume(r), 0.1 * 2.2 * 0.1, 1e-5);
  EXPECT_GT(r.triangle_count(), 200u);
  double longest = 0, min_angle = 180;
  for (size_t t = 0; t < r.triangle_count(); ++t) {
    std::array<std::array<double, 3>, 3> p;
    for (int i = 0; i < 3; ++i) {
      const auto q = r.vertex(r.triangles[3 * t + size_t(i)]);
      p[size_t(i)] = {q[0], q[1], q[2]};
    }
    for (int i = 0; i < 3; ++i) {
      const auto& a = p[size_t(i)];
      const auto& b = p[size_t((i + 1) % 3)];
      const auto& c = p[size_t((i + 2) % 3)];
      double ab[3], ac[3], lab = 0, lac = 0, d = 0;
      for (int k = 0; k < 3; ++k) {
        ab[k] = b[size_t(k)] - a[size_t(k)];
        ac[k] = c[size_t(k)] - a[size_t(k)];
        lab += ab[k] * ab[k];
        lac += ac[k] * ac[k];
        d += ab[k] * ac[k];
      }
      longest = std::max(longest, std::sqrt(lab));
      min_angle = std::min(min_angle, std::acos(d / std::sqrt(lab * lac)) * 180 / 3.14159265358979);
    }
    // Every vertex on the box's surface.
    for (const auto& q : p) {
      const double dx = std::min(std::fabs(q[0] + 0.05), std::fabs(q[0] - 0.05));
      const double dy = std::min(std::fabs(q[1]), std::fabs(q[1] - 2.2));
      const double dz = std::min(std::fabs(q[2] + 0.05), std::fabs(q[2] - 0.05));
      EXPECT_LT(std::min({dx, dy, dz}), 1e-6);
    }
  }
  EXPECT_LT(longest, 4.0 / 3.0 * 0.09 * 1.4);
  EXPECT_GT(min_angle, 5.0);
  // The eight corners are still vertices.
  for (float x : {-0.05f, 0.05f})
    for (float y : {0.f, 2.2f})
      for (float z : {-0.05f, 0.05f}) {
        bool found = false;
        for (size_t i = 0; i < r.vertex_count(); ++i) {
          const auto q = r.vertex(uint32_t(i));
          found |= std::fabs(q[0] - x) < 1e-6f && std::fabs(q[1] - y) < 1e-6f && std::fabs(q[2] - z) < 1e-6f;
        }
        EXPECT_TRUE(found) << x << " " << y << " " << z;
      }
  // The triangle cap raises the edge length.
  o.max_triangles = 100;
  EXPECT_LT(isotropic_remeshed(post, o).triangle_count(), 300u);
  // Bad input.
  o.max_triangles = 200000;
  EXPECT_THROW(isotropic_remeshed(unit_square(), o), Error);
  o.edge_length = 0;
  EXPECT_THROW(isotropic_remeshed(post, o), Error);
  o.edge_length = std::nan("");
  EXPECT_THROW(isotropic_remeshed(post, o), Error);
}

namespace {
// A closed cylinder along y (radius r, height h) of `sides` x `rings` quads with flat caps, with
// UVs (u around, v along) and radial normals; the caps use material 1, the side material 0.
Mesh closed_cylinder(int sides, int rings, float r, float h) {
  Mesh m;
  m.materials = {Material{"side"}, Material{"cap"}};
  auto add = [&](float x, float y, float z, float u, float v, float nx, float ny, float nz) {
    m.positions.insert(m.positions.end(), {x, y, z});
    m.uvs.insert(m.uvs.end(), {u, v});
    m.normals.insert(m.normals.end(), {nx, ny, nz});
    return uint32_t(m.vertex_count() - 1);
  };
  auto tri = [&](uint32_t a, uint32_t b, uint32_t c, uint32_t mat) {
    m.triangles.insert(m.triangles.end(), {a, b, c});
    m.material_ids.push_back(mat);
  };
  for (int i = 0; i <= rings; ++i)
    for (int k = 0; k < sides; ++k) {
      const float a = float(2 * M_PI * k / sides);
      add(r * std::cos(a), h * float(i) / float(rings), r * std::sin(a), float(k) / float(sides), float(i) / float(rings),
          std::cos(a), 0, std::sin(a));
    }
  auto idx = [&](int i, int k) { return uint32_t(i * sides + (k + sides) % sides); };
  for (int i = 0; i < rings; ++i)
    for (int k = 0; k < sides; ++k) {
      tri(idx(i, k), idx(i + 1, k), idx(i + 1, k + 1), 0);
      tri(idx(i, k), idx(i + 1, k + 1), idx(i, k + 1), 0);
    }
  const uint32_t bottom = add(0, 0, 0, 0.5f, 0.5f, 0, -1, 0), top = add(0, h, 0, 0.5f, 0.5f, 0, 1, 0);
  for (int k = 0; k < sides; ++k) {
    tri(bottom, idx(0, k), idx(0, k + 1), 1);
    tri(top, idx(rings, k + 1), idx(rings, k), 1);
  }
  return m;
}
}  // namespace

// Error-bounded edge collapse: a straight cylinder loses its rings along the length (they are
// coplanar) but keeps its cross-section at a small bound, every vertex stays within the bound of the
// original surface, attributes and materials carry over, and a larger bound simplifies further.
TEST(Decimate, CylinderLosesRedundantRingsWithinTheErrorBound) {
  const float r = 0.1f, h = 2.f;
  const int sides = 16, rings = 40;
  const Mesh cyl = closed_cylinder(sides, rings, r, h);
  const Mesh fine = decimated(cyl, {1e-4});
  // The side's quads along the length are coplanar per column: they merge into long strips.
  EXPECT_LT(fine.triangle_count(), cyl.triangle_count() / 4);
  EXPECT_TRUE(IsClosedManifold(fine));
  EXPECT_TRUE(HasNoDegenerateTriangles(fine));
  EXPECT_FALSE(self_intersects(fine));
  EXPECT_NEAR(enclosed_volume(fine), enclosed_volume(cyl), 1e-3 * enclosed_volume(cyl));
  // The cross-section is kept: every side vertex of the original direction count survives.
  int on_rim = 0;
  for (size_t v = 0; v < fine.vertex_count(); ++v) {
    const auto p = fine.vertex(v);
    const double radial = std::hypot(p[0], p[2]);
    // Within the bound of the original surface: the side (a 16-gon prism) or a cap.
    const double side_gap = r * std::cos(M_PI / sides);
    const bool on_cap = std::fabs(p[1]) < 1e-4 || std::fabs(p[1] - h) < 1e-4;
    EXPECT_TRUE(on_cap || (radial > side_gap - 1e-4 && radial < r + 1e-4)) << v;
    if (radial > r - 1e-4) ++on_rim;
  }
  EXPECT_GE(on_rim, 2 * sides);
  // Attributes: every vertex keeps the UV and normal of an original vertex; both materials remain.
  ASSERT_EQ(fine.uvs.size(), 2 * fine.vertex_count());
  ASSERT_EQ(fine.normals.size(), 3 * fine.vertex_count());
  ASSERT_EQ(fine.material_ids.size(), fine.triangle_count());
  for (size_t v = 0; v < fine.vertex_count(); ++v) {
    bool found = false;
    for (size_t w = 0; w < cyl.vertex_count() && !found; ++w)
      found = fine.uvs[2 * v] == cyl.uvs[2 * w] && fine.uvs[2 * v + 1] == cyl.uvs[2 * w + 1] &&
              fine.normals[3 * v] == cyl.normals[3 * w] && fine.normals[3 * v + 2] == cyl.normals[3 * w + 2];
    EXPECT_TRUE(found) << v;
  }
  EXPECT_NE(std::count(fine.material_ids.begin(), fine.material_ids.end(), 1u), 0);
  EXPECT_NE(std::count(fine.material_ids.begin(), fine.material_ids.end(), 0u), 0);
  EXPECT_EQ(fine.materials.size(), 2u);
  // Edges between materials are kept; with one material, a bound of a tenth of the radius also
  // thins the cross-section (and the rim), still within the bound.
  Mesh one = cyl;
  one.material_ids.clear();
  one.materials.resize(1);
  EXPECT_EQ(decimated(one, {1e-4}).triangle_count(), fine.triangle_count());
  const Mesh coarse = decimated(one, {0.01});
  EXPECT_TRUE(IsClosedManifold(coarse));
  EXPECT_LT(coarse.triangle_count(), fine.triangle_count());
  for (size_t v = 0; v < coarse.vertex_count(); ++v) {
    const auto p = coarse.vertex(v);
    EXPECT_LT(std::hypot(p[0], p[2]), r + 0.01 + 1e-4) << v;
    EXPECT_GT(p[1], -0.01 - 1e-4);
    EXPECT_LT(p[1], h + 0.01 + 1e-4);
  }
}

TEST(Decimate, OpenNonManifoldAndBadInput) {
  // A flat 10 x 10 grid collapses to a few triangles and keeps its outline.
  Mesh grid;
  for (int j = 0; j <= 10; ++j)
    for (int i = 0; i <= 10; ++i) grid.positions.insert(grid.positions.end(), {float(i) / 10, float(j) / 10, 0});
  for (uint32_t j = 0; j < 10; ++j)
    for (uint32_t i = 0; i < 10; ++i) {
      const uint32_t a = j * 11 + i;
      grid.triangles.insert(grid.triangles.end(), {a, a + 1, a + 12, a, a + 12, a + 11});
    }
  const Mesh flat = decimated(grid, {1e-3});
  EXPECT_LT(flat.triangle_count(), 40u);
  const Bounds b = bounds(flat);
  EXPECT_NEAR(b.min[0], 0, 1e-3);
  EXPECT_NEAR(b.max[0], 1, 1e-3);
  EXPECT_NEAR(b.max[1], 1, 1e-3);
  double area = 0;
  for (size_t t = 0; t < flat.triangle_count(); ++t) area += triangle_area(flat, t);
  EXPECT_NEAR(area, 1.0, 1e-3);
  // Three triangles on one edge (non-manifold) and a degenerate one: no crash, nothing invented.
  Mesh fan;
  fan.positions = {0, 0, 0, 1, 0, 0, 0.5f, 1, 0, 0.5f, -1, 0, 0.5f, 0, 1, 2, 0, 0};
  fan.triangles = {0, 1, 2, 1, 0, 3, 0, 1, 4, 0, 1, 5};
  fan.uvs = {0, 0, 0.1f, 0, 0.2f, 0, 0.3f, 0, 0.4f, 0, 0.5f, 0};  // u = vertex / 10
  const Mesh f = decimated(fan, {1e-3});
  EXPECT_GE(f.triangle_count(), 3u);
  EXPECT_LE(f.triangle_count(), 4u);
  // Points duplicated at the non-manifold edge keep their own vertex's UV.
  ASSERT_EQ(f.uvs.size(), 2 * f.vertex_count());
  EXPECT_GT(f.vertex_count(), 6u);
  for (size_t v = 0; v < f.vertex_count(); ++v) {
    const auto p = f.vertex(v);
    size_t same = 6;
    for (size_t w = 0; w < 6; ++w)
      if (fan.positions[3 * w] == p[0] && fan.positions[3 * w + 1] == p[1] && fan.positions[3 * w + 2] == p[2]) same = w;
    ASSERT_LT(same, 6u) << v;
    EXPECT_FLOAT_EQ(f.uvs[2 * v], 0.1f * float(same)) << v;
  }
  EXPECT_EQ(decimated(Mesh{}, {1e-3}).triangle_count(), 0u);
  EXPECT_THROW(decimated(grid, {0}), Error);
  EXPECT_THROW(decimated(grid, {std::nan("")}), Error);
  EXPECT_THROW(decimated(grid, {-1}), Error);
}
