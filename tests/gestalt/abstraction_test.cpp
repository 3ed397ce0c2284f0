#include "formwerk/gestalt/abstraction.h"

#include <gtest/gtest.h>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/gestalt/visibility.h"

using namespace formwerk;
using namespace formwerk::gestalt;

namespace {

// Two rows of eight: cubes in the open (elements 0-7) and tall posts inside a closed hollow shed
// (8-15); the shed's walls are elements 16-21.
Mesh open_and_hidden_rows() {
  Mesh s;
  for (int i = 0; i < 8; ++i) append(s, make_box({float(2 * i), 0, 6}, {float(2 * i + 1), 1, 7}));
  for (int i = 0; i < 8; ++i) append(s, make_box({float(2 * i), 0, 0}, {float(2 * i) + 0.5f, 2, 0.5f}));
  append(s, make_box({-2, -0.5f, -2}, {17, 0, 2.5f}));    // floor
  append(s, make_box({-2, 3, -2}, {17, 3.5f, 2.5f}));     // roof
  append(s, make_box({-2, 0, -2}, {17, 3, -1.5f}));       // back wall
  append(s, make_box({-2, 0, 2}, {17, 3, 2.5f}));         // front wall
  append(s, make_box({-2, 0, -1.5f}, {-1.5f, 3, 2}));     // left wall
  append(s, make_box({16.5f, 0, -1.5f}, {17, 3, 2}));     // right wall
  for (size_t i = 0; i < s.element_names.size(); ++i) s.element_names[i] = "part_" + std::to_string(i);
  return s;
}

std::vector<std::string> names(const std::vector<uint32_t>& ids, const std::vector<Element>& el) {
  std::vector<std::string> out;
  for (uint32_t i : ids) out.push_back(el[i].name);
  return out;
}

}  // namespace

TEST(GestaltDirection, AUserDirectionTurnsTheFacadeGridIntoRowsOrColumns) {
  const Mesh s = make_sample("facade");
  GroupingOptions o;
  auto multi = [&](const GroupingResult& r) {
    std::vector<const Group*> out;
    for (const Group& g : r.groups)
      if (g.members.size() > 1) out.push_back(&g);
    return out;
  };
  const GroupingResult plain = group_elements(s, o);
  ASSERT_EQ(multi(plain).size(), 1u);  // one similarity group of all 24 windows
  EXPECT_EQ(multi(plain)[0]->members.size(), 24u);
  o.preferred_direction = {0, 1, 0};
  const GroupingResult vertical = group_elements(s, o);
  ASSERT_EQ(multi(vertical).size(), 6u);  // six columns of four
  for (const Group* g : multi(vertical)) {
    EXPECT_EQ(g->type, GroupType::regularity);
    EXPECT_EQ(g->members.size(), 4u);
  }
  o.preferred_direction = {2, 0, 0};  // any length
  const GroupingResult horizontal = group_elements(s, o);
  ASSERT_EQ(multi(horizontal).size(), 4u);  // four rows of six
  for (const Group* g : multi(horizontal)) EXPECT_EQ(g->members.size(), 6u);
  o.direction_weight = 1;
  EXPECT_THROW(group_elements(s, o), Error);
}

TEST(GestaltVisibility, ViewDependentVisibilityFollowsTheCamera) {
  const Mesh s = open_and_hidden_rows();
  const std::vector<Element> el = scene_elements(s);
  ASSERT_EQ(el.size(), 22u);
  // From the open side the cubes show and the posts in the shed do not; from inside the shed
  // (between the posts and the front wall, looking at them) the posts show.
  VisibilityOptions o;
  Camera outside = Camera::look_at({8, 1, 20}, {8, 1, 0}, {0, 1, 0});
  outside.set_perspective(75, 1, 0.5, 100);
  o.cameras = {outside};
  const VisibilityMeter a(s, el, o);
  for (int i = 0; i < 8; ++i) EXPECT_GT(a.element_visibility()[size_t(i)], 0.9) << i;
  for (int i = 8; i < 16; ++i) EXPECT_LT(a.element_visibility()[size_t(i)], 0.05) << i;
  Camera inside = Camera::look_at({8, 1.5, 1.9}, {8, 1, 0}, {0, 1, 0});
  inside.set_perspective(140, 1, 0.05, 100);
  o.cameras = {inside};
  const VisibilityMeter b(s, el, o);
  double posts = 0;
  for (int i = 8; i < 16; ++i) posts += b.element_visibility()[size_t(i)] / 8;
  EXPECT_GT(posts, 0.5);
  for (int i = 0; i < 8; ++i) EXPECT_LT(b.element_visibility()[size_t(i)], 0.05) << i;
  // Group dominance from the camera too: the cube row dominates outside, not inside.
  const std::vector<Candidate> rows = [&] {
    Candidate c;
    c.type = GroupType::regularity;
    for (uint32_t i = 0; i < 8; ++i) c.members.push_back(i);
    return std::vector<Candidate>{c};
  }();
  EXPECT_GT(a.dominance(rows)[0], 0.5);
  EXPECT_LT(b.dominance(rows)[0], 0.05);
}

