#include <cmath>

#include "core/test_util.h"
#include "formwerk/core/error.h"
#include "formwerk/core/tree_generator.h"
#include "lod/lod_test_util.h"
#include "formwerk/lod/billboard_cloud.h"
#include "formwerk/lod/evaluation.h"

using namespace formwerk;
using namespace formwerk::lod;
using namespace formwerk::test;

namespace {
SilhouetteOptions quick_eval() {
  SilhouetteOptions o;
  o.resolution = 128;
  o.coverage_resolution = 32;
  o.max_views = 12;
  return o;
}
}  // namespace

TEST(LodBillboardCloud, LargerEpsilonGivesFewerTrianglesAtHighQuality) {
  const Mesh tree = small_tree();
  LodOptions fine, coarse;
  fine.epsilon = 0.01;
  coarse.epsilon = 0.035;
  LodResult a = build_billboard_cloud(tree, fine), b = build_billboard_cloud(tree, coarse);
  EXPECT_LT(b.stats.triangles, a.stats.triangles);
  EXPECT_LT(b.stats.triangles, tree.triangle_count() / 2);
  EXPECT_GT(b.stats.billboards, 0u);
  EXPECT_EQ(b.stats.triangles, b.mesh.triangle_count());
  EXPECT_EQ(b.mesh.element_names, (std::vector<std::string>{"wood", "leaves", "billboards"}));
  SilhouetteReport r = evaluate_silhouettes(tree, b.mesh, quick_eval());
  EXPECT_GT(r.f1.mean, 0.85);
  EXPECT_GT(r.f1.min, 0.75);
}

TEST(LodBillboardCloud, TriangleBudgetIsHonoured) {
  const Mesh tree = small_tree();
  for (size_t budget : {1600u, 300u, 4u}) {
    LodOptions o;
    o.triangle_budget = budget;
    LodResult r = build_billboard_cloud(tree, o);
    EXPECT_LE(r.mesh.triangle_count(), budget) << budget;
    EXPECT_GT(r.stats.billboards, 0u) << budget;
  }
}

TEST(LodBillboardCloud, AtlasStaysWithinTheTexelBudgetAndUvsInside) {
  const Mesh tree = small_tree();
  LodOptions o;
  o.epsilon = 0.03;
  o.atlas_texels = 256 * 256;
  LodResult r = build_billboard_cloud(tree, o);
  const Texture& atlas = r.mesh.textures.back();
  EXPECT_LE(size_t(atlas.width) * size_t(atlas.height), o.atlas_texels);
  size_t opaque = 0;
  for (size_t p = 3; p < atlas.rgba.size(); p += 4) opaque += atlas.rgba[p] > 127;
  EXPECT_GT(opaque, atlas.rgba.size() / 4 / 20);  // leaves were baked into it
  for (size_t t = 0; t < r.mesh.triangle_count(); ++t) {
    if (r.mesh.element_ids[t] != 2) continue;
    for (int i = 0; i < 3; ++i) {
      const uint32_t v = r.mesh.triangles[3 * t + i];
      EXPECT_GE(r.mesh.uvs[2 * v], 0.f);
      EXPECT_LE(r.mesh.uvs[2 * v], 1.f);
      EXPECT_GE(r.mesh.uvs[2 * v + 1], 0.f);
      EXPECT_LE(r.mesh.uvs[2 * v + 1], 1.f);
    }
  }
  EXPECT_TRUE(r.mesh.materials.back().alpha_mask);
}

TEST(LodBillboardCloud, OcclusionWeightingCanBeSwitchedOff) {
  const Mesh tree = small_tree();
  LodOptions with, without;
  with.epsilon = without.epsilon = 0.025;
  without.occlusion = false;
  LodResult a = build_billboard_cloud(tree, with), b = build_billboard_cloud(tree, without);
  EXPECT_GT(a.stats.billboards, 0u);
  EXPECT_GT(b.stats.billboards, 0u);
  EXPECT_NE(a.stats.triangles, b.stats.triangles);
}

TEST(LodBillboardCloud, BadInputGivesClearErrorsOrSensibleResults) {
  TreeOptions bare;
  bare.leaf_count = 0;
  try {
    build_billboard_cloud(generate_tree(bare));
    FAIL() << "a leafless tree was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("foliage"), std::string::npos) << e.what();
  }
  Mesh one;
  one.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  one.triangles = {0, 1, 2};
  EXPECT_THROW(build_billboard_cloud(one), Error);
  Mesh empty;
  EXPECT_THROW(build_billboard_cloud(empty), Error);
  LodOptions tiny;
  tiny.triangle_budget = 1;
  EXPECT_THROW(build_billboard_cloud(small_tree(), tiny), Error);
  LodOptions bad;
  bad.epsilon = -1;
  EXPECT_THROW(build_billboard_cloud(small_tree(), bad), Error);
}

TEST(LodBillboardCloud, SmallBudgetsAreFilledWithSeveralSubgraphs) {
  const Mesh tree = small_tree();
  LodOptions o;
  o.triangle_budget = 80;
  LodResult r = build_billboard_cloud(tree, o);
  EXPECT_LE(r.stats.triangles, 80u);
  EXPECT_GE(r.stats.triangles, 60u);  // refinement uses the budget instead of stopping at one cross
  EXPECT_GE(r.stats.subgraphs, 8u);
  SilhouetteReport e = evaluate_silhouettes(tree, r.mesh, quick_eval());
  EXPECT_GT(e.f1.mean, 0.8);
}

TEST(LodBillboardCloud, BuilderSharesTheAnalysisAndGivesTheSameLevels) {
  const Mesh tree = small_tree();
  BillboardCloudBuilder builder(tree);
  LodOptions a, b;
  a.epsilon = 0.025;
  b.triangle_budget = 300;
  const LodResult ra = builder.build(a), rb = builder.build(b);
  const LodResult sa = build_billboard_cloud(tree, a), sb = build_billboard_cloud(tree, b);
  EXPECT_EQ(ra.mesh.positions, sa.mesh.positions);
  EXPECT_EQ(rb.mesh.positions, sb.mesh.positions);
  EXPECT_EQ(rb.mesh.textures.back().rgba, sb.mesh.textures.back().rgba);
  LodOptions bad;
  bad.bake_view_spread = 90;
  EXPECT_THROW(builder.build(bad), Error);
  TreeOptions bare;
  bare.leaf_count = 0;
  EXPECT_THROW(BillboardCloudBuilder{generate_tree(bare)}, Error);
}
