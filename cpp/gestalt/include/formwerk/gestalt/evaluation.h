// Group accuracy against ground truth (thesis Sec. 5.6, Eq. 5.14): volume-weighted precision and
// recall of shared elements, groups matched one-to-one (Hungarian method).
#pragma once
#include <cstdint>
#include <vector>

namespace formwerk::gestalt {

struct GroupAccuracy {
  // Mean F1 of the truth groups, each against its one-to-one match (0 when unmatched), weighted by
  // the groups' volumes (Eq. 5.14 throughout) - the scene score.
  double truth_f1 = 0;
  double predicted_f1 = 0;      // the same from the predicted side
  double truth_f1_members = 0;  // truth groups weighted by their member count instead of volume
  std::vector<int32_t> match;   // per truth group: the matched predicted group, -1 = none
  std::vector<double> f1;       // per truth group: F1 against its match
};

// groups: lists of element ids; volume: per element. Elements in no group of one side count as
// missing there. Throws formwerk::Error for an element id out of range or a negative volume.
GroupAccuracy group_accuracy(const std::vector<std::vector<uint32_t>>& truth,
                             const std::vector<std::vector<uint32_t>>& predicted, const std::vector<double>& volume);

// Minimum-cost assignment of rows to columns (rectangular allowed): result[row] = column or -1.
// O(n^3) Hungarian method (shortest augmenting paths with potentials).
std::vector<int32_t> min_cost_assignment(const std::vector<std::vector<double>>& cost);

}  // namespace formwerk::gestalt
