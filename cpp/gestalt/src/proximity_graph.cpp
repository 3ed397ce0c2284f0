#include "formwerk/gestalt/proximity_graph.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "formwerk/core/error.h"
#include "formwerk/core/parallel.h"

namespace formwerk::gestalt {

namespace {
double box_gap(const Bounds& a, const Bounds& b) {
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max({0.0, a.min[k] - b.max[k], b.min[k] - a.max[k]});
    s += d * d;
  }
  return std::sqrt(s);
}
}  // namespace

ProximityGraph proximity_graph(const std::vector<Element>& el, const ProximityOptions& o) {
  if (o.neighbours < 1 || o.neighbours > 64) throw Error("neighbours must be between 1 and 64 per element");
  const size_t n = el.size(), k = size_t(o.neighbours);
  // Per element: candidates by box gap (a box gap is a lower bound of the sample gap), then the k
  // nearest by sample gap. A candidate whose box gap exceeds the k-th best sample gap found cannot
  // enter, so candidates are taken in box-gap order until that bound passes.
  std::vector<std::vector<std::pair<double, uint32_t>>> nearest(n);
  parallel_for(n, [&](size_t i) {
    std::vector<std::pair<double, uint32_t>> by_box;
    by_box.reserve(n);
    for (size_t j = 0; j < n; ++j)
      if (j != i) by_box.emplace_back(box_gap(el[i].bounds, el[j].bounds), uint32_t(j));
    // Only the nearest boxes are usually needed: sort a prefix, and the rest only if the bound
    // has not passed by then.
    const size_t prefix = std::min(by_box.size(), 16 * k + 16);
    if (prefix < by_box.size()) std::nth_element(by_box.begin(), by_box.begin() + long(prefix), by_box.end());
    std::sort(by_box.begin(), by_box.begin() + long(prefix));
    std::vector<std::pair<double, uint32_t>> best;  // (sample gap, j), at most k, sorted
    for (size_t q = 0; q < by_box.size(); ++q) {
      if (q == prefix) std::sort(by_box.begin() + long(prefix), by_box.end());
      const auto [bg, j] = by_box[q];
      if (best.size() == k && bg > best.back().first) break;
      const double g = sample_gap(el[i], el[j]);
      best.emplace_back(g, j);
      std::sort(best.begin(), best.end());
      if (best.size() > k) best.pop_back();
    }
    nearest[i] = std::move(best);
  });
  std::map<std::pair<uint32_t, uint32_t>, double> pairs;  // -> gap
  for (size_t i = 0; i < n; ++i)
    for (const auto& [g, j] : nearest[i]) pairs.emplace(std::make_pair(std::min(uint32_t(i), j), std::max(uint32_t(i), j)), g);
  ProximityGraph graph;
  graph.edges.reserve(pairs.size());
  for (const auto& [ab, g] : pairs) {
    ProximityEdge e;
    e.a = ab.first;
    e.b = ab.second;
    e.gap = g;
    double l2 = 0;
    for (int c = 0; c < 3; ++c) l2 += (el[e.a].centroid[c] - el[e.b].centroid[c]) * (el[e.a].centroid[c] - el[e.b].centroid[c]);
    e.length = std::sqrt(l2);
    graph.edges.push_back(e);
  }
  parallel_for(graph.edges.size(), [&](size_t i) { graph.edges[i].hausdorff = hausdorff_distance(el[graph.edges[i].a], el[graph.edges[i].b]); });
  graph.incident.assign(n, {});
  for (size_t i = 0; i < graph.edges.size(); ++i) {
    graph.incident[graph.edges[i].a].push_back(uint32_t(i));
    graph.incident[graph.edges[i].b].push_back(uint32_t(i));
  }
  return graph;
}

}  // namespace formwerk::gestalt
