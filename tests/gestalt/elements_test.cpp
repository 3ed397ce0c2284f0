#include "formwerk/gestalt/elements.h"

#include <gtest/gtest.h>

#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/transform.h"
#include "formwerk/gestalt/proximity_graph.h"
#include "core/test_util.h"

using namespace formwerk;
using namespace formwerk::gestalt;
using formwerk::test::unit_square;

namespace {

// An asymmetric closed solid (an L-shaped prism made of two boxes sharing no vertices is not one
// component, so use a wedge): a triangular prism with unequal sides.
Mesh wedge() {
  Mesh m;
  m.positions = {0, 0, 0, 1.0f, 0, 0, 0, 0.4f, 0, 0, 0, 0.25f, 1.0f, 0, 0.25f, 0, 0.4f, 0.25f};
  m.triangles = {0, 2, 1, 3, 4, 5, 0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4, 2, 0, 3, 2, 3, 5};
  return m;
}

Mesh moved(Mesh m, const Mat4& t) {
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const auto p = transform(t, {m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2], 1.0});
    for (int k = 0; k < 3; ++k) m.positions[3 * v + k] = float(p[k]);
  }
  return m;
}

Mat4 translation(double x, double y, double z) {
  Mat4 t = identity_matrix();
  t[12] = x;
  t[13] = y;
  t[14] = z;
  return t;
}

// A row of five unit cubes 2 apart along x, a rotated copy of the wedge and its mirror image, a
// flat wall and a larger cube.
Mesh row_scene() {
  Mesh s;
  for (int i = 0; i < 5; ++i) append(s, make_box({float(2 * i), 0, 0}, {float(2 * i + 1), 1, 1}));
  append(s, moved(wedge(), translation(0, 5, 0)));
  Mat4 r = identity_matrix();  // 90 degrees about z, then moved
  r[0] = 0, r[1] = 1, r[4] = -1, r[5] = 0;
  r[12] = 4, r[13] = 5;
  append(s, moved(wedge(), r));
  Mat4 mirror = translation(8, 5, 0);
  mirror[0] = -1;
  Mesh mirrored = moved(wedge(), mirror);
  for (size_t t = 0; t < mirrored.triangle_count(); ++t) std::swap(mirrored.triangles[3 * t + 1], mirrored.triangles[3 * t + 2]);
  append(s, mirrored);
  append(s, make_box({0, -3, 0}, {9, -2.9f, 3}));  // a thin wall
  append(s, make_box({12, 0, 0}, {13.5f, 1.5f, 1.5f}));
  return s;
}

}  // namespace

TEST(GestaltElements, NamedElementsGetDescriptors) {
  const Mesh s = row_scene();
  const std::vector<Element> el = scene_elements(s);
  ASSERT_EQ(el.size(), 10u);
  for (size_t i = 0; i < el.size(); ++i) EXPECT_EQ(el[i].id, i);
  // The unit cubes: closed, volume 1, area 6, extents 1 along every axis (any orthonormal frame of a
  // cube's isotropic covariance gives extents between 1 and sqrt(3)).
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(el[i].closed);
    EXPECT_NEAR(el[i].volume, 1.0, 1e-5);
    EXPECT_NEAR(el[i].area, 6.0, 1e-5);
    EXPECT_NEAR(el[i].centroid[0], 2 * i + 0.5, 1e-5);
    EXPECT_EQ(el[i].samples.size(), ElementOptions{}.samples);
    EXPECT_EQ(el[i].d2.size(), 64u);
  }
  EXPECT_NEAR(el[5].volume, 0.5 * 1.0 * 0.4 * 0.25, 1e-6);
  // The wall: extents 9 x 3 x 0.1 along its principal axes.
  EXPECT_NEAR(el[8].extents[0], 9, 1e-4);
  EXPECT_NEAR(el[8].extents[1], 3, 1e-4);
  EXPECT_NEAR(el[8].extents[2], 0.1, 1e-4);
}

