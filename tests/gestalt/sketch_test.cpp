#include "formwerk/gestalt/sketch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"

using namespace formwerk;
using namespace formwerk::gestalt;

namespace {

constexpr int kW = 800, kH = 600;

// Six windows (1 x 1.5 x 0.2, pitch 2) in front of a wall; elements 0-5 windows, 6 the wall.
Mesh row() {
  Mesh s;
  for (int i = 0; i < 6; ++i) append(s, make_box({float(2 * i), 0, 0}, {float(2 * i + 1), 1.5f, 0.2f}));
  append(s, make_box({-1, -1, -0.5f}, {12, 3, -0.3f}));
  return s;
}

Camera front_camera() {
  Camera c = Camera::look_at({5.5, 1, 30}, {5.5, 1, 0}, {0, 1, 0});
  c.set_perspective(30, double(kW) / kH, 1, 100);
  return c;
}

// World point -> canvas pixel of the sketch.
SketchPoint at(const Camera& c, double x, double y, double z, double t) {
  const std::array<double, 4> p = transform(multiply(c.projection, c.view), {x, y, z, 1});
  return {(p[0] / p[3] + 1) / 2 * kW, (1 - p[1] / p[3]) / 2 * kH, t};
}

// A stroke through world points (on the windows' front plane z = 0.2), densely sampled.
Stroke polyline(const Camera& c, const std::vector<std::array<double, 2>>& pts, double t0, double duration = 0.5) {
  Stroke s;
  const int per = 12;
  for (size_t i = 0; i + 1 < pts.size(); ++i)
    for (int k = 0; k < per; ++k) {
      const double f = double(k) / per, u = (double(i) + f) / double(pts.size() - 1);
      s.points.push_back(at(c, pts[i][0] + f * (pts[i + 1][0] - pts[i][0]), pts[i][1] + f * (pts[i + 1][1] - pts[i][1]), 0.2,
                            t0 + u * duration));
    }
  s.points.push_back(at(c, pts.back()[0], pts.back()[1], 0.2, t0 + duration));
  return s;
}

Sketch sketch_of(std::vector<Stroke> strokes) {
  Sketch s;
  s.camera = front_camera();
  s.width = kW, s.height = kH;
  s.strokes = std::move(strokes);
  return s;
}

Stroke loop_around_row(double t0) {
  return polyline(front_camera(), {{-0.4, -0.4}, {11.4, -0.4}, {11.4, 1.9}, {-0.4, 1.9}, {-0.4, -0.4}}, t0, 1.0);
}

std::vector<Stroke> three_lines(double t0) {
  std::vector<Stroke> out;
  for (double x : {0.5, 4.5, 10.5}) out.push_back(polyline(front_camera(), {{x, 0.2}, {x, 1.3}}, t0)), t0 += 1.5;
  return out;
}

bool is_row(const GroupingResult& g, uint32_t candidate) {
  return g.candidates[candidate].members == std::vector<uint32_t>{0, 1, 2, 3, 4, 5};
}

}  // namespace

TEST(GestaltSketch, StrokeSetsFollowTimeGapsAndProximityAndHaveShapes) {
  const Camera c = front_camera();
  // A line, then 0.2 s later a nearby line continuing it: one set. 2 s later: a new set.
  Sketch s = sketch_of({polyline(c, {{0, 0}, {3, 0}}, 0), polyline(c, {{3.1, 0}, {6, 0}}, 0.7),
                        polyline(c, {{6.1, 0}, {9, 0}}, 3.2)});
  std::vector<StrokeSet> sets = stroke_sets(s);
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0].strokes, (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(sets[0].shape, StrokeShape::line);
  EXPECT_EQ(sets[1].strokes, (std::vector<uint32_t>{2}));
  // Close in time but far apart: separate sets.
  s = sketch_of({polyline(c, {{0, 0}, {1, 0}}, 0), polyline(c, {{8, 0}, {9, 0}}, 0.6)});
  EXPECT_EQ(stroke_sets(s).size(), 2u);
  // Shapes: a loop is closed, a zig-zag and quick hatching are space-filling, a line is a line.
  s = sketch_of({loop_around_row(0)});
  EXPECT_EQ(stroke_sets(s)[0].shape, StrokeShape::closed);
  s = sketch_of({polyline(c, {{0, 0}, {1.5, 1.5}, {3, 0}, {4.5, 1.5}, {6, 0}, {7.5, 1.5}}, 0)});
  EXPECT_EQ(stroke_sets(s)[0].shape, StrokeShape::zigzag);
  s = sketch_of({polyline(c, {{0, 0}, {0, 1.5}}, 0, 0.2), polyline(c, {{0.3, 0}, {0.3, 1.5}}, 0.3, 0.2),
                 polyline(c, {{0.6, 0}, {0.6, 1.5}}, 0.6, 0.2)});
  sets = stroke_sets(s);
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_EQ(sets[0].shape, StrokeShape::zigzag);
  s = sketch_of({polyline(c, {{0, 0}, {5, 0.2}}, 0)});
  EXPECT_EQ(stroke_sets(s)[0].shape, StrokeShape::line);
  SketchOptions bad;
  bad.time_gap = -1;
  EXPECT_THROW(stroke_sets(s, bad), Error);
  EXPECT_THROW(stroke_sets(sketch_of({}), {}), Error);
}