TEST(GestaltAutoAbstraction, AbstractsUntilTheTargetAndHiddenRowsKeepFewerExemplars) {
  const Mesh s = open_and_hidden_rows();
  const std::vector<Element> el = scene_elements(s);
  AutoAbstractionOptions o;
  o.target_elements = 12;
  for (uint32_t i = 0; i < 16; ++i) o.region.push_back(i);  // the two rows, not the shed
  const AutoAbstractionResult r = auto_abstract(s, {}, o);
  check_consistent(r.mesh);
  EXPECT_EQ(r.elements_before, 22u);
  EXPECT_EQ(r.elements_after, r.mesh.element_names.size());
  ASSERT_GE(r.steps.size(), 2u);
  const AbstractionStep* cubes = nullptr;
  const AbstractionStep* posts = nullptr;
  for (const AbstractionStep& st : r.steps) {
    if (st.members == names({0, 1, 2, 3, 4, 5, 6, 7}, el)) cubes = &st;
    if (st.members == names({8, 9, 10, 11, 12, 13, 14, 15}, el)) posts = &st;
    // Nothing outside the region was touched.
    for (const std::string& m : st.members)
      for (uint32_t w = 16; w < 22; ++w) EXPECT_NE(m, el[w].name);
  }
  ASSERT_TRUE(cubes && posts);
  EXPECT_EQ(cubes->op, AbstractionOperator::summarize);
  EXPECT_EQ(posts->op, AbstractionOperator::summarize);
  EXPECT_GT(cubes->visibility, posts->visibility);
  EXPECT_GT(cubes->exemplars, posts->exemplars);  // the hidden row is abstracted more strongly
  for (uint32_t w = 16; w < 22; ++w) {
    bool kept = false;
    for (const std::string& n : r.mesh.element_names) kept = kept || n == el[w].name;
    EXPECT_TRUE(kept) << el[w].name;
  }
  // Without a region everything may go, down to the target.
  o.region.clear();
  o.target_elements = 8;
  const AutoAbstractionResult all = auto_abstract(s, {}, o);
  EXPECT_TRUE(all.reached);
  EXPECT_LE(all.elements_after, 8u);
  EXPECT_GE(all.steps.size(), 3u);
  // Cancelling after the first step keeps one step.
  o.target_elements = 1;
  int calls = 0;
  const AutoAbstractionResult cut = auto_abstract(s, {}, o, [&](int, size_t) { return calls++ < 1; });
  EXPECT_EQ(cut.steps.size(), 1u);
  o.target_elements = 0;
  EXPECT_THROW(auto_abstract(s, {}, o), Error);
  o.target_elements = 5;
  o.region = {99};
  EXPECT_THROW(auto_abstract(s, {}, o), Error);
}

TEST(GestaltAutoAbstraction, ALassoSelectsTheElementsItEncloses) {
  const Mesh s = make_sample("facade");
  const std::vector<Element> el = scene_elements(s);
  Sketch lasso;
  lasso.width = 400, lasso.height = 400;
  lasso.camera = Camera::look_at({3, 2.25, 20}, {3, 2.25, 0}, {0, 1, 0});
  lasso.camera.set_orthographic(-3.5, 3.5, -3.5, 3.5, 1, 50);
  // World x, y -> pixels: 400 / 7 per unit, centred on (3, 2.25).
  auto px = [](double x, double y) { return SketchPoint{(x - 3) * 400 / 7 + 200, 200 - (y - 2.25) * 400 / 7, 0}; };
  Stroke loop;
  for (auto [x, y] : std::vector<std::pair<double, double>>{{0.2, 0.3}, {6, 0.3}, {6, 2.2}, {0.2, 2.2}}) loop.points.push_back(px(x, y));
  lasso.strokes = {loop};
  const std::vector<uint32_t> inside = elements_in_lasso(el, lasso);
  ASSERT_EQ(inside.size(), 12u);  // the two lowest window rows
  for (uint32_t e : inside) EXPECT_TRUE(el[e].name == "window_0_" + el[e].name.substr(9) || el[e].name.rfind("window_1_", 0) == 0) << el[e].name;
  lasso.strokes[0].points.resize(2);
  EXPECT_THROW(elements_in_lasso(el, lasso), Error);
}