TEST(GestaltElements, ShapeDistanceIgnoresPoseAndMirroringButNotShapeOrScale) {
  const std::vector<Element> el = scene_elements(row_scene());
  EXPECT_LT(shape_distance(el[0], el[3]), 0.06);  // equal cubes
  EXPECT_LT(shape_distance(el[5], el[6]), 0.06);  // wedge, rotated
  EXPECT_LT(shape_distance(el[5], el[7]), 0.06);  // wedge, mirrored
  EXPECT_GT(shape_distance(el[0], el[9]), 0.3);   // cube vs 1.5x cube
  EXPECT_GT(shape_distance(el[0], el[5]), 0.3);   // cube vs wedge
  EXPECT_GT(shape_distance(el[0], el[8]), 0.5);   // cube vs wall
  EXPECT_DOUBLE_EQ(shape_distance(el[2], el[2]), 0.0);
  EXPECT_DOUBLE_EQ(shape_distance(el[1], el[4]), shape_distance(el[4], el[1]));
}

TEST(GestaltElements, CongruentCopiesShareAShapeClass) {
  const std::vector<Element> el = scene_elements(row_scene());
  // The cubes are one class, the wedge and its rotated copy another; the mirror image lists its
  // corners in the other order (its samples differ), the wall and the larger cube are alone.
  for (int i = 1; i < 5; ++i) EXPECT_EQ(el[size_t(i)].shape_class, el[0].shape_class);
  EXPECT_EQ(el[6].shape_class, el[5].shape_class);
  EXPECT_NE(el[5].shape_class, el[0].shape_class);
  EXPECT_NE(el[7].shape_class, el[5].shape_class);
  EXPECT_NE(el[8].shape_class, el[0].shape_class);
  EXPECT_NE(el[9].shape_class, el[0].shape_class);
  EXPECT_NE(el[9].shape_class, el[8].shape_class);
  EXPECT_EQ(el[0].shape_class, 0);  // numbered by first appearance
  EXPECT_EQ(el[3].d2, el[0].d2);
  EXPECT_EQ(el[6].d2, el[5].d2);
  EXPECT_EQ(shape_distance(el[0], el[4]), 0.0);
  // An element made by hand has no class, and equal classes only mean something from scene_elements.
  Element a = el[0], b = el[1];
  a.shape_class = b.shape_class = -1;
  b.spread[0] *= 2;
  EXPECT_GT(shape_distance(a, b), 0.3);
}

TEST(GestaltElements, HausdorffAndGapOfTwoCubes) {
  const std::vector<Element> el = scene_elements(row_scene());
  // Unit cubes 1 apart: each point's nearest point on the other is at most 2 away (the far face).
  EXPECT_NEAR(hausdorff_distance(el[0], el[1]), 2.0, 0.15);
  EXPECT_NEAR(sample_gap(el[0], el[1]), 1.0, 0.2);
  EXPECT_GE(sample_gap(el[0], el[1]), 1.0 - 1e-9);  // samples lie on the surfaces
  EXPECT_NEAR(hausdorff_distance(el[0], el[2]), 4.0, 0.15);
  // The gap skips samples that cannot be nearer; it equals the closest of all sample pairs.
  for (const auto& [i, j] : std::vector<std::pair<int, int>>{{0, 1}, {0, 5}, {5, 7}, {8, 9}, {6, 0}}) {
    double best = 1e300;
    for (const Point3& p : el[size_t(i)].samples)
      for (const Point3& q : el[size_t(j)].samples)
        best = std::min(best, (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
    EXPECT_DOUBLE_EQ(sample_gap(el[size_t(i)], el[size_t(j)]), std::sqrt(best)) << i << " " << j;
  }
}

TEST(GestaltElements, ComponentsWhenTheFileHasNoElementsAndDeterministic) {
  Mesh s = row_scene();
  s.element_ids.clear();
  s.element_names.clear();
  const std::vector<Element> a = scene_elements(s), b = scene_elements(s);
  ASSERT_EQ(a.size(), 10u);
  EXPECT_EQ(a[0].name, "component_0");
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].samples, b[i].samples);
    EXPECT_EQ(a[i].d2, b[i].d2);
  }
  ElementOptions other;
  other.seed = 2;
  EXPECT_NE(scene_elements(s, other)[0].samples, a[0].samples);
}

