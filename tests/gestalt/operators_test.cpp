#include "formwerk/gestalt/grouping.h"
#include "formwerk/gestalt/operators.h"
#include "formwerk/gestalt/scenes.h"

#include <gtest/gtest.h>

#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/gestalt/proximity_graph.h"

using namespace formwerk;
using namespace formwerk::gestalt;

namespace {
// Six unit-width windows in a row (pitch 2) in front of a wall; elements 0-5 windows, 6 wall.
Mesh row() {
  Mesh s;
  for (int i = 0; i < 6; ++i) append(s, make_box({float(2 * i), 0, 0}, {float(2 * i + 1), 1.5f, 0.2f}));
  append(s, make_box({-1, -1, -0.5f}, {12, 3, -0.3f}));
  return s;
}
double closed_volume(const Mesh& m, uint32_t element) {
  double v = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    if (m.element_of(t) != element) continue;
    const float* a = &m.positions[3 * m.triangles[3 * t]];
    const float* b = &m.positions[3 * m.triangles[3 * t + 1]];
    const float* c = &m.positions[3 * m.triangles[3 * t + 2]];
    v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
  }
  return v;
}
// Bounds of one element's triangles.
Bounds element_bounds(const Mesh& m, uint32_t element) {
  std::vector<uint32_t> t;
  for (size_t i = 0; i < m.triangle_count(); ++i)
    if (m.element_of(i) == element) t.push_back(uint32_t(i));
  return bounds(m, t);
}
Candidate row_candidate(const std::vector<Element>& el) {
  for (const Candidate& c : candidate_groups(el, proximity_graph(el)))
    if (c.type == GroupType::regularity && c.members == std::vector<uint32_t>{0, 1, 2, 3, 4, 5}) return c;
  ADD_FAILURE() << "no regularity candidate for the row";
  return {};
}
}  // namespace

TEST(GestaltOperators, EmbracingBoxAndHullReplaceTheGroupByOneClosedShape) {
  const Mesh s = row();
  const std::vector<Element> el = scene_elements(s);
  const std::vector<uint32_t> windows{0, 1, 2, 3, 4, 5};
  for (EmbraceShape shape : {EmbraceShape::box, EmbraceShape::convex_hull}) {
    const Mesh out = embrace(s, el, windows, shape);
    check_consistent(out);
    ASSERT_EQ(out.element_names.size(), 2u);  // the wall, then the embracing shape
    EXPECT_EQ(out.element_names[0], el[6].name);
    EXPECT_EQ(out.element_names[1], "embraced");
    EXPECT_NEAR(closed_volume(out, 1), 11 * 1.5 * 0.2, 1e-3);  // outward-facing, closed
    EXPECT_NEAR(closed_volume(out, 0), 13 * 4 * 0.2, 1e-3);    // the wall unchanged
    const Bounds b = element_bounds(out, 1);
    EXPECT_NEAR(b.min[0], 0, 1e-4);
    EXPECT_NEAR(b.max[0], 11, 1e-4);
    EXPECT_TRUE(validate(out).closed);
  }
  EXPECT_THROW(embrace(s, el, {}, EmbraceShape::box), Error);
  EXPECT_THROW(embrace(s, el, {99}, EmbraceShape::box), Error);
}

