#include <algorithm>
#include <cmath>

#include "core/test_util.h"
#include "formwerk/core/aabb_tree.h"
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
  // The billboards alone: the kept wood's simplification is tested below (KeptWoodIsSimplified...).
  fine.wood_error = coarse.wood_error = 0;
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

// The wood that stays polygonal is simplified within epsilon: fewer triangles, every vertex within
// epsilon of the unsimplified wood and every unsimplified vertex near the simplified wood (the trunk
// and limbs are all still there), at about the same silhouette F1.
TEST(LodBillboardCloud, KeptWoodIsSimplifiedWithinEpsilon) {
  const Mesh tree = small_tree();
  const auto ext = bounds(tree).extent();
  const double unit = std::max({ext[0], ext[1], ext[2]});
  LodOptions simple, kept;
  simple.epsilon = kept.epsilon = 0.035;
  kept.wood_error = 0;
  const LodResult a = build_billboard_cloud(tree, simple), b = build_billboard_cloud(tree, kept);
  const Mesh wa = extract_element(a.mesh, 0), wb = extract_element(b.mesh, 0);
  ASSERT_GT(wb.triangle_count(), 0u);
  EXPECT_EQ(a.stats.wood_triangles, wa.triangle_count());
  EXPECT_EQ(b.stats.wood_triangles, wb.triangle_count());
  EXPECT_LT(wa.triangle_count(), wb.triangle_count() / 2);
  EXPECT_EQ(a.stats.triangles, b.stats.triangles - wb.triangle_count() + wa.triangle_count());
  const double eps = simple.wood_error * simple.epsilon * unit;
  const AabbTree original(wb), simplified(wa);
  double out_most = 0, in_most = 0;
  for (size_t v = 0; v < wa.vertex_count(); ++v) {
    const auto p = wa.vertex(v);
    out_most = std::max(out_most, original.closest_point({p[0], p[1], p[2]}).distance);
  }
  for (size_t v = 0; v < wb.vertex_count(); ++v) {
    const auto p = wb.vertex(v);
    in_most = std::max(in_most, simplified.closest_point({p[0], p[1], p[2]}).distance);
  }
  EXPECT_LE(out_most, eps);
  EXPECT_LE(in_most, 2 * eps);
  const SilhouetteReport ea = evaluate_silhouettes(tree, a.mesh, quick_eval()), eb = evaluate_silhouettes(tree, b.mesh, quick_eval());
  EXPECT_GT(ea.f1.mean, eb.f1.mean - 0.01);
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
  LodOptions bad_wood;
  bad_wood.wood_error = std::nan("");
  EXPECT_THROW(build_billboard_cloud(small_tree(), bad_wood), Error);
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