TEST(GestaltSketch, ParsesSketchFilesAndRejectsBadOnes) {
  const Sketch s = parse_sketch(R"({"width": 800, "height": 600,
    "camera": {"eye": [5.5, 1, 30], "target": [5.5, 1, 0], "up": [0, 1, 0], "fov": 30, "near": 1, "far": 100},
    "strokes": [{"points": [[10, 10, 0.0], [20, 10, 0.1]]}, [[30, 30], [40, 40]]]})");
  ASSERT_EQ(s.strokes.size(), 2u);
  EXPECT_EQ(s.width, 800);
  // The camera equals the one built in code.
  const Camera c = front_camera();
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(s.camera.view[size_t(i)], c.view[size_t(i)], 1e-9);
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(s.camera.projection[size_t(i)], c.projection[size_t(i)], 1e-9);
  EXPECT_FALSE(s.camera.orthographic);
  // Points without times start a second after the previous stroke.
  EXPECT_GT(s.strokes[1].points[0].t, 1.0);
  EXPECT_EQ(stroke_sets(s).size(), 2u);
  // A huge stroke is read without quadratic work; absurd sizes are refused.
  Sketch big = s;
  big.strokes.assign(2, Stroke{});
  for (int i = 0; i < 200000; ++i) big.strokes[0].points.push_back({double(i % 800), 10.0, 0.001 * i}), big.strokes[1].points.push_back({double(i % 800), 12.0, 300 + 0.001 * i});
  EXPECT_EQ(stroke_sets(big).size(), 2u);
  big.strokes.assign(10001, Stroke{{{1, 1, 0}}});
  EXPECT_THROW(stroke_sets(big), Error);
  EXPECT_THROW(parse_sketch("{"), Error);
  EXPECT_THROW(parse_sketch(R"({"width": 800, "height": 600, "strokes": []})"), Error);  // no camera
  EXPECT_THROW(parse_sketch(R"({"width": 0, "height": 600, "camera": {"eye": [0,0,1], "target": [0,0,0], "fov": 30}, "strokes": [[[1,1]]]})"), Error);
  EXPECT_THROW(parse_sketch(R"({"width": 8, "height": 6, "camera": {"eye": [0,0,1], "target": [0,0,0], "fov": 30}, "strokes": []})"), Error);
  EXPECT_THROW(parse_sketch(R"({"width": 8, "height": 6, "camera": {"view": [1,2,3], "projection": []}, "strokes": [[[1,1]]]})"), Error);
}

TEST(GestaltSketch, EveryCandidateWinsTheCutWhenTheUserMeansIt) {
  const Mesh s = row();
  const GroupingResult g = group_elements(s);
  ASSERT_GT(g.candidates.size(), 1u);
  for (uint32_t c = 0; c < g.candidates.size(); ++c) {
    const Regrouping r = regroup_with_intent(g, c);
    for (uint32_t m : g.candidates[c].members) EXPECT_EQ(r.label[m], int32_t(c)) << "candidate " << c;
    size_t covered = 0;
    for (const Group& grp : r.groups) covered += grp.members.size();
    EXPECT_EQ(covered, g.elements.size());
  }
  EXPECT_THROW(regroup_with_intent(g, uint32_t(g.candidates.size())), Error);
  EXPECT_THROW(regroup_with_intent(g, 0, {}, 1.5), Error);
}

