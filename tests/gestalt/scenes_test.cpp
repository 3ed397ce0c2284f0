#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/gestalt/evaluation.h"
#include "formwerk/gestalt/grouping.h"
#include "formwerk/gestalt/scenes.h"

using namespace formwerk;
using namespace formwerk::gestalt;

TEST(GestaltEvaluation, AssignmentMatchesBruteForce) {
  Random rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const size_t rows = 1 + trial % 5, cols = 1 + (trial / 5) % 5;
    std::vector<std::vector<double>> c(rows, std::vector<double>(cols));
    for (auto& r : c)
      for (double& x : r) x = std::floor(rng.uniform() * 10);
    const std::vector<int32_t> a = min_cost_assignment(c);
    ASSERT_EQ(a.size(), rows);
    double got = 0;
    std::vector<int> used(cols, 0);
    size_t assigned = 0;
    for (size_t i = 0; i < rows; ++i)
      if (a[i] >= 0) got += c[i][size_t(a[i])], ++used[size_t(a[i])], ++assigned;
    for (int u : used) ASSERT_LE(u, 1);
    ASSERT_EQ(assigned, std::min(rows, cols));
    // Brute force over injective maps of the smaller side.
    double best = 1e300;
    std::vector<size_t> perm(std::max(rows, cols));
    std::iota(perm.begin(), perm.end(), size_t(0));
    do {
      double s = 0;
      if (rows <= cols)
        for (size_t i = 0; i < rows; ++i) s += c[i][perm[i]];
      else
        for (size_t j = 0; j < cols; ++j) s += c[perm[j]][j];
      best = std::min(best, s);
    } while (std::next_permutation(perm.begin(), perm.end()));
    ASSERT_DOUBLE_EQ(got, best) << rows << "x" << cols;
  }
}

TEST(GestaltEvaluation, VolumeWeightedF1OfKnownGroupings) {
  const std::vector<double> vol{1, 1, 1, 1, 4};
  const std::vector<std::vector<uint32_t>> truth{{0, 1, 2, 3}, {4}};
  GroupAccuracy same = group_accuracy(truth, truth, vol);
  EXPECT_DOUBLE_EQ(same.truth_f1, 1.0);
  EXPECT_DOUBLE_EQ(same.predicted_f1, 1.0);
  // The four small ones split in two pairs: the first truth group matches one pair, P = 1, R = 0.5.
  GroupAccuracy split = group_accuracy(truth, {{0, 1}, {2, 3}, {4}}, vol);
  EXPECT_NEAR(split.f1[0], 2 * 0.5 / 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(split.f1[1], 1.0);
  EXPECT_NEAR(split.truth_f1, (4 * (2.0 / 3) + 4 * 1.0) / 8, 1e-12);
  EXPECT_NEAR(split.truth_f1_members, (4 * (2.0 / 3) + 1.0) / 5, 1e-12);
  EXPECT_EQ(split.match[1], 2);
  // Everything in one group: the big element dominates by volume.
  GroupAccuracy one = group_accuracy(truth, {{0, 1, 2, 3, 4}}, vol);
  EXPECT_EQ(one.match[0] + one.match[1], 0 + -1);  // one truth group gets it, the other nothing
  EXPECT_THROW(group_accuracy(truth, {{7}}, vol), Error);
  EXPECT_THROW(group_accuracy(truth, truth, {1, 1, 1, 1, -1}), Error);
}

TEST(GestaltScenes, TruthPartitionsTheElements) {
  for (const std::string& name : gestalt_scene_names()) {
    for (double disturb : {0.0, 0.1}) {
      SceneOptions o;
      o.jitter = disturb / 2;
      o.drop = disturb;
      const GestaltScene s = gestalt_scene(name, o);
      std::vector<int> count(s.mesh.element_names.size(), 0);
      for (const auto& g : s.truth)
        for (uint32_t e : g) ++count.at(e);
      for (int c : count) EXPECT_EQ(c, 1) << name;
      EXPECT_EQ(s.truth.size(), s.truth_names.size());
      EXPECT_GE(s.truth.size(), 3u) << name;
    }
  }
  EXPECT_THROW(gestalt_scene("castle"), Error);
  SceneOptions bad;
  bad.jitter = 0.9;
  EXPECT_THROW(gestalt_scene("facade", bad), Error);
}

namespace {
GroupAccuracy score(const std::string& name, const SceneOptions& so) {
  const GestaltScene s = gestalt_scene(name, so);
  const GroupingResult r = group_elements(s.mesh);
  std::vector<std::vector<uint32_t>> predicted;
  for (const Group& g : r.groups) predicted.push_back(g.members);
  std::vector<double> volume;
  for (const Element& e : r.elements) volume.push_back(e.volume);
  return group_accuracy(s.truth, predicted, volume);
}
}  // namespace

TEST(GestaltScenes, GroupingRecoversTheTruth) {
  SceneOptions disturbed;
  disturbed.jitter = 0.05;
  disturbed.drop = 0.1;
  disturbed.seed = 3;
  for (const std::string name : {"facade", "temple", "spiral_stair", "city", "truss_bridge", "japanese_house"}) {
    EXPECT_GE(score(name, {}).truth_f1, 0.9) << name;
    EXPECT_GE(score(name, disturbed).truth_f1, 0.8) << name << " jittered";
  }
  // The temple: the peristyle, the inner columns and the stylobate plates (stacked, three sizes:
  // a proximity group at a finer scale than the graph's median distance) come out exactly; the
  // cella walls (two shapes that only touch) come out as two pairs.
  const GroupAccuracy t = score("temple", {});
  const GestaltScene s = gestalt_scene("temple");
  for (size_t g = 0; g < s.truth.size(); ++g) {
    if (s.truth_names[g] == "peristyle" || s.truth_names[g] == "inner_columns" || s.truth_names[g] == "stylobate") {
      EXPECT_DOUBLE_EQ(t.f1[g], 1.0) << s.truth_names[g];
    }
  }
  // With the median's scale alone the plates are not found.
  GroupingOptions one_scale;
  one_scale.candidates.proximity_scales = 1;
  const GroupingResult r = group_elements(s.mesh, one_scale);
  const std::vector<uint32_t> plates{0, 1, 2};
  for (const Candidate& c : r.candidates) EXPECT_FALSE(c.type == GroupType::proximity && c.members == plates);
  one_scale.candidates.proximity_scales = 0;
  EXPECT_THROW(group_elements(s.mesh, one_scale), Error);
}