TEST(GestaltOperators, AGridIsSummarisedRunByRunAlongItsRows) {
  // The built-in facade: a 6 x 4 window grid whose bottom row two doors break.
  const GestaltScene f = gestalt_scene("facade");
  const GroupingResult r = group_elements(f.mesh);
  const Candidate* grid = nullptr;
  for (const Group& g : r.groups)
    if (g.candidate >= 0 && is_grid(r.candidates[size_t(g.candidate)])) grid = &r.candidates[size_t(g.candidate)];
  ASSERT_TRUE(grid);
  EXPECT_EQ(grid->members.size(), 22u);
  ASSERT_EQ(grid->rows.size(), 4u);
  SummarizeOptions o;
  o.count = 3;
  const Mesh out = summarize(f.mesh, r.elements, *grid, o);
  check_consistent(out);
  // Three complete rows of 6 become 3 exemplars each; the bottom row's 4 windows stay.
  EXPECT_EQ(out.element_names.size(), r.elements.size() - 18 + 9);
  size_t summaries = 0, bottom = 0;
  for (const std::string& n : out.element_names) {
    summaries += n.find("_summary_") != std::string::npos;
    bottom += n.rfind("window_0_", 0) == 0 && n.find("_summary_") == std::string::npos;
  }
  EXPECT_EQ(summaries, 9u);
  EXPECT_EQ(bottom, 4u);
  // Each summarised row keeps its extent along x (0 to 11).
  const std::vector<Element> after = scene_elements(out);
  double lo = 1e300, hi = -1e300;
  for (const Element& e : after)
    if (e.name.find("_summary_") != std::string::npos) lo = std::min(lo, e.bounds.min[0]), hi = std::max(hi, e.bounds.max[0]);
  EXPECT_NEAR(lo, 0, 1e-3);
  EXPECT_NEAR(hi, 11, 1e-3);
  // A hole in the middle of each row of 6: the run of 3 before it keeps 2 exemplars (its length
  // - 1 at most), the 2 after it stay.
  Candidate holes = *grid;
  for (auto& row : holes.rows)
    if (row.size() == 6) row.erase(row.begin() + 3);
  EXPECT_EQ(summarize(f.mesh, r.elements, holes, o).element_names.size(), r.elements.size() - 9 + 6);
  // Without a run of 3 the grid cannot be summarised.
  for (auto& row : holes.rows) {
    std::vector<uint32_t> sparse;
    for (size_t i = 0; i < row.size(); i += 2) sparse.push_back(row[i]);
    row = sparse;
  }
  EXPECT_THROW(summarize(f.mesh, r.elements, holes, o), Error);
}

TEST(GestaltOperators, SummarizationKeepsTheRowsExtentWithFewerWiderExemplars) {
  const Mesh s = row();
  const std::vector<Element> el = scene_elements(s);
  const Candidate g = row_candidate(el);
  SummarizeOptions o;
  o.count = 3;
  const Mesh out = summarize(s, el, g, o);
  check_consistent(out);
  ASSERT_EQ(out.element_names.size(), 4u);  // wall + 3 exemplars
  const std::vector<Element> after = scene_elements(out);
  ASSERT_EQ(after.size(), 4u);
  double lo = 1e300, hi = -1e300;
  for (size_t i = 1; i < 4; ++i) {
    EXPECT_TRUE(after[i].closed);
    EXPECT_NEAR(after[i].bounds.max[0] - after[i].bounds.min[0], 2.0, 1e-4);  // 6 / 3 = twice as wide
    EXPECT_NEAR(after[i].bounds.max[1] - after[i].bounds.min[1], 1.5, 1e-4);  // not taller
    lo = std::min(lo, after[i].bounds.min[0]);
    hi = std::max(hi, after[i].bounds.max[0]);
  }
  EXPECT_NEAR(lo, 0, 1e-4);   // the group's extent is kept
  EXPECT_NEAR(hi, 11, 1e-4);
  // A minimum feature size larger than the gaps 3 exemplars leave (2.5) keeps fewer.
  o.min_feature = 3.0;
  EXPECT_EQ(summarize(s, el, g, o).element_names.size(), 3u);  // wall + 2
  o = {};
  o.count = 6;
  EXPECT_THROW(summarize(s, el, g, o), Error);
  Candidate not_regular = g;
  not_regular.type = GroupType::similarity;
  EXPECT_THROW(summarize(s, el, not_regular, {}), Error);
}

TEST(GestaltOperators, AlphaShapeEmbracesTheRowMoreTightlyThanItsHull) {
  const Mesh s = row();
  const std::vector<Element> el = scene_elements(s);
  const std::vector<uint32_t> windows{0, 1, 2, 3, 4, 5};
  const Mesh hull = embrace(s, el, windows, EmbraceShape::convex_hull);
  const Mesh alpha = embrace(s, el, windows, EmbraceShape::alpha_shape);
  check_consistent(alpha);
  ASSERT_EQ(alpha.element_names.size(), 2u);
  EXPECT_TRUE(validate(alpha).closed);
  const double v = closed_volume(alpha, 1);
  EXPECT_GE(v, 6 * 1.5 * 0.2 - 1e-3);                  // holds every window
  EXPECT_LE(v, closed_volume(hull, 1) + 1e-3);         // inside the convex hull
  // An L of cubes: the hull fills the corner between the arms, the alpha shape does not.
  Mesh l;
  for (int i = 0; i < 5; ++i) append(l, make_box({1.5f * float(i), 0, 0}, {1.5f * float(i) + 1, 1, 1}));
  for (int j = 1; j < 5; ++j) append(l, make_box({0, 0, 1.5f * float(j)}, {1, 1, 1.5f * float(j) + 1}));
  const std::vector<Element> lel = scene_elements(l);
  std::vector<uint32_t> all(lel.size());
  for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  const Mesh la = embrace(l, lel, all, EmbraceShape::alpha_shape), lh = embrace(l, lel, all, EmbraceShape::convex_hull);
  EXPECT_TRUE(validate(la).closed);
  EXPECT_GE(closed_volume(la, 0), 9 - 1e-3);
  EXPECT_LT(closed_volume(la, 0), 0.5 * closed_volume(lh, 0));
  EXPECT_THROW(embrace(s, el, windows, EmbraceShape::alpha_shape, "embraced", -1), Error);
}

