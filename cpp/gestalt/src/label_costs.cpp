// Alpha-expansion with label costs (Delong et al., IJCV 2012). An expansion move on label a is a
// binary problem over the sites that may switch to a (x_p = 1: p takes a). Its terms:
// - data: (D_p(f_p), D_p(a));
// - Potts pairs: both free -> (w [f_p != f_q], w, w, 0); one free -> a unary term; none -> constant;
// - a label l != a in use, all of whose sites are free, vanishes only if all switch:
//   h_l (1 - prod x_p) = min_z [ h_l (1 - z) + sum_p h_l z (1 - x_p) ];
// - label a, unused so far, appears if any site switches: min_y [ h_a y + sum_p h_a (1 - y) x_p ].
// All pairwise terms are submodular, so the move is one s-t minimum cut (Kolmogorov and Zabih's
// construction), solved with Boost.Graph's Boykov-Kolmogorov max-flow.
#include "formwerk/gestalt/label_costs.h"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <cmath>
#include <string>

#include "formwerk/core/error.h"

namespace formwerk::gestalt {

namespace {

// A pseudo-boolean energy of binary variables with submodular pairwise terms, minimised exactly.
class BinaryEnergy {
 public:
  size_t add_variable() {
    e0_.push_back(0);
    e1_.push_back(0);
    return e0_.size() - 1;
  }
  void add_constant(double c) { constant_ += c; }
  void add_unary(size_t i, double if0, double if1) {
    e0_[i] += if0;
    e1_[i] += if1;
  }
  // E(x_i, x_j) with A = E(0,0), B = E(0,1), C = E(1,0), D = E(1,1); needs B + C >= A + D.
  // E = A + (C - A) x_i + (D - C) x_j + (B + C - A - D) (1 - x_i) x_j.
  void add_pairwise(size_t i, size_t j, double A, double B, double C, double D) {
    constant_ += A;
    e1_[i] += C - A;
    e1_[j] += D - C;
    const double w = B + C - A - D;
    if (w < -1e-12 * std::max({1.0, std::fabs(B), std::fabs(C)})) throw Error("internal: a non-submodular term in an expansion move");
    if (w > 0) edges_.push_back({i, j, w});
  }

  // Minimum energy; x[i] = 1 where variable i is on the sink side.
  double minimize(std::vector<uint8_t>& x) const {
    using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
    using Graph = boost::adjacency_list<
        boost::vecS, boost::vecS, boost::directedS,
        boost::property<boost::vertex_index_t, long,
                        boost::property<boost::vertex_color_t, boost::default_color_type,
                                        boost::property<boost::vertex_distance_t, long,
                                                        boost::property<boost::vertex_predecessor_t, Traits::edge_descriptor>>>>,
        boost::property<boost::edge_capacity_t, double,
                        boost::property<boost::edge_residual_capacity_t, double,
                                        boost::property<boost::edge_reverse_t, Traits::edge_descriptor>>>>;
    const size_t n = e0_.size();
    Graph g(n + 2);
    const size_t s = n, t = n + 1;
    auto capacity = boost::get(boost::edge_capacity, g);
    auto reverse = boost::get(boost::edge_reverse, g);
    auto link = [&](size_t a, size_t b, double cap_ab, double cap_ba) {
      const auto e = boost::add_edge(a, b, g).first;
      const auto r = boost::add_edge(b, a, g).first;
      capacity[e] = cap_ab;
      capacity[r] = cap_ba;
      reverse[e] = r;
      reverse[r] = e;
    };
    double constant = constant_;
    for (size_t i = 0; i < n; ++i) {
      // x_i = 1 (sink side) pays e1: the edge s -> i is cut; x_i = 0 pays e0: i -> t is cut.
      const double m = std::min(e0_[i], e1_[i]);
      constant += m;
      if (e1_[i] > m) link(s, i, e1_[i] - m, 0);
      if (e0_[i] > m) link(i, t, e0_[i] - m, 0);
    }
    for (const auto& e : edges_) link(e.i, e.j, e.w, 0);
    const double flow = boost::boykov_kolmogorov_max_flow(g, s, t);
    auto color = boost::get(boost::vertex_color, g);
    x.assign(n, 0);
    for (size_t i = 0; i < n; ++i) x[i] = color[i] != boost::black_color;  // black = source tree
    return constant + flow;
  }

