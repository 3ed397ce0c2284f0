#include <cmath>

#include "core/test_util.h"
#include "formwerk/core/error.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/tree_generator.h"
#include "formwerk/lod/evaluation.h"

using namespace formwerk;
using namespace formwerk::lod;
using namespace formwerk::test;

namespace {
// 8 pixels per unit, exact arithmetic (see the rasteriser tests).
Camera top_camera() {
  Camera c = Camera::look_at({8, 8, 5}, {8, 8, 0}, {0, 1, 0});
  c.set_orthographic(-8, 8, -8, 8, 0.1, 10);
  return c;
}
RasterOptions px128() {
  RasterOptions o;
  o.width = o.height = 128;
  return o;
}
}  // namespace

TEST(LodEvaluation, KnownPrecisionAndRecall) {
  // Reference [2,6]^2, test shifted right by 2: half of each is shared.
  Mesh ref = unit_square(4.f, 2.f, 2.f), shifted = unit_square(4.f, 4.f, 2.f);
  ViewScore s = score_view(ref, shifted, top_camera(), px128());
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  EXPECT_DOUBLE_EQ(s.f1, 0.5);
  // A test inside the reference: precision 1, recall 1/4.
  ViewScore inner = score_view(ref, unit_square(2.f, 2.f, 2.f), top_camera(), px128());
  EXPECT_DOUBLE_EQ(inner.precision, 1.0);
  EXPECT_DOUBLE_EQ(inner.recall, 0.25);
  EXPECT_DOUBLE_EQ(inner.f1, 2 * 0.25 / 1.25);
  Mesh empty;
  ViewScore none = score_view(ref, empty, top_camera(), px128());
  EXPECT_EQ(none.f1, 0.0);
}

TEST(LodEvaluation, PrecisionRecallImageColoursTheThreeClasses) {
  Mesh ref = unit_square(4.f, 2.f, 2.f), shifted = unit_square(4.f, 4.f, 2.f);
  std::vector<uint8_t> img = precision_recall_image(ref, shifted, top_camera(), px128());
  size_t tp = 0, fn = 0, fp = 0, none = 0;
  for (size_t p = 0; p < img.size(); p += 4) {
    if (img[p + 3] == 0) ++none;
    else if (img[p] == 200) ++tp;
    else if (img[p] == 128) ++fn;
    else if (img[p] == 0) ++fp;
  }
  EXPECT_EQ(tp, 16u * 32u);  // the shared 2 x 4 units at 8 pixels per unit
  EXPECT_EQ(fn, tp);
  EXPECT_EQ(fp, tp);
  EXPECT_EQ(none, 128u * 128u - 3 * tp);
  Camera c = evaluation_camera(ref, {0, 0, 1});
  EXPECT_FALSE(c.projection.empty());
  EXPECT_THROW(evaluation_camera(ref, {0, 0, 0}), Error);
}

TEST(LodEvaluation, AlphaModeUsesLeafTexturesPolygonModeDoesNot) {
  Mesh ref = half_transparent_quad(4.f, 2.f, 2.f);
  Mesh right_half = unit_square(2.f, 4.f, 2.f);
  right_half.positions[3 * 3 + 1] = right_half.positions[3 * 2 + 1] = 6.f;  // 2 wide, 4 tall
  RasterOptions alpha = px128();
  ViewScore a = score_view(ref, right_half, top_camera(), alpha);
  EXPECT_GT(a.f1, 0.97);
  RasterOptions poly = px128();
  poly.alpha_test = false;
  ViewScore p = score_view(ref, right_half, top_camera(), poly);
  EXPECT_NEAR(p.recall, 0.5, 0.02);
  EXPECT_NEAR(p.f1, 2 * 0.5 / 1.5, 0.02);
}

TEST(LodEvaluation, IdenticalModelsScorePerfectlyFromEveryView) {
  Mesh tree = make_sample("tree");
  SilhouetteOptions o;
  o.resolution = 128;
  o.coverage_resolution = 32;
  o.min_geodesic_distance = 0.5;
  SilhouetteReport r = evaluate_silhouettes(tree, tree, o);
  EXPECT_GT(r.views.size(), 20u);
  EXPECT_DOUBLE_EQ(r.f1.min, 1.0);
  EXPECT_DOUBLE_EQ(r.coverage_error.max, 0.0);
  for (const auto& v : r.views) EXPECT_NEAR(std::hypot(v.direction[0], v.direction[1], v.direction[2]), 1.0, 1e-12);
}

TEST(LodEvaluation, ABlobScoresLowerOnCoverageErrorThanOnF1) {
  // A closed box around the crown "fills the gaps": F1 stays moderate, coverage error is large.
  Mesh tree = make_sample("tree");
  Bounds b = bounds(tree);
  Mesh blob = make_box({float(b.min[0]), float(b.min[1]), float(b.min[2])}, {float(b.max[0]), float(b.max[1]), float(b.max[2])});
  SilhouetteOptions o;
  o.resolution = 128;
  o.coverage_resolution = 64;
  o.min_geodesic_distance = 0.6;
  SilhouetteReport r = evaluate_silhouettes(tree, blob, o);
  EXPECT_GT(r.recall.min, 0.99);  // the blob covers everything
  EXPECT_LT(r.precision.mean, 0.8);
  EXPECT_GT(r.coverage_error.mean, 0.4);
  SilhouetteReport close = evaluate_close_up(tree, blob, o);
  EXPECT_FALSE(close.views.empty());
  EXPECT_LT(close.f1.mean, r.f1.mean + 0.2);
}

TEST(LodEvaluation, HemisphereViewsLookFromAbove) {
  SilhouetteOptions o;
  o.resolution = 32;
  o.coverage_resolution = 16;
  o.upper_hemisphere = true;
  o.min_geodesic_distance = 0.4;
  Mesh t = make_sample("torus");
  SilhouetteReport r = evaluate_silhouettes(t, t, o);
  for (const auto& v : r.views) EXPECT_GE(v.direction[1], 0.0);
}

TEST(LodEvaluation, QuartilesInterpolateLinearly) {
  Distribution d = summarize({4, 1, 3, 2, 5});
  EXPECT_DOUBLE_EQ(d.mean, 3);
  EXPECT_DOUBLE_EQ(d.min, 1);
  EXPECT_DOUBLE_EQ(d.q1, 2);
  EXPECT_DOUBLE_EQ(d.median, 3);
  EXPECT_DOUBLE_EQ(d.q3, 4);
  EXPECT_DOUBLE_EQ(d.max, 5);
  Distribution e = summarize({0, 1});
  EXPECT_DOUBLE_EQ(e.q1, 0.25);
}

TEST(LodEvaluation, RejectsEmptyReferenceAndAbsurdOptions) {
  Mesh empty;
  EXPECT_THROW(evaluate_silhouettes(empty, empty), Error);
  SilhouetteOptions o;
  o.resolution = 1;
  EXPECT_THROW(evaluate_silhouettes(make_sample("torus"), make_sample("torus"), o), Error);
  SilhouetteOptions far;
  EXPECT_THROW(evaluate_close_up(make_sample("torus"), make_sample("torus"), far, 0.5), Error);
}
