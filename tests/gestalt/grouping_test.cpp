#include "formwerk/gestalt/grouping.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"
#include "formwerk/core/samples.h"

using namespace formwerk;
using namespace formwerk::gestalt;

namespace {

// A small facade: a 4 x 3 grid of windows (pitch 2 x 3), three doors in a row below them and a wall
// slab behind. Elements: 0-11 windows (row-major), 12-14 doors, 15 wall.
Mesh facade() {
  Mesh s;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      append(s, make_box({float(2 * c), float(4 + 3 * r), 0}, {float(2 * c + 1), float(4 + 3 * r + 1.5), 0.2f}));
  for (int d = 0; d < 3; ++d) append(s, make_box({float(0.5 + 2.4 * d), 0, 0}, {float(1.7 + 2.4 * d), 2.6f, 0.3f}));
  append(s, make_box({-1, -0.5f, -0.4f}, {8, 13, -0.2f}));
  return s;
}

bool contains(const std::vector<uint32_t>& v, uint32_t x) { return std::find(v.begin(), v.end(), x) != v.end(); }

}  // namespace

TEST(GestaltCandidates, EachGroupTypeIsFoundOnAFacade) {
  const Mesh s = facade();
  const std::vector<Element> el = scene_elements(s);
  ASSERT_EQ(el.size(), 16u);
  const ProximityGraph g = proximity_graph(el);
  const std::vector<Candidate> c = candidate_groups(el, g);
  bool window_row = false, window_column = false, all_windows_similar = false, doors_similar = false, doors_row = false,
       proximity = false;
  for (const Candidate& k : c) {
    const auto& m = k.members;
    if (k.type == GroupType::regularity) {
      EXPECT_EQ(k.path.size(), m.size());
      EXPECT_EQ(k.ideal.size(), m.size());
      if (m == std::vector<uint32_t>{0, 1, 2, 3} || m == std::vector<uint32_t>{4, 5, 6, 7}) {
        window_row = true;
        EXPECT_NEAR(k.mean_step, 2.0, 1e-4);
        EXPECT_NEAR(k.mean_turn, 0.0, 1e-4);
        EXPECT_NEAR(k.label_cost, 0.0, 1e-9);  // perfectly regular
      }
      if (m == std::vector<uint32_t>{1, 5, 9}) window_column = true;
      if (m == std::vector<uint32_t>{12, 13, 14}) doors_row = true;
      for (uint32_t x : m) EXPECT_NE(x, 15u);  // the wall is like nothing else
    }
    if (k.type == GroupType::similarity) {
      if (m.size() == 12 && m.back() == 11) all_windows_similar = true;
      if (m == std::vector<uint32_t>{12, 13, 14}) doors_similar = true;
      // A similarity group with the members of a regular path is left out: the path says more.
      for (const Candidate& r : c) EXPECT_FALSE(r.type == GroupType::regularity && r.members == m);
    }
    if (k.type == GroupType::proximity) proximity = true;
  }
  EXPECT_TRUE(window_row);
  EXPECT_TRUE(window_column);
  EXPECT_TRUE(all_windows_similar);
  EXPECT_FALSE(doors_similar);  // the three doors are a regular row instead
  EXPECT_TRUE(doors_row);
  EXPECT_TRUE(proximity);
}

TEST(GestaltGrouping, FacadeConjoinsIntoWindowAndDoorGroups) {
  const GroupingResult r = group_elements(facade());
  ASSERT_EQ(r.label.size(), 16u);
  // Every element in exactly one group.
  std::vector<int> seen(16, 0);
  for (const Group& g : r.groups)
    for (uint32_t m : g.members) ++seen[m];
  for (int s : seen) EXPECT_EQ(s, 1);
  // Windows and doors never share a group; the doors are one group; the windows are grouped (no
  // window left alone) and the wall stays alone.
  for (const Group& g : r.groups) {
    const bool has_window = std::any_of(g.members.begin(), g.members.end(), [](uint32_t m) { return m < 12; });
    const bool has_door = std::any_of(g.members.begin(), g.members.end(), [](uint32_t m) { return m >= 12 && m < 15; });
    EXPECT_FALSE(has_window && has_door);
    if (has_door) {
      EXPECT_EQ(g.members, (std::vector<uint32_t>{12, 13, 14}));
    }
    if (has_window) {
      EXPECT_GE(g.members.size(), 3u);
    }
    if (contains(g.members, 15)) {
      EXPECT_EQ(g.members.size(), 1u);
    }
  }
  EXPECT_DOUBLE_EQ(r.energy, labeling_energy(grouping_problem(r.elements, r.graph, r.candidates, GroupingOptions{}, r.element_visibility), [&] {
    std::vector<uint32_t> f(16);
    for (size_t p = 0; p < 16; ++p) f[p] = r.label[p] < 0 ? uint32_t(r.candidates.size()) : uint32_t(r.label[p]);
    return f;
  }()));
  // The JSON of the CLI.
  const nlohmann::json j = nlohmann::json::parse(grouping_json(r));
  EXPECT_EQ(j["elements"].size(), 16u);
  EXPECT_EQ(j["groups"].size(), r.groups.size());
  EXPECT_EQ(j["candidates"].size(), r.candidates.size());
  EXPECT_TRUE(j["energy"].is_number());
}