 private:
  struct Edge {
    size_t i, j;
    double w;
  };
  std::vector<double> e0_, e1_;
  std::vector<Edge> edges_;
  double constant_ = 0;
};

void check_problem(const LabelingProblem& pr) {
  if (pr.labels == 0 && pr.sites > 0) throw Error("a labeling problem needs at least one label");
  if (pr.data.size() != pr.sites * pr.labels) throw Error("data costs must hold sites x labels values");
  if (!pr.label_cost.empty() && pr.label_cost.size() != pr.labels) throw Error("label costs must hold one value per label");
  for (double d : pr.data)
    if (!(d >= 0)) throw Error("data costs must be >= 0 (or +infinity for a forbidden label)");
  for (double h : pr.label_cost)
    if (!(h >= 0) || !std::isfinite(h)) throw Error("label costs must be finite and >= 0");
  for (const auto& e : pr.pairs) {
    if (e.p >= pr.sites || e.q >= pr.sites) throw Error("a smoothness pair refers to a site out of range");
    if (!(e.weight >= 0) || !std::isfinite(e.weight)) throw Error("smoothness weights must be finite and >= 0");
  }
  for (size_t p = 0; p < pr.sites; ++p) {
    bool any = false;
    for (size_t l = 0; l < pr.labels && !any; ++l) any = std::isfinite(pr.cost(p, l));
    if (!any) throw Error("site " + std::to_string(p) + " has no allowed label");
  }
}

double label_cost_of(const LabelingProblem& pr, size_t l) { return pr.label_cost.empty() ? 0.0 : pr.label_cost[l]; }

}  // namespace

double labeling_energy(const LabelingProblem& pr, const std::vector<uint32_t>& f) {
  if (f.size() != pr.sites) throw Error("a labeling needs one label per site");
  double e = 0;
  std::vector<uint8_t> used(pr.labels, 0);
  for (size_t p = 0; p < pr.sites; ++p) {
    if (f[p] >= pr.labels) throw Error("a label is out of range");
    e += pr.cost(p, f[p]);
    used[f[p]] = 1;
  }
  for (const auto& pair : pr.pairs)
    if (f[pair.p] != f[pair.q]) e += pair.weight;
  for (size_t l = 0; l < pr.labels; ++l)
    if (used[l]) e += label_cost_of(pr, l);
  return e;
}

Labeling expand_labels(const LabelingProblem& pr, const ExpansionOptions& o) {
  check_problem(pr);
  if (o.max_cycles < 1) throw Error("the expansion needs at least one cycle");
  Labeling out;
  std::vector<uint32_t>& f = out.label;
  if (!o.initial.empty()) {
    if (o.initial.size() != pr.sites) throw Error("the initial labeling needs one label per site");
    f = o.initial;
    for (size_t p = 0; p < pr.sites; ++p)
      if (f[p] >= pr.labels || !std::isfinite(pr.cost(p, f[p]))) throw Error("the initial labeling uses a forbidden label");
  } else {
    f.resize(pr.sites);
    for (size_t p = 0; p < pr.sites; ++p) {
      size_t best = 0;
      for (size_t l = 1; l < pr.labels; ++l)
        if (pr.cost(p, l) < pr.cost(p, best)) best = l;
      f[p] = uint32_t(best);
    }
  }
  double energy = labeling_energy(pr, f);

  std::vector<uint32_t> var(pr.sites);
  std::vector<uint8_t> x;
  std::vector<uint32_t> moved;
  for (int cycle = 0; cycle < o.max_cycles; ++cycle) {
    bool improved = false;
    for (uint32_t a = 0; a < pr.labels; ++a) {
      BinaryEnergy be;
      constexpr uint32_t kFixed = UINT32_MAX;
      size_t free_count = 0;
      std::vector<uint8_t> used(pr.labels, 0), pinned(pr.labels, 0);  // pinned: a site with it cannot switch
      for (size_t p = 0; p < pr.sites; ++p) {
        used[f[p]] = 1;
        const bool free = f[p] != a && std::isfinite(pr.cost(p, a));
        if (free) {
          var[p] = uint32_t(be.add_variable());
          be.add_unary(var[p], pr.cost(p, f[p]), pr.cost(p, a));
          ++free_count;
        } else {
          var[p] = kFixed;
          be.add_constant(pr.cost(p, f[p]));
          pinned[f[p]] = 1;
        }
      }
      if (free_count == 0) continue;
      for (const auto& e : pr.pairs) {
        const bool fp = var[e.p] != kFixed, fq = var[e.q] != kFixed;
        const double differ = f[e.p] != f[e.q] ? e.weight : 0.0;
        if (fp && fq) {
          be.add_pairwise(var[e.p], var[e.q], differ, e.weight, e.weight, 0);
        } else if (fp) {
          be.add_unary(var[e.p], differ, a != f[e.q] ? e.weight : 0.0);
        } else if (fq) {
          be.add_unary(var[e.q], differ, a != f[e.p] ? e.weight : 0.0);
        } else {
          be.add_constant(differ);
        }
      }
      for (uint32_t l = 0; l < pr.labels; ++l) {
        const double h = label_cost_of(pr, l);
        if (l == a) {
          if (used[a]) {
            be.add_constant(h);
          } else if (h > 0) {
            const size_t y = be.add_variable();
            be.add_unary(y, 0, h);
            for (size_t p = 0; p < pr.sites; ++p)
              if (var[p] != kFixed) be.add_pairwise(y, var[p], 0, h, 0, 0);
          }
        } else if (used[l]) {
          if (pinned[l] || h == 0) {
            be.add_constant(h);
          } else {
            const size_t z = be.add_variable();
            be.add_unary(z, h, 0);
            for (size_t p = 0; p < pr.sites; ++p)
              if (f[p] == l) be.add_pairwise(z, var[p], 0, 0, h, 0);
          }
        }
      }
      const double predicted = be.minimize(x);
      moved.clear();
      for (size_t p = 0; p < pr.sites; ++p)
        if (var[p] != kFixed && x[var[p]]) moved.push_back(uint32_t(p));
      if (moved.empty()) continue;
      std::vector<uint32_t> g = f;
      for (uint32_t p : moved) g[p] = a;
      const double e = labeling_energy(pr, g);
      const double tol = 1e-9 * std::max(1.0, std::fabs(energy));
      // The cut's value is the move's energy; a mismatch would mean a wrong construction.
      if (!(std::fabs(e - predicted) <= tol))
        throw Error("internal: an expansion move's cut value (" + std::to_string(predicted) + ") differs from its energy (" +
                    std::to_string(e) + ")");
      if (e < energy - tol) {
        f = std::move(g);
        energy = e;
        improved = true;
        ++out.moves;
      }
    }
    out.cycles = cycle + 1;
    if (!improved) break;
  }
  out.energy = energy;
  return out;
}

}  // namespace formwerk::gestalt
