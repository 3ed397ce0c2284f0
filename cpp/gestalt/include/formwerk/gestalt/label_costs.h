// Multi-label energy minimisation with label costs (thesis Sec. 5.3.2, Eq. 5.4-5.7): alpha-expansion
// extended to label costs after Delong, Osokin, Isack and Boykov ("Fast approximate energy
// minimization with label costs", IJCV 2012), each expansion move one s-t minimum cut
// (Boost.Graph's Boykov-Kolmogorov max-flow).
//
//   E(f) = sum_p D_p(f_p) + sum_(p,q) w_pq [f_p != f_q] + sum_l h_l [label l is used by f]
//
// This is the conjoining step of the Gestalt grouping: sites are elements, labels candidate groups
// (plus "ungrouped"), but the solver knows nothing about geometry.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace formwerk::gestalt {

struct LabelingProblem {
  size_t sites = 0;
  size_t labels = 0;
  // Data costs D_p(l), row-major (sites x labels), each >= 0; +infinity = label l is not allowed at
  // site p. Every site needs at least one finite label.
  std::vector<double> data;
  struct Pair {
    uint32_t p = 0, q = 0;
    double weight = 0;  // Potts smoothness: paid when p and q get different labels, >= 0
  };
  std::vector<Pair> pairs;
  std::vector<double> label_cost;  // h_l per label, >= 0 (empty = all zero)

  static constexpr double kForbidden = std::numeric_limits<double>::infinity();
  double& cost(size_t site, size_t label) { return data[site * labels + label]; }
  double cost(size_t site, size_t label) const { return data[site * labels + label]; }
};

struct ExpansionOptions {
  int max_cycles = 30;  // sweeps over all labels; stops earlier when a sweep improves nothing
  // Start from this labeling (one label per site, each allowed) instead of each site's cheapest
  // label. Empty = cheapest.
  std::vector<uint32_t> initial;
};

struct Labeling {
  std::vector<uint32_t> label;  // per site
  double energy = 0;            // E(f) of `label`
  int cycles = 0;               // sweeps done
  int moves = 0;                // expansion moves that lowered the energy
};

// E(f) for a labeling. Throws formwerk::Error for a labeling of the wrong size or with a label out
// of range; returns +infinity for a forbidden assignment.
double labeling_energy(const LabelingProblem& problem, const std::vector<uint32_t>& labeling);

// Alpha-expansion with label costs. Each accepted move lowers E(f); the minimum-cut value of every
// move is checked against the recomputed energy. Deterministic. Throws formwerk::Error for
// inconsistent sizes, negative or NaN costs, a site without an allowed label, or a bad initial
// labeling.
Labeling expand_labels(const LabelingProblem& problem, const ExpansionOptions& options = {});

}  // namespace formwerk::gestalt