TEST(GestaltGrouping, DeterministicAndRejectsAbsurdOptions) {
  const Mesh s = facade();
  const GroupingResult a = group_elements(s), b = group_elements(s);
  EXPECT_EQ(a.label, b.label);
  EXPECT_EQ(a.energy, b.energy);
  GroupingOptions bad;
  bad.ungrouped_cost = 0;
  EXPECT_THROW(group_elements(s, bad), Error);
  bad = {};
  bad.candidates.similarity_threshold = 2;
  EXPECT_THROW(group_elements(s, bad), Error);
  bad = {};
  bad.restarts = 0;
  EXPECT_THROW(group_elements(s, bad), Error);
  EXPECT_THROW(group_elements(Mesh{}), Error);
  bad = {};
  bad.max_elements = 10;  // the facade has 16
  EXPECT_THROW(group_elements(s, bad), Error);
}

namespace {
// Fig. 5.7: a 4 x 4 x 4 grid of cubes (pitch 2) enclosed by thin walls on every side but the front
// (+z). Elements 0-63 are the cubes, index = (i * 4 + j) * 4 + k with k along z; 64-68 the walls.
Mesh enclosed_grid() {
  Mesh s;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) append(s, make_box({float(2 * i), float(2 * j), float(2 * k)}, {float(2 * i + 1), float(2 * j + 1), float(2 * k + 1)}));
  append(s, make_box({-1.2f, -1.2f, -1.2f}, {-1, 8.2f, 8}));    // x min
  append(s, make_box({8, -1.2f, -1.2f}, {8.2f, 8.2f, 8}));       // x max
  append(s, make_box({-1.2f, -1.2f, -1.2f}, {8.2f, -1, 8}));    // y min
  append(s, make_box({-1.2f, 8, -1.2f}, {8.2f, 8.2f, 8}));       // y max
  append(s, make_box({-1.2f, -1.2f, -1.2f}, {8.2f, 8.2f, -1}));  // back (z min)
  return s;
}
Candidate layer(int k) {
  Candidate c;
  c.type = GroupType::proximity;
  for (uint32_t i = 0; i < 4; ++i)
    for (uint32_t j = 0; j < 4; ++j) c.members.push_back((i * 4 + j) * 4 + uint32_t(k));
  return c;
}
}  // namespace

TEST(GestaltVisibility, TheOpenFaceOfAnEnclosedGridDominates) {
  const Mesh s = enclosed_grid();
  const std::vector<Element> el = scene_elements(s);
  ASSERT_EQ(el.size(), 69u);
  const std::vector<Candidate> layers{layer(3), layer(1)};  // the open front layer, an inner one
  const Visibility v = measure_visibility(s, el, layers);
  ASSERT_EQ(v.element.size(), 69u);
  ASSERT_EQ(v.dominance.size(), 2u);
  EXPECT_GT(v.dominance[0], 2 * v.dominance[1]) << v.dominance[0] << " vs " << v.dominance[1];
  EXPECT_GT(v.dominance[0], 0.05);
  // A front cube in the middle is seen from the open side; a cube inside hardly at all.
  const uint32_t front = (1 * 4 + 1) * 4 + 3, inner = (1 * 4 + 1) * 4 + 1;
  EXPECT_GT(v.element[front], v.element[inner] + 0.1);
  for (double a : v.element) {
    EXPECT_GE(a, 0.0);
    EXPECT_LE(a, 1.0);
  }
  // An isolated element is fully visible (nothing else occludes it), and a lone group dominates.
  Mesh one;
  append(one, make_box({0, 0, 0}, {1, 1, 1}));
  append(one, make_box({3, 0, 0}, {4, 1, 1}));
  const std::vector<Element> two = scene_elements(one);
  Candidate both;
  both.members = {0, 1};
  const Visibility w = measure_visibility(one, two, {both});
  EXPECT_GT(w.element[0], 0.9);
  EXPECT_GT(w.dominance[0], 0.8);
  VisibilityOptions bad;
  bad.views = 0;
  EXPECT_THROW(measure_visibility(one, two, {both}, bad), Error);
}

TEST(GestaltGrouping, TriangleGroupsColourEveryElementsTriangles) {
  const Mesh s = facade();
  const GroupingResult r = group_elements(s);
  const std::vector<int32_t> tg = triangle_groups(r, s.triangle_count());
  ASSERT_EQ(tg.size(), s.triangle_count());
  for (size_t g = 0; g < r.groups.size(); ++g)
    for (uint32_t e : r.groups[g].members)
      for (uint32_t t : r.elements[e].triangles) EXPECT_EQ(tg[t], int32_t(g));
  for (int32_t x : tg) EXPECT_GE(x, 0);  // every box triangle has area
  EXPECT_THROW(triangle_groups(r, 3), Error);
}
