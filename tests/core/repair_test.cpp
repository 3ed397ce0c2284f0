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
