#include "formwerk/gestalt/grouping.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"
#include "formwerk/core/rasterizer.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/sphere_sampling.h"
#include "formwerk/gestalt/scenes.h"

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
       proximity = false, grid = false;
  for (const Candidate& k : c) {
    const auto& m = k.members;
    if (is_grid(k)) {
      // The 4 x 3 window grid: one group of two row families, rows of 4 along x (step 2), 3 apart.
      EXPECT_EQ(m, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
      ASSERT_EQ(k.rows.size(), 3u);
      for (size_t r = 0; r < 3; ++r) EXPECT_EQ(k.rows[r].size(), 4u);
      const bool along_x = std::fabs(std::fabs(k.lattice[0][0]) - 2) < 1e-3 && std::fabs(std::fabs(k.lattice[1][1]) - 3) < 1e-3;
      const bool along_y = std::fabs(std::fabs(k.lattice[0][1]) - 3) < 1e-3 && std::fabs(std::fabs(k.lattice[1][0]) - 2) < 1e-3;
      EXPECT_TRUE(along_x || along_y);
      EXPECT_TRUE(k.path.empty());
      ASSERT_EQ(k.ideal.size(), m.size());
      for (uint32_t e : m) {
        const Point3* q = ideal_position(k, e);
        ASSERT_TRUE(q);
        for (int x = 0; x < 3; ++x) EXPECT_NEAR((*q)[size_t(x)], el[e].centroid[size_t(x)], 1e-4);
      }
      EXPECT_FALSE(ideal_position(k, 12));
      EXPECT_NEAR(k.label_cost, 0.0, 1e-9);
      grid = true;
      continue;
    }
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
  EXPECT_FALSE(all_windows_similar);  // the windows are a grid instead
  EXPECT_TRUE(grid);
  // Without grids the windows are one similarity group.
  CandidateOptions no_grids;
  no_grids.min_grid = 0;
  bool similar = false;
  for (const Candidate& k : candidate_groups(el, g, no_grids)) {
    EXPECT_FALSE(is_grid(k));
    similar = similar || (k.type == GroupType::similarity && k.members.size() == 12 && k.members.back() == 11);
  }
  EXPECT_TRUE(similar);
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
      // The windows come out as the grid, one group.
      EXPECT_EQ(g.members.size(), 12u);
      ASSERT_GE(g.candidate, 0);
      EXPECT_TRUE(is_grid(r.candidates[size_t(g.candidate)]));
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
  size_t grids = 0;
  for (const auto& c : j["candidates"])
    if (c.contains("rows")) {
      ++grids;
      EXPECT_EQ(c["type"], "regularity");
      EXPECT_EQ(c["rows"].size(), 3u);
    }
  EXPECT_GE(grids, 1u);
  for (const auto& g : j["groups"])
    if (g["members"].size() == 12u) {
      EXPECT_EQ(g["grid"]["rows"], 3);
      EXPECT_EQ(g["grid"]["columns"], 4);
    }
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

TEST(GestaltVisibility, DominanceFromCoverageTilesMatchesRenderingEachGroupAlone) {
  // The temple: convex walls and plates (tiles from their projected hulls), non-convex columns
  // (shaft and capital: tiles rendered), overlapping in most views. The reference renders every
  // group alone per view and applies Eq. 5.8-5.10 with the meter's own shown and alone pixels.
  const GestaltScene t = gestalt_scene("temple");
  const std::vector<Element> el = scene_elements(t.mesh);
  VisibilityOptions vo;
  vo.views = 12;
  vo.resolution = 128;
  const VisibilityMeter meter(t.mesh, el, vo);
  std::vector<Candidate> cands;
  for (const std::vector<uint32_t>& g : t.truth) {
    Candidate c;
    c.members = g;
    cands.push_back(c);
  }
  Candidate mixed;  // walls, columns and plates together
  mixed.members = {0, 1, 5, 9, 23, 24, 25, 26};
  cands.push_back(mixed);
  const std::vector<double> d = meter.dominance(cands), again = meter.dominance(cands);
  EXPECT_EQ(d, again);  // the tiles are kept
  std::vector<std::array<double, 3>> dirs = poisson_disk_sphere();
  dirs.resize(12);
  const Bounds b = bounds(t.mesh);
  for (size_t c = 0; c < cands.size(); ++c) {
    std::vector<uint32_t> idx;
    for (uint32_t m : cands[c].members)
      for (uint32_t tri : el[m].triangles)
        for (int k = 0; k < 3; ++k) idx.push_back(t.mesh.triangles[3 * size_t(tri) + size_t(k)]);
    const Mesh alone = with_triangles(t.mesh, idx);
    double tau = 0;
    for (size_t v = 0; v < dirs.size(); ++v) {
      RasterOptions ro;
      ro.width = ro.height = 128;
      ro.alpha_test = false;
      ro.coverage_only = true;
      const double area = double(rasterize(alone, Camera::orthographic_fit(b, dirs[v]), ro).covered_pixels());
      double sum = 0, shown = 0;
      for (uint32_t m : cands[c].members) sum += meter.alone_pixels(v, m), shown += meter.shown_pixels(v, m);
      tau += (sum > 0 ? std::min(1.0, area / sum) : 0.0) * (area > 0 ? std::min(1.0, shown / area) : 0.0) / double(dirs.size());
    }
    EXPECT_NEAR(d[c], tau, 0.02) << c;
  }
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