TEST(GestaltOperators, BaseShapeMergesTheMembersIntoAPlateAsBasRelief) {
  const Mesh s = row();
  const std::vector<Element> el = scene_elements(s);
  const std::vector<uint32_t> windows{0, 1, 2, 3, 4, 5};
  BaseShapeOptions o;
  o.relief = 0.5;
  const Mesh out = substitute_base_shape(s, el, windows, o);
  check_consistent(out);
  ASSERT_EQ(out.element_names.size(), 2u);  // the wall, then the plate with the relief
  EXPECT_EQ(out.element_names[1], "base_shape");
  EXPECT_TRUE(validate(out).closed);        // plate and window shells all closed
  const Bounds b = element_bounds(out, 1);
  // In the windows' plane the plate covers their hull and no more (no margin).
  EXPECT_NEAR(b.min[0], 0, 1e-4);
  EXPECT_NEAR(b.max[0], 11, 1e-4);
  EXPECT_NEAR(b.min[1], 0, 1e-4);
  EXPECT_NEAR(b.max[1], 1.5, 1e-4);
  // Depth: the plate sits behind the windows (towards the wall, which is behind them), its
  // thickness 4% of the smaller in-plane extent; the windows keep half their depth of 0.2.
  EXPECT_NEAR(b.min[2], -0.04 * 1.5, 1e-4);
  EXPECT_NEAR(b.max[2], 0.1, 1e-4);
  // Seen from behind the wall, the plate goes on the other side.
  o.toward_viewer = {0, 0, -1};
  const Bounds back = element_bounds(substitute_base_shape(s, el, windows, o), 1);
  EXPECT_NEAR(back.max[2], 0.2 + 0.04 * 1.5, 1e-4);
  EXPECT_NEAR(back.min[2], 0.1, 1e-4);
  // A margin grows the plate beyond the members' hull, an explicit thickness sets its depth.
  o.margin = 0.5;
  o.thickness = 0.3;
  const Bounds wide = element_bounds(substitute_base_shape(s, el, windows, o), 1);
  EXPECT_NEAR(wide.min[0], -0.5, 1e-4);
  EXPECT_NEAR(wide.max[0], 11.5, 1e-4);
  EXPECT_NEAR(wide.max[1], 2.0, 1e-4);
  EXPECT_NEAR(wide.max[2], 0.2 + 0.3, 1e-4);
  o = {};
  o.relief = 0;
  EXPECT_THROW(substitute_base_shape(s, el, windows, o), Error);
  EXPECT_THROW(substitute_base_shape(s, el, {0}, {}), Error);
}

TEST(GestaltOperators, SummarizationTakesTheExemplarWidthItIsGiven) {
  const Mesh s = row();
  const std::vector<Element> el = scene_elements(s);
  const Candidate g = row_candidate(el);
  SummarizeOptions o;
  o.count = 3;
  o.exemplar_scale = 1.5;
  const std::vector<Element> after = scene_elements(summarize(s, el, g, o));
  ASSERT_EQ(after.size(), 4u);
  double lo = 1e300, hi = -1e300;
  for (size_t i = 1; i < 4; ++i) {
    EXPECT_NEAR(after[i].bounds.max[0] - after[i].bounds.min[0], 1.5, 1e-4);
    lo = std::min(lo, after[i].bounds.min[0]), hi = std::max(hi, after[i].bounds.max[0]);
  }
  EXPECT_NEAR(lo, 0, 1e-4);  // spread over the same extent
  EXPECT_NEAR(hi, 11, 1e-4);
  o.exemplar_scale = 100;
  EXPECT_THROW(summarize(s, el, g, o), Error);
}
