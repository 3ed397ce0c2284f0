#include "formwerk/gestalt/label_costs.h"

#include <gtest/gtest.h>

#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/random.h"

using namespace formwerk;
using namespace formwerk::gestalt;

namespace {

// The global minimum by enumerating every labeling.
double brute_force(const LabelingProblem& pr) {
  std::vector<uint32_t> f(pr.sites, 0);
  double best = std::numeric_limits<double>::infinity();
  while (true) {
    best = std::min(best, labeling_energy(pr, f));
    size_t i = 0;
    while (i < pr.sites && ++f[i] == pr.labels) f[i++] = 0;
    if (i == pr.sites) break;
  }
  return best;
}

// Random sites x labels with forbidden entries (each site keeps at least one label), a random
// neighbourhood and label costs large enough to matter.
LabelingProblem random_problem(Random& rng, size_t sites, size_t labels) {
  LabelingProblem pr;
  pr.sites = sites;
  pr.labels = labels;
  pr.data.assign(sites * labels, 0);
  for (size_t p = 0; p < sites; ++p) {
    for (size_t l = 0; l < labels; ++l) pr.cost(p, l) = rng.uniform() < 0.3 ? LabelingProblem::kForbidden : 3 * rng.uniform();
    pr.cost(p, size_t(rng.uniform() * labels) % labels) = 3 * rng.uniform();
  }
  for (size_t p = 0; p < sites; ++p)
    for (size_t q = p + 1; q < sites; ++q)
      if (rng.uniform() < 0.4) pr.pairs.push_back({uint32_t(p), uint32_t(q), 2 * rng.uniform()});
  for (size_t l = 0; l < labels; ++l) pr.label_cost.push_back(4 * rng.uniform());
  return pr;
}

}  // namespace

TEST(GestaltLabelCosts, EnergyCountsDataSmoothnessAndLabelCosts) {
  LabelingProblem pr;
  pr.sites = 3;
  pr.labels = 2;
  pr.data = {1, 2, 3, 4, 5, LabelingProblem::kForbidden};
  pr.pairs = {{0, 1, 10}, {1, 2, 100}};
  pr.label_cost = {1000, 10000};
  EXPECT_DOUBLE_EQ(labeling_energy(pr, {0, 0, 0}), 1 + 3 + 5 + 1000);
  EXPECT_DOUBLE_EQ(labeling_energy(pr, {0, 1, 0}), 1 + 4 + 5 + 10 + 100 + 11000);
  EXPECT_TRUE(std::isinf(labeling_energy(pr, {0, 0, 1})));
  EXPECT_THROW(labeling_energy(pr, {0, 0}), Error);
  EXPECT_THROW(labeling_energy(pr, {0, 0, 2}), Error);
}

TEST(GestaltLabelCosts, MatchesBruteForceOnSmallRandomProblems) {
  // Alpha-expansion with label costs is an approximation (Delong et al. bound it); on small random
  // problems it should nearly always reach the optimum and never be far off.
  Random rng(2012);
  int optimal = 0, total = 0;
  double worst = 1;
  for (int trial = 0; trial < 300; ++trial) {
    const size_t sites = 3 + trial % 5, labels = 2 + trial % 4;  // up to 7 sites, 5 labels
    const LabelingProblem pr = random_problem(rng, sites, labels);
    const Labeling r = expand_labels(pr);
    const double best = brute_force(pr);
    ASSERT_DOUBLE_EQ(r.energy, labeling_energy(pr, r.label));
    ASSERT_GE(r.energy, best - 1e-9);
    for (size_t p = 0; p < sites; ++p) ASSERT_TRUE(std::isfinite(pr.cost(p, r.label[p])));
    optimal += r.energy <= best + 1e-9;
    worst = std::max(worst, r.energy / best);
    ++total;
  }
  EXPECT_GE(optimal, total * 85 / 100) << optimal << " of " << total << " optimal";
  EXPECT_LE(worst, 1.5);
}

