#include "formwerk/stylize/patterns.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "formwerk/core/aabb_tree.h"
#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/stylize/analysis.h"
#include "formwerk/stylize/segments.h"
#include "formwerk/stylize/stylizer.h"
#include "core/test_util.h"

using namespace formwerk;
using namespace formwerk::stylize;
using formwerk::test::all_triangles;

namespace {


Segment whole_segment(const Mesh& m, const std::string& name) { return make_segment(m, all_triangles(m), name); }

// Every vertex of the parts inside the solid or within `tol` of its surface.
void expect_inside(const Mesh& parts, const Mesh& solid, double tol) {
  const AabbTree tree(solid);
  for (size_t v = 0; v < parts.vertex_count(); ++v) {
    const std::array<double, 3> p{parts.positions[3 * v], parts.positions[3 * v + 1], parts.positions[3 * v + 2]};
    EXPECT_TRUE(tree.inside(p) || tree.closest_point(p).distance <= tol) << v;
  }
}

// Each element of the mesh closed and with volume.
void expect_closed_parts(const Mesh& m) {
  for (uint32_t e = 0; e < m.element_names.size(); ++e) {
    const Mesh part = extract_element(m, e);
    EXPECT_TRUE(validate(part).closed) << m.element_names[e];
    EXPECT_GT(signed_volume(part), 0) << m.element_names[e];
  }
}

// A dumbbell as one welded, closed surface of revolution about y: bulbs of radius 0.5 at y = 0.5
// and 2.5 joined by a neck of radius 0.12.
Mesh dumbbell() {
  const double pi = 3.14159265358979323846;
  auto radius = [&](double y) {
    const double bulb = std::max(0.0, 0.25 - std::min((y - 0.5) * (y - 0.5), (y - 2.5) * (y - 2.5)));
    return std::max(std::sqrt(bulb), (y > 0.45 && y < 2.55) ? 0.12 : 0.0);
  };
  Mesh m;
  const int rings = 120, sides = 32;
  for (int i = 1; i < rings; ++i)
    for (int k = 0; k < sides; ++k) {
      const double y = 3.0 * i / rings, a = 2 * pi * k / sides, r = std::max(radius(y), 0.02);
      m.positions.insert(m.positions.end(), {float(r * std::cos(a)), float(y), float(r * std::sin(a))});
    }
  const uint32_t bottom = uint32_t(m.vertex_count()), top = bottom + 1;
  m.positions.insert(m.positions.end(), {0, 0, 0, 0, 3, 0});
  auto at = [&](int i, int k) { return uint32_t((i - 1) * sides + (k % sides)); };
  for (int k = 0; k < sides; ++k) {
    m.triangles.insert(m.triangles.end(), {bottom, at(1, k), at(1, k + 1)});
    for (int i = 1; i + 1 < rings; ++i)
      m.triangles.insert(m.triangles.end(), {at(i, k), at(i + 1, k), at(i + 1, k + 1), at(i, k), at(i + 1, k + 1), at(i, k + 1)});
    m.triangles.insert(m.triangles.end(), {top, at(rings - 1, k + 1), at(rings - 1, k)});
  }
  return m;
}

}  // namespace

TEST(StylizePatterns, SdfSegmentationSplitsAWeldedMeshIntoItsParts) {
  const Mesh m = dumbbell();
  ASSERT_TRUE(validate(m).closed);
  EXPECT_EQ(model_segments(m).size(), 1u);  // one element, one component
  SegmentOptions o;
  o.sdf_clusters = 3;
  const std::vector<Segment> segs = model_segments(m, o);
  ASSERT_GE(segs.size(), 3u);
  // The segment of the triangle nearest a point on the surface.
  const AabbTree tree(m);
  auto segment_at = [&](std::array<double, 3> p) {
    const uint32_t t = tree.closest_point(p).triangle;
    for (const Segment& s : segs)
      if (std::find(s.triangles.begin(), s.triangles.end(), t) != s.triangles.end()) return int(s.id);
    return -1;
  };
  const int bulb1 = segment_at({0.5, 0.5, 0}), neck = segment_at({0.12, 1.5, 0}), bulb2 = segment_at({0.5, 2.5, 0});
  EXPECT_GE(neck, 0);
  EXPECT_NE(bulb1, neck);
  EXPECT_NE(bulb2, neck);
  size_t triangles = 0;
  for (const Segment& s : segs) {
    triangles += s.triangles.size();
    EXPECT_EQ(s.name.rfind("component_0_part_", 0), 0u) << s.name;
    EXPECT_TRUE(validate(s.solid).closed) << s.name;
    EXPECT_GT(signed_volume(s.solid), 0) << s.name;
  }
  EXPECT_EQ(triangles, m.triangle_count());  // every triangle in exactly one part
  // Deterministic.
  const std::vector<Segment> again = model_segments(m, o);
  ASSERT_EQ(again.size(), segs.size());
  for (size_t i = 0; i < segs.size(); ++i) EXPECT_EQ(again[i].triangles, segs[i].triangles);
  o.sdf_clusters = 99;
  EXPECT_THROW(model_segments(m, o), Error);
}