TEST(GestaltSketch, ClosedStrokeOverTheRowEmbracesIt) {
  const Mesh s = row();
  const GroupingResult g = group_elements(s);
  const Sketch sk = sketch_of({loop_around_row(0)});
  const SketchReading r = read_sketch(s, g, sk);
  EXPECT_EQ(r.op, SketchOperator::embrace);
  ASSERT_FALSE(r.targets.empty());
  EXPECT_TRUE(is_row(g, r.targets[0].candidate));
  EXPECT_GT(r.targets[0].f1, 0.6);  // the loop is drawn loosely around the row
  EXPECT_NEAR(r.targets[0].visible, 1.0, 0.05);
  const std::vector<SketchAbstraction> gallery = abstract_by_sketch(s, g, sk);
  ASSERT_FALSE(gallery.empty());
  EXPECT_EQ(gallery[0].members, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(gallery[0].mesh.element_names.size(), 2u);  // the wall and the hull
  EXPECT_TRUE(validate(gallery[0].mesh).closed);
  for (size_t i = 1; i < gallery.size(); ++i) EXPECT_LE(gallery[i].target.score, gallery[0].target.score);
}

TEST(GestaltSketch, ZigZagOverTheRowEmbracesIt) {
  const Mesh s = row();
  const GroupingResult g = group_elements(s);
  const Sketch sk = sketch_of({polyline(front_camera(), {{0, 0.1}, {1.5, 1.4}, {3, 0.1}, {4.5, 1.4}, {6, 0.1}, {7.5, 1.4}, {9, 0.1}, {11, 1.4}}, 0, 1.5)});
  const SketchReading r = read_sketch(s, g, sk);
  EXPECT_EQ(r.sets[0].shape, StrokeShape::zigzag);
  EXPECT_EQ(r.op, SketchOperator::embrace);
  EXPECT_TRUE(is_row(g, r.targets[0].candidate));
}

TEST(GestaltSketch, SingleStrokesOverTheRowSummarizeItWithOneExemplarPerStrokeSet) {
  const Mesh s = row();
  const GroupingResult g = group_elements(s);
  const Sketch sk = sketch_of(three_lines(0));
  const SketchReading r = read_sketch(s, g, sk);
  ASSERT_EQ(r.sets.size(), 3u);
  EXPECT_EQ(r.op, SketchOperator::summarize);
  ASSERT_FALSE(r.targets.empty());
  EXPECT_TRUE(is_row(g, r.targets[0].candidate));
  EXPECT_EQ(r.targets[0].exemplar_sets, 3u);
  const std::vector<SketchAbstraction> gallery = abstract_by_sketch(s, g, sk);
  EXPECT_EQ(gallery[0].exemplars, 3u);
  EXPECT_EQ(gallery[0].exemplar_scale, 0.0);               // lines: the extent is kept
  EXPECT_EQ(gallery[0].mesh.element_names.size(), 4u);     // the wall and three exemplars
  // Two strokes: two exemplars.
  std::vector<Stroke> two = three_lines(0);
  two.pop_back();
  two[1] = polyline(front_camera(), {{10.5, 0.2}, {10.5, 1.3}}, 1.5);
  EXPECT_EQ(abstract_by_sketch(s, g, sketch_of(two))[0].mesh.element_names.size(), 3u);
}

TEST(GestaltSketch, SmallClosedShapesSketchTheExemplarsSize) {
  const Mesh s = row();
  const GroupingResult g = group_elements(s);
  // Three loops, each 1.5 units wide (windows are 1 wide), over windows 0, 2/3 and 5.
  std::vector<Stroke> loops;
  double t = 0;
  for (double x : {0.75, 5.5, 10.25}) {
    loops.push_back(polyline(front_camera(), {{x - 0.75, 0.1}, {x + 0.75, 0.1}, {x + 0.75, 1.4}, {x - 0.75, 1.4}, {x - 0.75, 0.1}}, t));
    t += 1.5;
  }
  const std::vector<SketchAbstraction> gallery = abstract_by_sketch(s, g, sketch_of(loops));
  EXPECT_EQ(gallery[0].op, SketchOperator::summarize);
  EXPECT_EQ(gallery[0].exemplars, 3u);
  EXPECT_NEAR(gallery[0].exemplar_scale, 1.5, 0.15);
  const std::vector<Element> after = scene_elements(gallery[0].mesh);
  ASSERT_EQ(after.size(), 4u);
  EXPECT_NEAR(after[1].bounds.max[0] - after[1].bounds.min[0], gallery[0].exemplar_scale, 1e-3);
}

TEST(GestaltSketch, ClosedPlusSingleStrokesSubstituteABaseShape) {
  const Mesh s = row();
  const GroupingResult g = group_elements(s);
  std::vector<Stroke> strokes{loop_around_row(0)};
  for (Stroke& k : three_lines(3)) strokes.push_back(k);
  const SketchReading r = read_sketch(s, g, sketch_of(strokes));
  EXPECT_EQ(r.op, SketchOperator::base_shape);
  const std::vector<SketchAbstraction> gallery = abstract_by_sketch(s, g, sketch_of(strokes));
  EXPECT_EQ(gallery[0].members, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  ASSERT_EQ(gallery[0].mesh.element_names.size(), 2u);
  EXPECT_EQ(gallery[0].mesh.element_names[1], "base_shape");
  EXPECT_TRUE(validate(gallery[0].mesh).closed);
  // The plate goes behind the windows as the camera (in front, +z) sees them.
  const std::vector<Element> after = scene_elements(gallery[0].mesh);
  EXPECT_LT(after[1].bounds.min[2], 0.0);
}

TEST(GestaltSketch, AHiddenGroupIsNotTheTarget) {
  // A second row hides behind the wall; a loop drawn where it would show must not select it.
  Mesh s = row();
  for (int i = 0; i < 6; ++i) append(s, make_box({float(2 * i), 1.8f, -2.2f}, {float(2 * i + 1), 2.8f, -2}));
  const GroupingResult g = group_elements(s);
  bool hidden_row = false;
  for (const Candidate& c : g.candidates) hidden_row = hidden_row || c.members == std::vector<uint32_t>{7, 8, 9, 10, 11, 12};
  ASSERT_TRUE(hidden_row);
  const Sketch sk = sketch_of({polyline(front_camera(), {{-0.3, 1.7}, {11.3, 1.7}, {11.3, 2.9}, {-0.3, 2.9}, {-0.3, 1.7}}, 0, 1.0)});
  const std::vector<uint32_t> hidden{7, 8, 9, 10, 11, 12};
  // With the wall, groups that hold visible elements (the wall) may be meant; the hidden row not.
  const SketchReading r = read_sketch(s, g, sk);
  ASSERT_FALSE(r.targets.empty());
  for (const SketchTarget& t : r.targets) EXPECT_NE(g.candidates[t.candidate].members, hidden);
  // Without the wall (the same row, nothing in front of it) the same loop means that row.
  Mesh open;
  for (int i = 0; i < 6; ++i) append(open, make_box({float(2 * i), 0, 0}, {float(2 * i + 1), 1.5f, 0.2f}));
  for (int i = 0; i < 6; ++i) append(open, make_box({float(2 * i), 1.8f, -2.2f}, {float(2 * i + 1), 2.8f, -2}));
  const GroupingResult go = group_elements(open);
  const SketchReading ro = read_sketch(open, go, sk);
  ASSERT_FALSE(ro.targets.empty());
  EXPECT_EQ(go.candidates[ro.targets[0].candidate].members, (std::vector<uint32_t>{6, 7, 8, 9, 10, 11}));
  EXPECT_GT(ro.targets[0].visible, 0.9);
}

TEST(GestaltSketch, ASketchBesideTheModelIsAnError) {
  const Mesh s = row();
  const GroupingResult g = group_elements(s);
  const Sketch sk = sketch_of({polyline(front_camera(), {{30, 20}, {32, 20}, {32, 22}, {30, 22}, {30, 20}}, 0)});
  EXPECT_THROW(read_sketch(s, g, sk), Error);
}