TEST(GestaltTools, CutSplitsAGroupAndJoinMakesOneAndBothAreKept) {
  const Mesh s = make_sample("facade");
  GroupingResult r = group_elements(s);
  auto multi = [](const GroupingResult& g) {
    std::vector<size_t> sizes;
    for (const Group& x : g.groups)
      if (x.members.size() > 1) sizes.push_back(x.members.size());
    std::sort(sizes.begin(), sizes.end());
    return sizes;
  };
  ASSERT_EQ(multi(r), (std::vector<size_t>{24}));
  // Front view, 7 units square on 400 px, centred on (3, 2.25).
  Sketch view;
  view.width = view.height = 400;
  view.camera = Camera::look_at({3, 2.25, 20}, {3, 2.25, 0}, {0, 1, 0});
  view.camera.set_orthographic(-3.5, 3.5, -3.5, 3.5, 1, 50);
  auto px = [](double x, double y) { return SketchPoint{(x - 3) * 400 / 7 + 200, 200 - (y - 2.25) * 400 / 7, 0}; };
  // A vertical cut between the third and fourth window columns.
  Sketch cut = view;
  cut.strokes = {Stroke{{px(3.0, -0.2), px(3.0, 4.6)}}};
  EXPECT_EQ(cut_groups(r, cut), 1u);
  EXPECT_EQ(multi(r), (std::vector<size_t>{12, 12}));
  for (const Group& g : r.groups)
    if (g.members.size() == 12) {
      const bool left = r.elements[g.members[0]].centroid[0] < 3.0;
      for (uint32_t m : g.members) EXPECT_EQ(r.elements[m].centroid[0] < 3.0, left);
    }
  // Automatic abstraction starting from the edited grouping works on a half, not the whole grid.
  AutoAbstractionOptions ao;
  ao.target_elements = 25;
  const AutoAbstractionResult half = auto_abstract(s, {}, ao, {}, &r);
  ASSERT_EQ(half.steps.size(), 1u);
  EXPECT_EQ(half.steps[0].members.size(), 12u);
  EXPECT_EQ(half.elements_after, 26u - 12u + 1u);
  // A sketch over the lowest row still makes that row win; the cut halves keep the rest.
  uint32_t row = 0;
  for (uint32_t c = 0; c < r.candidates.size(); ++c)
    if (r.candidates[c].type == GroupType::regularity && r.candidates[c].members.size() == 6 && r.elements[r.candidates[c].members[0]].name == "window_0_0")
      row = c;
  const Regrouping rg = regroup_with_intent(r, row);
  size_t sixes = 0, nines = 0;
  for (const Group& g : rg.groups) sixes += g.members.size() == 6, nines += g.members.size() == 9;
  EXPECT_EQ(sixes, 1u);
  EXPECT_EQ(nines, 2u);  // each half minus its three windows of that row
  // A lasso around the top row joins it into one group; the halves lose those windows.
  Sketch lasso = view;
  lasso.strokes = {Stroke{{px(0.2, 3.3), px(5.9, 3.3), px(5.9, 4.2), px(0.2, 4.2)}}};
  EXPECT_EQ(join_lassoed(r, lasso).size(), 6u);
  EXPECT_EQ(multi(r), (std::vector<size_t>{6, 9, 9}));
  // A cut beside every group cuts nothing; a lasso around one window joins nothing.
  cut.strokes = {Stroke{{px(-2, -0.2), px(-2, 4.6)}}};
  EXPECT_EQ(cut_groups(r, cut), 0u);
  lasso.strokes = {Stroke{{px(0.3, 0.4), px(0.95, 0.4), px(0.95, 1.15), px(0.3, 1.15)}}};
  EXPECT_THROW(join_lassoed(r, lasso), Error);
}