TEST(StylizePatterns, ParallelPlanesAreSlabsAcrossTheMainAxis) {
  // A tower 1 x 6 x 1: the main axis is y; 6 slabs across it, each 1 x t x 1.
  const Mesh tower = make_box({0, 0, 0}, {1, 6, 1});
  const Segment s = whole_segment(tower, "tower");
  EXPECT_FALSE(s.wrapped);
  const SegmentAnalysis a = analyze_segment(s.solid);
  PatternOptions o;
  o.count = 6;
  o.thickness = 0.02;
  const Mesh out = apply_pattern(s.solid, a, PatternKind::parallel_planes, o, "tower");
  ASSERT_EQ(out.element_names.size(), 6u);
  EXPECT_EQ(out.element_names[0], "tower_parallel_planes_0");
  expect_closed_parts(out);
  expect_inside(out, s.solid, 1e-4);
  const double t = 0.02 * bounds(tower).diagonal();
  for (uint32_t e = 0; e < 6; ++e) {
    const Bounds b = bounds(extract_element(out, e));
    EXPECT_NEAR(b.max[1] - b.min[1], t, 1e-4);
    EXPECT_NEAR(b.max[0] - b.min[0], 1, 1e-4);  // the silhouette is kept
    EXPECT_NEAR(0.5 * (b.min[1] + b.max[1]), 0.5 + e, 1e-3);  // evenly spread, centred
    EXPECT_NEAR(signed_volume(extract_element(out, e)), t, 1e-3);
  }
  // A spacing instead of a count: 6 / 1.5 = 4 slabs.
  o = {};
  o.spacing = 1.5;
  EXPECT_EQ(apply_pattern(s.solid, a, PatternKind::parallel_planes, o).element_names.size(), 4u);
}

TEST(StylizePatterns, CrossedAndOrthogonalPlanesCutAllFamiliesInsideACurvedSolid) {
  const Mesh ball = make_uv_sphere(1, 32, 16);
  const Segment s = whole_segment(ball, "ball");
  const SegmentAnalysis a = analyze_segment(s.solid);
  PatternOptions o;
  o.count = 3;
  const Mesh crossed = apply_pattern(s.solid, a, PatternKind::crossed_planes, o);
  EXPECT_EQ(crossed.element_names.size(), 6u);
  const Mesh three = apply_pattern(s.solid, a, PatternKind::orthogonal_planes, o);
  EXPECT_EQ(three.element_names.size(), 9u);
  expect_closed_parts(three);
  expect_inside(three, s.solid, 1e-4);
  // Turning the families about the main axis changes the second family's slabs, not the first's.
  o.orientation = 0.5;
  const Mesh turned = apply_pattern(s.solid, a, PatternKind::crossed_planes, o);
  EXPECT_NE(bounds(extract_element(turned, 4)).min, bounds(extract_element(crossed, 4)).min);
}

TEST(StylizePatterns, APolygonSoupIsWrappedThenStylized) {
  // A box with one face missing (open) and its triangles unwelded: not a solid until wrapped.
  Mesh soup = make_box({0, 0, 0}, {3, 1, 1});
  soup.triangles.resize(soup.triangles.size() - 6);
  Mesh loose;
  for (size_t t = 0; t < soup.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = soup.triangles[3 * t + size_t(k)];
      loose.positions.insert(loose.positions.end(), {soup.positions[3 * v], soup.positions[3 * v + 1], soup.positions[3 * v + 2]});
      loose.triangles.push_back(uint32_t(loose.triangles.size()));
    }
  }
  // Welded, it is a box with a hole: the hole is filled, and the solid is the box itself.
  const Segment open_box = whole_segment(loose, "open_box");
  EXPECT_FALSE(open_box.wrapped);
  EXPECT_TRUE(validate(open_box.solid).closed);
  EXPECT_NEAR(signed_volume(open_box.solid), 3.0, 1e-4);
  // Its faces pulled a millimetre apart (a soup that does not weld): wrapped.
  for (size_t t = 0; t < loose.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) loose.positions[9 * t + 3 * size_t(k) + t % 3] += 0.001f * float(1 + t % 2);
  const Segment s = whole_segment(loose, "soup");
  EXPECT_TRUE(s.wrapped);
  EXPECT_TRUE(validate(s.solid).closed);
  EXPECT_GT(signed_volume(s.solid), 2.5);
  const Mesh out = apply_pattern(s.solid, analyze_segment(s.solid), PatternKind::parallel_planes);
  EXPECT_GE(out.element_names.size(), 2u);
  expect_closed_parts(out);
}