TEST(GestaltElements, OpenElementsGetAThinVolumeAndBadInputIsRejected) {
  Mesh s;
  append(s, unit_square(1.f, 0.f, 0.f));
  append(s, unit_square(1.f, 3.f, 0.f));
  const std::vector<Element> el = scene_elements(s);
  ASSERT_EQ(el.size(), 2u);
  EXPECT_FALSE(el[0].closed);
  EXPECT_NEAR(el[0].volume, 1.0 * 0.002 * bounds(s).diagonal(), 1e-6);
  EXPECT_THROW(scene_elements(Mesh{}), Error);
  ElementOptions bad;
  bad.samples = 0;
  EXPECT_THROW(scene_elements(s, bad), Error);
  bad = {};
  bad.thickness = -1;
  EXPECT_THROW(scene_elements(s, bad), Error);
  Mesh flat;  // a degenerate triangle only
  flat.positions = {0, 0, 0, 1, 0, 0, 2, 0, 0};
  flat.triangles = {0, 1, 2};
  EXPECT_THROW(scene_elements(flat), Error);
}

TEST(GestaltProximityGraph, RowOfCubesIsAChainOfEqualEdges) {
  const std::vector<Element> el = scene_elements(row_scene());
  ProximityOptions o;
  o.neighbours = 2;
  const ProximityGraph g = proximity_graph(el, o);
  auto has = [&](uint32_t a, uint32_t b) {
    for (const ProximityEdge& e : g.edges)
      if (e.a == a && e.b == b) return true;
    return false;
  };
  for (uint32_t i = 0; i + 1 < 5; ++i) {
    EXPECT_TRUE(has(i, i + 1)) << i;
  }
  for (const ProximityEdge& e : g.edges) {
    EXPECT_LT(e.a, e.b);
    if (e.b < 5 && e.b == e.a + 1) {
      EXPECT_NEAR(e.length, 2.0, 1e-5);
      EXPECT_NEAR(e.gap, 1.0, 0.2);
      EXPECT_NEAR(e.hausdorff, 2.0, 0.15);
    }
  }
  ASSERT_EQ(g.incident.size(), el.size());
  for (uint32_t i = 0; i < el.size(); ++i) EXPECT_GE(g.incident[i].size(), 2u) << i;
  ProximityOptions bad;
  bad.neighbours = 0;
  EXPECT_THROW(proximity_graph(el, bad), Error);
}

TEST(GestaltElements, IdsFollowTheFilesElementOrderWhateverTheTriangleOrder) {
  Mesh s;
  for (int i = 0; i < 3; ++i) {
    Mesh b = make_box({float(2 * i), 0, 0}, {float(2 * i + 1), 1, 1});
    b.element_ids.clear();
    b.element_names = {"box_" + std::to_string(i)};
    append(s, b);
  }
  // Reverse the triangle order (as a writer grouping triangles by material might).
  Mesh r = s;
  const size_t nt = s.triangle_count();
  for (size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) r.triangles[3 * t + k] = s.triangles[3 * (nt - 1 - t) + k];
    r.element_ids[t] = s.element_ids[nt - 1 - t];
  }
  const std::vector<Element> el = scene_elements(r);
  ASSERT_EQ(el.size(), 3u);
  for (uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(el[i].name, "box_" + std::to_string(i));
    EXPECT_NEAR(el[i].centroid[0], 2 * i + 0.5, 1e-6);
  }
}
