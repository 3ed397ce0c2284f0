#include <cmath>

#include "core/test_util.h"
#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/tree_generator.h"
#include "formwerk/lod/tree_parts.h"

using namespace formwerk;
using namespace formwerk::lod;
using namespace formwerk::test;

namespace {
// Copies of `shape` under random rotations about random axes and random translations.
void scatter(Mesh& out, const Mesh& shape, int copies, Random& rng) {
  for (int c = 0; c < copies; ++c) {
    double ax[3] = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    double n = std::sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
    for (double& a : ax) a /= n;
    const double ang = rng.uniform(0, 6.283), cs = std::cos(ang), sn = std::sin(ang);
    const double t[3] = {rng.uniform(-5, 5), rng.uniform(0, 10), rng.uniform(-5, 5)};
    Mesh copy = shape;
    for (size_t v = 0; v < copy.vertex_count(); ++v) {
      double p[3] = {copy.positions[3 * v], copy.positions[3 * v + 1], copy.positions[3 * v + 2]};
      double d = ax[0] * p[0] + ax[1] * p[1] + ax[2] * p[2];
      double cr[3] = {ax[1] * p[2] - ax[2] * p[1], ax[2] * p[0] - ax[0] * p[2], ax[0] * p[1] - ax[1] * p[0]};
      for (int k = 0; k < 3; ++k) copy.positions[3 * v + k] = float(p[k] * cs + cr[k] * sn + ax[k] * d * (1 - cs) + t[k]);
    }
    append(out, copy);
  }
}
}  // namespace

TEST(LodTreeParts, GeneratedTreeSplitsIntoNamedWoodAndLeaves) {
  TreeOptions o;
  o.leaf_count = 700;
  Mesh tree = generate_tree(o);
  TreeParts p = split_tree(tree);
  EXPECT_TRUE(p.leaves_from_names);
  EXPECT_EQ(p.leaves.size(), 700u);
  EXPECT_EQ(p.wood_triangles.size() + 2 * 700, tree.triangle_count());
  for (const Leaf& l : p.leaves) {
    EXPECT_EQ(l.triangles.size(), 2u);
    EXPECT_GT(l.area, 0);
  }
}

TEST(LodTreeParts, SmallComponentsAreLeavesWhenNothingIsNamed) {
  TreeOptions o;
  o.leaf_count = 300;
  Mesh tree = generate_tree(o);
  tree.element_ids.clear();
  tree.element_names.clear();
  TreeParts p = split_tree(tree);
  EXPECT_FALSE(p.leaves_from_names);
  EXPECT_EQ(p.leaves.size(), 300u);  // twig tubes as small as a leaf are not flat
  for (const Leaf& l : p.leaves) EXPECT_LT(l.size, 0.1 * bounds(tree).diagonal());
}

TEST(LodTreeParts, CopiesOfOneShapeUnderRigidMotionAreOnePrototype) {
  Random rng(9);
  Mesh quad = unit_square(0.3f);
  Mesh kite;  // a different leaf: 4 vertices, 2 triangles, other distances
  kite.positions = {0, 0, 0, 0.1f, 0.2f, 0, 0, 0.5f, 0, -0.1f, 0.2f, 0};
  kite.triangles = {0, 1, 2, 0, 2, 3};
  Mesh leaves;
  scatter(leaves, quad, 40, rng);
  scatter(leaves, kite, 25, rng);
  append(leaves, make_tube({0, 0, 0}, {0, 10, 0}, 0.5f, 0.3f, 12));  // a trunk
  leaves.element_ids.clear();
  leaves.element_names.clear();
  TreeParts p = split_tree(leaves);
  ASSERT_EQ(p.leaves.size(), 65u);
  EXPECT_EQ(p.prototypes.size(), 2u);
  EXPECT_EQ(p.leaves[0].prototype, p.leaves[39].prototype);
  EXPECT_NE(p.leaves[0].prototype, p.leaves[40].prototype);
  // A copy is treated once: it takes its prototype's area and size; its centre is its own.
  EXPECT_NEAR(p.leaves[0].area, 0.09, 1e-6);
  EXPECT_EQ(p.leaves[39].area, p.leaves[0].area);
  EXPECT_EQ(p.leaves[39].size, p.leaves[0].size);
  EXPECT_EQ(p.leaves[64].area, p.leaves[40].area);
  EXPECT_NEAR(p.leaves[40].area, 0.05, 1e-6);  // the kite: two triangles of 0.025
  const Bounds b39 = bounds(leaves, p.leaves[39].triangles);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.leaves[39].center[k], b39.center()[k], 1e-5);  // a square's centre
  EXPECT_EQ(p.wood_triangles.size(), make_tube({0, 0, 0}, {0, 10, 0}, 0.5f, 0.3f, 12).triangle_count());
}

TEST(LodTreeParts, LeaflessTreeAndEmptyInput) {
  TreeOptions o;
  o.leaf_count = 0;
  TreeParts p = split_tree(generate_tree(o));
  EXPECT_TRUE(p.leaves.empty());
  EXPECT_FALSE(p.wood_triangles.empty());
  Mesh empty;
  EXPECT_THROW(split_tree(empty), Error);
}
