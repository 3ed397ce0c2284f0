#include <cmath>

#include "formwerk/core/aabb_tree.h"
#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/samples.h"
#include "test_util.h"

using namespace formwerk;
using namespace formwerk::test;

TEST(AabbTree, ClosestPointOnASquare) {
  AabbTree tree(unit_square());
  ClosestPoint c = tree.closest_point({0.25, 0.5, 2});
  EXPECT_NEAR(c.distance, 2, 1e-12);
  EXPECT_NEAR(c.point[0], 0.25, 1e-12);
  ClosestPoint corner = tree.closest_point({2, 2, 0});
  EXPECT_NEAR(corner.distance, std::sqrt(2.0), 1e-12);
}

TEST(AabbTree, RayHitsTheNearestSurface) {
  Mesh box = make_box({-1, -1, -1}, {1, 1, 1});
  AabbTree tree(box);
  auto hit = tree.first_hit({0.1, 0.2, 5}, {0, 0, -1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 4, 1e-12);
  EXPECT_NEAR(hit->point[2], 1, 1e-12);
  // The hit triangle is one of the +z face's two triangles.
  const uint32_t* f = &box.triangles[3 * hit->triangle];
  for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(box.positions[3 * f[i] + 2], 1.f);
  EXPECT_FALSE(tree.first_hit({0, 0, 5}, {0, 0, 1}).has_value());
  EXPECT_EQ(tree.count_hits({0.1, 0.2, 5}, {0, 0, -1}), 2u);
  EXPECT_THROW(tree.first_hit({0, 0, 0}, {0, 0, 0}), Error);
}

TEST(AabbTree, InsideOutsideOfATorusMatchesTheImplicitFunction) {
  const float R = 1.f, r = 0.35f;
  AabbTree tree(make_torus(R, r, 96, 48));
  Random rng(5);
  int wrong = 0, tested = 0;
  for (int i = 0; i < 2000; ++i) {
    double x = rng.uniform(-1.5, 1.5), y = rng.uniform(-0.5, 0.5), z = rng.uniform(-1.5, 1.5);
    double q = std::sqrt(x * x + z * z) - R;
    double f = std::sqrt(q * q + y * y) - r;
    if (std::fabs(f) < 0.01) continue;  // the polygonal surface deviates slightly from the torus
    ++tested;
    wrong += tree.inside({x, y, z}) != (f < 0);
  }
  EXPECT_GT(tested, 1500);
  EXPECT_EQ(wrong, 0);
}

TEST(AabbTree, EmptyMeshGivesErrorsNotCrashes) {
  Mesh empty;
  AabbTree tree(empty);
  EXPECT_TRUE(tree.empty());
  EXPECT_THROW(tree.closest_point({0, 0, 0}), Error);
  EXPECT_FALSE(tree.first_hit({0, 0, 0}, {1, 0, 0}).has_value());
  EXPECT_FALSE(tree.inside({0, 0, 0}));
}

TEST(SegmentTree, DistanceToTheNearestSegment) {
  using P = SegmentTree::Point;
  const SegmentTree tree({{P{0, 0, 0}, P{1, 0, 0}}, {P{0, 2, 0}, P{0, 2, 1}}, {P{5, 5, 5}, P{5, 5, 5}}});
  EXPECT_FALSE(tree.empty());
  EXPECT_NEAR(tree.distance({0.5, 0.3, 0}), 0.3, 1e-12);    // beside the first
  EXPECT_NEAR(tree.distance({2, 0, 0}), 1.0, 1e-12);        // beyond its end
  EXPECT_NEAR(tree.distance({0, 2.5, 0.5}), 0.5, 1e-12);    // the second
  EXPECT_GT(tree.distance({5, 5, 5}), 5.0);                 // the zero-length one is skipped
  const SegmentTree none({});
  EXPECT_TRUE(none.empty());
  EXPECT_TRUE(std::isinf(none.distance({0, 0, 0})));
  EXPECT_THROW(SegmentTree({{P{0, 0, 0}, P{std::nan(""), 0, 0}}}), Error);
}
