// Baseline impostors (crossed quads, k-means billboard cloud) and the shared texture baking.
#include <cmath>

#include "core/test_util.h"
#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/rasterizer.h"
#include "formwerk/core/tree_generator.h"
#include "lod/lod_test_util.h"
#include "formwerk/lod/baselines.h"
#include "formwerk/lod/billboard_atlas.h"
#include "formwerk/lod/evaluation.h"

using namespace formwerk;
using namespace formwerk::lod;

namespace {
Mesh small_tree() { return test::small_tree(800); }
// Leaf quads scattered through a box of the given thickness along z (z = 0 is a flat cluster).
Mesh leaf_box(double thickness, uint64_t seed, int leaves) {
  Random rng(seed);
  Mesh m;
  for (int i = 0; i < leaves; ++i) {
    const double cx = rng.uniform(-1, 1), cy = rng.uniform(-1, 1), cz = rng.uniform(-0.5, 0.5) * thickness;
    const uint32_t b = uint32_t(m.vertex_count());
    const double s = 0.06;
    for (int k = 0; k < 4; ++k)
      m.positions.insert(m.positions.end(), {float(cx + (k == 1 || k == 2 ? s : -s)), float(cy + (k >= 2 ? s : -s)), float(cz)});
    m.triangles.insert(m.triangles.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  }
  return m;
}
size_t opaque_texels(const Mesh& m) {
  size_t n = 0;
  for (size_t p = 3; p < m.textures.at(0).rgba.size(); p += 4) n += m.textures[0].rgba[p] >= 128;
  return n;
}
Mesh bake_front_quad(const Mesh& src, double spread, int oblique_step = 1) {
  BillboardGroup g;
  for (size_t t = 0; t < src.triangle_count(); ++t) g.source_triangles.push_back(uint32_t(t));
  Billboard q;
  q.corner = {-1.1, -1.1, 0};
  q.u = {2.2, 0, 0};
  q.v = {0, 2.2, 0};
  g.quads = {q};
  Mesh out;
  bake_billboards(src, {g}, 64 * 64, out, 0, spread, oblique_step);
  return out;
}
}  // namespace

TEST(LodBaselines, CrossedQuadsSpanTheTreeAndMatchItFromTheFront) {
  const Mesh tree = small_tree();
  CrossedQuadsOptions plain;
  plain.bake_view_spread = 0;  // the projection along the normal only
  Mesh two = crossed_quads(tree, plain);
  EXPECT_EQ(two.triangle_count(), 4u);
  ASSERT_EQ(two.materials.size(), 2u);  // a default one and the atlas
  EXPECT_TRUE(two.materials[1].alpha_mask);
  EXPECT_EQ(two.element_names, (std::vector<std::string>{"billboards"}));
  check_consistent(two);
  // The first quad faces +z: seen along its normal it covers what the tree covers.
  RasterOptions ro;
  ro.width = ro.height = 128;
  const ViewScore front = score_view(tree, two, evaluation_camera(tree, {0, 0, 1}), ro);
  EXPECT_GT(front.f1, 0.9);
  CrossedQuadsOptions three = plain;
  three.quads = 3;
  three.top_card = true;
  Mesh star = crossed_quads(tree, three);
  EXPECT_EQ(star.triangle_count(), 8u);
  // The top card makes the view from above far better than two vertical quads do.
  const double top2 = score_view(tree, two, evaluation_camera(tree, {0, 1, 0}), ro).f1;
  const double top3 = score_view(tree, star, evaluation_camera(tree, {0, 1, 0}), ro).f1;
  EXPECT_GT(top3, top2 + 0.2);
  CrossedQuadsOptions bad;
  bad.quads = 0;
  EXPECT_THROW(crossed_quads(tree, bad), Error);
  EXPECT_THROW(crossed_quads(Mesh{}), Error);
}

TEST(LodBaselines, KMeansCloudHonoursTheBudgetAndIsSeeded) {
  const Mesh tree = small_tree();
  KMeansCloudOptions o;
  o.triangle_budget = 81;
  o.iterations = 6;
  Mesh a = kmeans_billboard_cloud(tree, o), b = kmeans_billboard_cloud(tree, o);
  EXPECT_LE(a.triangle_count(), 81u);
  EXPECT_GE(a.triangle_count(), 60u);  // 40 clusters, few of them empty
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.textures.at(0).rgba, b.textures.at(0).rgba);
  SilhouetteOptions eo;
  eo.resolution = 96;
  eo.coverage_resolution = 32;
  eo.max_views = 8;
  EXPECT_GT(evaluate_silhouettes(tree, a, eo).f1.mean, 0.7);
  o.triangle_budget = 1;
  EXPECT_THROW(kmeans_billboard_cloud(tree, o), Error);
}

TEST(LodBaking, ViewSpreadKeepsFlatClustersAndWidensDenseThickOnes) {
  // A flat cluster looks the same from every tilt. A texel is opaque when its own coverage or the
  // mean coverage over the five views reaches 0.5: the gaps of a dense thick cluster (about 70%
  // covered per view) close, a sparse one (about 40%) keeps what the normal view shows.
  const Mesh flat = leaf_box(0, 3, 300), dense = leaf_box(1.0, 3, 350), sparse = leaf_box(1.0, 3, 150);
  const double flat0 = double(opaque_texels(bake_front_quad(flat, 0))), flat45 = double(opaque_texels(bake_front_quad(flat, 45)));
  EXPECT_GE(flat45, flat0);
  EXPECT_LE(flat45, 1.03 * flat0);
  const double dense0 = double(opaque_texels(bake_front_quad(dense, 0))), dense45 = double(opaque_texels(bake_front_quad(dense, 45)));
  EXPECT_GT(dense45, 1.05 * dense0);
  const double sparse0 = double(opaque_texels(bake_front_quad(sparse, 0))), sparse45 = double(opaque_texels(bake_front_quad(sparse, 45)));
  EXPECT_GE(sparse45, sparse0);
  // The same with the oblique views at half resolution (as LoD chains bake them).
  const double flat45h = double(opaque_texels(bake_front_quad(flat, 45, 2)));
  EXPECT_GE(flat45h, flat0);
  EXPECT_LE(flat45h, 1.03 * flat0);
  EXPECT_GT(double(opaque_texels(bake_front_quad(dense, 45, 2))), 1.05 * dense0);
  EXPECT_THROW(bake_front_quad(flat, 45, 0), Error);
  EXPECT_THROW(bake_front_quad(flat, 80), Error);
  Mesh out;
  EXPECT_THROW(bake_billboards(flat, {BillboardGroup{{Billboard{}}, {}}}, 4096, out, 0), Error);  // nothing to bake
  EXPECT_THROW(bake_billboards(flat, {}, 16, out, 0), Error);                                      // texel budget
}