TEST(StylizePatterns, ASelectionOfSegmentsBecomesOneSegment) {
  // Three boxes in a row, the first two touching: merged, the first two are one segment whose
  // solid is their union's surface, and the third moves up.
  Mesh model = make_box({0, 0, 0}, {1, 1, 1});
  append(model, make_box({1, 0, 0}, {2, 1, 1}));
  append(model, make_box({3, 0, 0}, {4, 1, 1}));
  model.element_names = {"a", "b", "c"};
  model.element_ids.clear();
  for (uint32_t e = 0; e < 3; ++e)
    for (int t = 0; t < 12; ++t) model.element_ids.push_back(e);
  Stylizer st(model);
  ASSERT_EQ(st.segments().size(), 3u);
  EXPECT_EQ(st.analysis(2).best, PrimitiveType::box);
  EXPECT_EQ(st.merge({1, 0}), 0u);
  ASSERT_EQ(st.segments().size(), 2u);
  EXPECT_EQ(st.segments()[0].name, "a+b");
  EXPECT_EQ(st.segments()[0].triangles.size(), 24u);
  EXPECT_EQ(st.segments()[1].name, "c");
  EXPECT_EQ(st.segments()[1].id, 1u);
  EXPECT_TRUE(validate(st.segments()[0].solid).closed);
  // The merged block is twice as long as wide: its main axis is x, and planes cross it.
  const SegmentAnalysis& a = st.analysis(0);
  EXPECT_NEAR(std::fabs(a.pca.axes[0][0]), 1.0, 1e-6);
  const Mesh out = st.apply({{0, PatternKind::parallel_planes, {}}});
  EXPECT_GT(out.element_names.size(), 2u);
  EXPECT_EQ(out.element_names.back(), "c");
  const std::vector<int32_t> ts = st.triangle_segments();
  EXPECT_EQ(ts[0], 0);
  EXPECT_EQ(ts[12], 0);
  EXPECT_EQ(ts[24], 1);
  EXPECT_THROW(st.merge({1}), Error);
  EXPECT_THROW(st.merge({0, 0}), Error);
  EXPECT_THROW(st.merge({0, 5}), Error);
}

TEST(StylizePatterns, SegmentsFollowTheModelsElementsAndBadInputIsRejected) {
  Mesh model = make_box({0, 0, 0}, {1, 1, 1});
  append(model, make_box({2, 0, 0}, {3, 2, 1}));
  const std::vector<Segment> segs = model_segments(model);
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_EQ(segs[1].id, 1u);
  EXPECT_NEAR(signed_volume(segs[1].solid), 2, 1e-5);
  SegmentOptions by_component;
  by_component.connected_components = true;
  EXPECT_EQ(model_segments(model, by_component).size(), 2u);
  EXPECT_THROW(model_segments(Mesh{}), Error);
  EXPECT_THROW(make_segment(model, {}, "none"), Error);
  EXPECT_THROW(make_segment(model, {999}, "outside"), Error);
  const SegmentAnalysis a = analyze_segment(segs[0].solid);
  PatternOptions o;
  o.thickness = 0;
  EXPECT_THROW(apply_pattern(segs[0].solid, a, PatternKind::parallel_planes, o), Error);
  o = {};
  o.spacing = -1;
  EXPECT_THROW(apply_pattern(segs[0].solid, a, PatternKind::parallel_planes, o), Error);
  o = {};
  o.spacing = 1e-4;  // 10,000 slabs
  EXPECT_THROW(apply_pattern(segs[0].solid, a, PatternKind::parallel_planes, o), Error);
  EXPECT_EQ(pattern_from_name("crossed_planes"), PatternKind::crossed_planes);
  EXPECT_THROW(pattern_from_name("zigzag"), Error);
}

TEST(StylizePatterns, AStylizerReplacesTheStyledSegmentsAndKeepsTheRest) {
  Mesh model = make_box({0, 0, 0}, {1, 5, 1});  // a tower
  append(model, make_uv_sphere(0.8f, 24, 12));  // a ball beside it (moved below)
  for (size_t v = 24; v < model.vertex_count(); ++v) model.positions[3 * v] += 4;
  Stylizer st(model);
  ASSERT_EQ(st.segments().size(), 2u);
  const std::vector<int32_t> ts = st.triangle_segments();
  EXPECT_EQ(ts.front(), 0);
  EXPECT_EQ(ts.back(), 1);
  PatternOptions o;
  o.count = 5;
  const Mesh out = st.apply({{0, PatternKind::parallel_planes, o}});
  ASSERT_EQ(out.element_names.size(), 6u);  // 5 slabs + the ball as it was
  EXPECT_EQ(out.element_names.back(), st.segments()[1].name);
  EXPECT_EQ(extract_element(out, 5).triangle_count(), st.segments()[1].triangles.size());
  EXPECT_THROW(st.apply({{0, PatternKind::parallel_planes, o}, {0, PatternKind::crossed_planes, o}}), Error);
  EXPECT_THROW(st.apply({{7, PatternKind::parallel_planes, o}}), Error);
  // Automatic: the tower gets planes, the ball its first suggestion, rings.
  const std::vector<SegmentStyle> a = st.automatic_styles();
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].segment, 0u);
  EXPECT_EQ(a[0].pattern, PatternKind::parallel_planes);
  EXPECT_EQ(a[1].pattern, PatternKind::rings);
  EXPECT_EQ(&st.analysis(0), &st.analysis(0));  // made once
}

