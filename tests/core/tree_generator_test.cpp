#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/tree_generator.h"
#include "test_util.h"

using namespace formwerk;
using namespace formwerk::test;

namespace {
size_t triangles_of(const Mesh& m, uint32_t element) {
  size_t n = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) n += m.element_of(t) == element;
  return n;
}
}  // namespace

TEST(TreeGenerator, LeafCountIsExactAndLeavesAreSeparateQuads) {
  for (TreeSpecies s : {TreeSpecies::broadleaf, TreeSpecies::conifer}) {
    TreeOptions o;
    o.species = s;
    o.leaf_count = 1234;
    Mesh m = generate_tree(o);
    EXPECT_EQ(triangles_of(m, 2), 2u * 1234u);
    Mesh leaves = extract_element(m, 2);
    EXPECT_EQ(segment_connected_components(leaves), 1234u);
    EXPECT_TRUE(HasNoDegenerateTriangles(m));
  }
}

TEST(TreeGenerator, WoodIsClosedAndTheTreeHasTheRequestedHeight) {
  TreeOptions o;
  o.height = 12;
  Mesh m = generate_tree(o);
  Mesh wood = extract_element(m, 0);
  append(wood, extract_element(m, 1));
  RepairOptions ro;
  ro.keep_attribute_seams = false;
  repair(wood, ro);
  ValidationReport r = validate(wood);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_TRUE(r.manifold);
  Bounds b = bounds(m);
  EXPECT_NEAR(b.min[1], 0, 0.3);
  EXPECT_GT(b.max[1], 0.7 * 12);
  EXPECT_LT(b.max[1], 1.3 * 12);
}

TEST(TreeGenerator, DeterministicPerSeedAndDifferentAcrossSeeds) {
  TreeOptions o;
  o.leaf_count = 500;
  Mesh a = generate_tree(o), b = generate_tree(o);
  EXPECT_EQ(a.positions, b.positions);
  o.seed = 2;
  EXPECT_NE(generate_tree(o).positions, a.positions);
}

TEST(TreeGenerator, ScalesBeyond150kTriangles) {
  TreeOptions o;
  o.branching_depth = 4;
  o.leaf_count = 70000;
  Mesh m = generate_tree(o);
  EXPECT_GE(m.triangle_count(), 150000u);
  EXPECT_EQ(m.element_names.size(), 3u);
}

TEST(TreeGenerator, ConiferIsConeShaped) {
  TreeOptions o;
  o.species = TreeSpecies::conifer;
  Mesh m = generate_tree(o);
  // Crown width near the bottom third is larger than near the top.
  double low = 0, high = 0;
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    double y = m.positions[3 * v + 1] / o.height, r = std::hypot(m.positions[3 * v], m.positions[3 * v + 2]);
    if (y > 0.2 && y < 0.4) low = std::max(low, r);
    if (y > 0.75 && y < 0.95) high = std::max(high, r);
  }
  EXPECT_GT(low, 1.8 * high);
}

TEST(TreeGenerator, RejectsAbsurdOptions) {
  TreeOptions o;
  o.branching_depth = 9;
  EXPECT_THROW(generate_tree(o), Error);
  o = {};
  o.leaf_count = -1;
  EXPECT_THROW(generate_tree(o), Error);
  o = {};
  o.leaf_size = 0;
  EXPECT_THROW(generate_tree(o), Error);
  o = {};
  o.height = std::nanf("");
  EXPECT_THROW(generate_tree(o), Error);
  o = {};
  o.leaf_count = 0;  // a leafless tree is valid: wood only
  Mesh bare = generate_tree(o);
  EXPECT_EQ(bare.element_names.size(), 2u);
}