TEST(GestaltLabelCosts, LabelCostsMergeSitesIntoFewLabels) {
  // Four sites, each prefers its own label; a shared label fits all of them almost as well, so
  // once label costs count the private labels go: all on the shared one (4 x 0.5 + 10) beats all
  // on one private label (0 + 3 x 1 + 10) and each on its own (4 x 10).
  LabelingProblem pr;
  pr.sites = 4;
  pr.labels = 5;
  pr.data.assign(20, 1.0);
  for (size_t p = 0; p < 4; ++p) pr.cost(p, p) = 0, pr.cost(p, 4) = 0.5;
  pr.label_cost = {10, 10, 10, 10, 10};
  const Labeling r = expand_labels(pr);
  EXPECT_EQ(r.label, (std::vector<uint32_t>{4, 4, 4, 4}));
  EXPECT_DOUBLE_EQ(r.energy, 2 + 10);
  EXPECT_DOUBLE_EQ(r.energy, brute_force(pr));
  // Without label costs every site keeps its own.
  pr.label_cost.clear();
  EXPECT_EQ(expand_labels(pr).label, (std::vector<uint32_t>{0, 1, 2, 3}));
}

TEST(GestaltLabelCosts, SmoothnessPullsNeighboursTogether) {
  // A chain whose ends prefer label 0 and 1; strong smoothness makes one label win everywhere.
  LabelingProblem pr;
  pr.sites = 6;
  pr.labels = 2;
  pr.data = {0, 1, 0, 1, 0, 1, 0.9, 0, 1, 0, 1, 0};
  for (uint32_t p = 0; p + 1 < 6; ++p) pr.pairs.push_back({p, p + 1, 5});
  const Labeling r = expand_labels(pr);
  EXPECT_EQ(r.label, (std::vector<uint32_t>(6, 0)));
  EXPECT_NEAR(r.energy, 2.9, 1e-12);  // data 0 + 0 + 0 + 0.9 + 1 + 1, no cut
  EXPECT_GE(r.cycles, 1);
}

TEST(GestaltLabelCosts, StartsFromAGivenLabelingAndRejectsBadInput) {
  LabelingProblem pr;
  pr.sites = 2;
  pr.labels = 2;
  pr.data = {0, 1, LabelingProblem::kForbidden, 0};
  ExpansionOptions o;
  o.initial = {1, 1};
  EXPECT_EQ(expand_labels(pr, o).label, (std::vector<uint32_t>{0, 1}));
  o.initial = {1, 0};  // site 1 may not take label 0
  EXPECT_THROW(expand_labels(pr, o), Error);
  o.initial = {};
  o.max_cycles = 0;
  EXPECT_THROW(expand_labels(pr, o), Error);
  LabelingProblem bad = pr;
  bad.data[3] = LabelingProblem::kForbidden;  // site 1 has no label left
  EXPECT_THROW(expand_labels(bad), Error);
  bad = pr;
  bad.data[0] = -1;
  EXPECT_THROW(expand_labels(bad), Error);
  bad = pr;
  bad.data[1] = std::nan("");
  EXPECT_THROW(expand_labels(bad), Error);
  bad = pr;
  bad.pairs = {{0, 7, 1}};
  EXPECT_THROW(expand_labels(bad), Error);
  bad = pr;
  bad.label_cost = {1};
  EXPECT_THROW(expand_labels(bad), Error);
  bad = pr;
  bad.data.pop_back();
  EXPECT_THROW(expand_labels(bad), Error);
}

TEST(GestaltLabelCosts, HandlesAThousandSites) {
  // Elements of a large scene: 1,400 sites, 100 candidate groups of about 20 members each plus an
  // "ungrouped" label everyone may take, a sparse neighbourhood.
  Random rng(5);
  LabelingProblem pr;
  pr.sites = 1400;
  pr.labels = 101;
  pr.data.assign(pr.sites * pr.labels, LabelingProblem::kForbidden);
  for (size_t p = 0; p < pr.sites; ++p) pr.cost(p, 100) = 1.0;
  for (size_t l = 0; l < 100; ++l)
    for (int k = 0; k < 20; ++k) pr.cost(size_t(rng.uniform() * double(pr.sites)) % pr.sites, l) = 0.5 * rng.uniform();
  for (uint32_t p = 0; p + 1 < pr.sites; ++p) pr.pairs.push_back({p, p + 1, 0.2 * rng.uniform()});
  pr.label_cost.assign(pr.labels, 2.0);
  const Labeling r = expand_labels(pr);
  EXPECT_DOUBLE_EQ(r.energy, labeling_energy(pr, r.label));
  std::vector<uint32_t> all_ungrouped(pr.sites, 100);
  EXPECT_LT(r.energy, labeling_energy(pr, all_ungrouped));
  EXPECT_GT(r.moves, 0);
}