TEST(StylizePatterns, TubesRunAlongTheMainAxisAndSpheresAreCutToTheSurface) {
  // A column 1 x 5 x 1: 2 x 2 tubes along y, each cut to the column's length.
  const Mesh column = make_box({0, 0, 0}, {1, 5, 1});
  const Segment s = whole_segment(column, "column");
  const SegmentAnalysis a = analyze_segment(s.solid);
  PatternOptions o;
  o.count = 2;
  o.thickness = 0.03;
  const Mesh tubes = apply_pattern(s.solid, a, PatternKind::tubes, o, "column");
  ASSERT_EQ(tubes.element_names.size(), 4u);
  expect_closed_parts(tubes);
  expect_inside(tubes, s.solid, 1e-4);
  for (uint32_t e = 0; e < 4; ++e) {
    const Bounds b = bounds(extract_element(tubes, e));
    EXPECT_NEAR(b.max[1] - b.min[1], 5, 1e-3);  // the segment cuts the tubes' ends
    EXPECT_NEAR(b.max[0] - b.min[0], 2 * 0.03 * bounds(column).diagonal(), 0.02);
  }
  // Spheres on a 2 x 3 x 2 lattice in a 2 x 3 x 2 box, each 0.9 of the unit spacing across: whole.
  const Mesh block = make_box({0, 0, 0}, {2, 3, 2});
  const Segment b = whole_segment(block, "block");
  const SegmentAnalysis ab = analyze_segment(b.solid);
  o.count = 0;
  o.spacing = 1;
  const Mesh balls = apply_pattern(b.solid, ab, PatternKind::spheres, o);
  ASSERT_EQ(balls.element_names.size(), 12u);
  expect_closed_parts(balls);
  const double whole = signed_volume(make_uv_sphere(0.45f, 24, 12));
  for (uint32_t e = 0; e < balls.element_names.size(); ++e) EXPECT_NEAR(signed_volume(extract_element(balls, e)), whole, 1e-3 * whole);
  // Moved by half a spacing the outer spheres stick out and are cut to caps inside the block.
  Mesh shifted = make_box({0.5f, 0, 0}, {2.5f, 3, 2});
  const Segment c = whole_segment(shifted, "shifted");
  PatternOptions p;
  p.count = 3;
  const Mesh caps = apply_pattern(c.solid, analyze_segment(c.solid), PatternKind::spheres, p);
  expect_closed_parts(caps);
  expect_inside(caps, c.solid, 1e-4);
}

TEST(StylizePatterns, RingsAreHollowBandsAcrossTheMainAxis) {
  // An ellipsoid 3 x 1 x 1 (main axis x): 5 bands of a shell, each around the axis, not through it.
  Mesh egg = make_uv_sphere(1, 48, 24);
  for (size_t v = 0; v < egg.vertex_count(); ++v) egg.positions[3 * v] *= 3;
  const Segment s = whole_segment(egg, "egg");
  const SegmentAnalysis a = analyze_segment(s.solid);
  PatternOptions o;
  o.count = 5;
  const Mesh rings = apply_pattern(s.solid, a, PatternKind::rings, o, "egg");
  ASSERT_EQ(rings.element_names.size(), 5u);
  expect_closed_parts(rings);
  expect_inside(rings, s.solid, 1e-4);
  for (uint32_t e = 0; e < 5; ++e) {
    const Mesh band = extract_element(rings, e);
    const Bounds b = bounds(band);
    const double x = 0.5 * (b.min[0] + b.max[0]);
    EXPECT_FALSE(AabbTree(band).inside({x, 0, 0})) << e;  // hollow: the axis runs through the hole
    EXPECT_GT(b.max[1] - b.min[1], 0.5);                  // but it spans the cross-section
  }
  // Thicker than the segment is wide: a clear error.
  o.thickness = 0.5;
  EXPECT_THROW(apply_pattern(s.solid, a, PatternKind::rings, o), Error);
}
