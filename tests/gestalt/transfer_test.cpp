#include "formwerk/gestalt/transfer.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/gestalt/grouping.h"
#include "formwerk/gestalt/scenes.h"

using namespace formwerk;
using namespace formwerk::gestalt;

namespace {
std::vector<uint32_t> named(const std::vector<Element>& el, const std::string& prefix) {
  std::vector<uint32_t> out;
  for (const Element& e : el)
    if (e.name.rfind(prefix, 0) == 0) out.push_back(e.id);
  return out;
}
}  // namespace

TEST(GestaltTransfer, FindsEveryCopyOfAWindowRowOnTheFacade) {
  const GestaltScene s = gestalt_scene("facade");
  const std::vector<Element> el = scene_elements(s.mesh);
  const ProximityGraph g = proximity_graph(el);
  const std::vector<uint32_t> row2 = named(el, "window_2_");
  ASSERT_EQ(row2.size(), 6u);
  const std::vector<TransferMatch> m = find_transfers(el, g, row2);
  // Rows 1 and 3 are copies; row 0 is broken by the doors; columns run the other way.
  ASSERT_EQ(m.size(), 2u);
  std::vector<std::vector<uint32_t>> sets;
  for (const TransferMatch& x : m) {
    std::vector<uint32_t> k = x.members;
    std::sort(k.begin(), k.end());
    sets.push_back(k);
    EXPECT_LT(x.rms, 1e-3);
  }
  std::sort(sets.begin(), sets.end());
  std::vector<std::vector<uint32_t>> want{named(el, "window_1_"), named(el, "window_3_")};
  std::sort(want.begin(), want.end());
  EXPECT_EQ(sets, want);
  // A single window: every other window is a copy (the doors are not).
  EXPECT_EQ(find_transfers(el, g, {row2[0]}).size(), 21u);
  // Without directions a row also matches a column's worth of windows only if the graph has one:
  // the four-window columns are too short, so still two.
  TransferOptions o;
  o.quantise_directions = false;
  EXPECT_EQ(find_transfers(el, g, row2, o).size(), 2u);
  EXPECT_THROW(find_transfers(el, g, {}), Error);
  EXPECT_THROW(find_transfers(el, g, {999}), Error);
}

TEST(GestaltTransfer, OneAbstractionIsRepeatedOnEveryCopy) {
  const Mesh s = make_sample("facade");
  const GroupingResult r = group_elements(s);
  const std::vector<uint32_t> row = named(r.elements, "window_1_");
  Candidate row_candidate;
  for (const Candidate& c : r.candidates)
    if (c.type == GroupType::regularity && c.members == row) row_candidate = c;
  ASSERT_EQ(row_candidate.members, row);
  OperatorSettings embrace;
  const TransferredAbstraction t = abstract_with_transfer(s, r.elements, r.graph, row_candidate, embrace);
  EXPECT_EQ(t.matches.size(), 3u);                               // the other three rows
  EXPECT_EQ(t.mesh.element_names.size(), 26u - 24u + 4u);          // wall, cornice, four slabs
  EXPECT_TRUE(validate(t.mesh).closed);
  OperatorSettings sum;
  sum.op = AbstractionOperator::summarize;
  sum.summarize.count = 3;
  const TransferredAbstraction u = abstract_with_transfer(s, r.elements, r.graph, row_candidate, sum);
  EXPECT_EQ(u.matches.size(), 3u);
  EXPECT_EQ(u.mesh.element_names.size(), 26u - 24u + 4u * 3u);     // three exemplars per row
}
