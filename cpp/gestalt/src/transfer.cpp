#include "formwerk/gestalt/transfer.h"

#include <Eigen/Geometry>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/vf2_sub_graph_iso.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "formwerk/core/error.h"
#include "formwerk/core/union_find.h"

namespace formwerk::gestalt {

namespace {

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::property<boost::vertex_name_t, int>,
                                    boost::property<boost::edge_name_t, int>>;

// The direction between two centroids in one of 13 orientation-free bins (26 directions of the
// cube's faces, edges and corners, d and -d together), or 0 when directions are not used.
int direction_label(const Point3& a, const Point3& b, bool quantise) {
  if (!quantise) return 0;
  double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(l > 0)) return 0;
  int q[3];
  for (int k = 0; k < 3; ++k) q[k] = d[k] / l > 0.38 ? 1 : (d[k] / l < -0.38 ? -1 : 0);  // cos 67.5 degrees
  for (int k = 0; k < 3; ++k)
    if (q[k] != 0) {
      if (q[k] < 0)
        for (int& x : q) x = -x;
      break;
    }
  return 1 + (q[0] + 1) * 9 + (q[1] + 1) * 3 + (q[2] + 1);
}

// The rigid fit (rotation and translation) of the source centroids onto the match's: RMS residual.
double rigid_rms(const std::vector<Element>& el, const std::vector<uint32_t>& src, const std::vector<uint32_t>& dst) {
  const long n = long(src.size());
  if (n < 2) return 0;
  Eigen::Matrix3Xd a(3, n), b(3, n);
  for (long i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) a(k, i) = el[src[size_t(i)]].centroid[size_t(k)], b(k, i) = el[dst[size_t(i)]].centroid[size_t(k)];
  const Eigen::Matrix4d t = Eigen::umeyama(a, b, false);
  double s = 0;
  for (long i = 0; i < n; ++i) {
    const Eigen::Vector3d p = t.topLeftCorner<3, 3>() * a.col(i) + t.topRightCorner<3, 1>();
    s += (p - b.col(i)).squaredNorm();
  }
  return std::sqrt(s / double(n));
}

}  // namespace

std::vector<TransferMatch> find_transfers(const std::vector<Element>& el, const ProximityGraph& g, const std::vector<uint32_t>& source,
                                          const TransferOptions& o) {
  const size_t n = el.size();
  if (source.empty()) throw Error("a transfer needs a source group");
  for (uint32_t m : source)
    if (m >= n) throw Error("the transfer's source refers to an element that does not exist");
  if (!(o.similarity_threshold > 0 && o.similarity_threshold <= 1)) throw Error("the similarity threshold must be in (0, 1]");
  if (!(o.fit_tolerance >= 0) || !std::isfinite(o.fit_tolerance)) throw Error("the fit tolerance must be >= 0");
  if (o.max_isomorphisms < 1 || o.max_matches < 1) throw Error("a transfer looks for at least one match");
  if (g.incident.size() != n) throw Error("the proximity graph does not belong to these elements");
  // Similarity classes.
  UnionFind classes{n};
  for (uint32_t a = 0; a < n; ++a)
    for (uint32_t b = a + 1; b < n; ++b)
      if (classes.find(a) != classes.find(b) && shape_distance(el[a], el[b]) < o.similarity_threshold) classes.unite(a, b);
  Graph large(n);
  for (uint32_t v = 0; v < n; ++v) boost::put(boost::vertex_name, large, v, int(classes.find(v)));
  for (const ProximityEdge& e : g.edges) {
    const auto added = boost::add_edge(e.a, e.b, large).first;
    boost::put(boost::edge_name, large, added, direction_label(el[e.a].centroid, el[e.b].centroid, o.quantise_directions));
  }
  std::vector<uint32_t> src = source;
  std::sort(src.begin(), src.end());
  src.erase(std::unique(src.begin(), src.end()), src.end());
  std::map<uint32_t, size_t> index;
  for (size_t i = 0; i < src.size(); ++i) index[src[i]] = i;
  Graph small(src.size());
  for (size_t i = 0; i < src.size(); ++i) boost::put(boost::vertex_name, small, i, int(classes.find(src[i])));
  for (const ProximityEdge& e : g.edges)
    if (index.count(e.a) && index.count(e.b)) {
      const auto added = boost::add_edge(index[e.a], index[e.b], small).first;
      boost::put(boost::edge_name, small, added, direction_label(el[e.a].centroid, el[e.b].centroid, o.quantise_directions));
    }
  // Every isomorphism, the best-fitting correspondence kept per element set.
  std::vector<uint8_t> in_source(n, 0);
  for (uint32_t m : src) in_source[m] = 1;
  std::map<std::vector<uint32_t>, TransferMatch> found;
  size_t isomorphisms = 0;
  double spread = 0;
  for (uint32_t a : src)
    for (uint32_t b : src)
      for (int k = 0; k < 3; ++k) spread = std::max(spread, std::fabs(el[a].centroid[size_t(k)] - el[b].centroid[size_t(k)]));
  if (src.size() == 1)
    for (uint32_t b : src) spread = std::max(spread, el[b].extents[0]);
  const double tolerance = o.fit_tolerance * std::max(spread, 1e-12);
  auto callback = [&](auto f, auto) {
    ++isomorphisms;
    std::vector<uint32_t> mapped(src.size());
    bool overlaps = false;
    for (size_t i = 0; i < src.size(); ++i) {
      mapped[i] = uint32_t(boost::get(f, i));
      overlaps = overlaps || in_source[mapped[i]];
    }
    if (!overlaps) {
      bool similar = true;
      for (size_t i = 0; i < src.size() && similar; ++i) similar = shape_distance(el[src[i]], el[mapped[i]]) < o.similarity_threshold;
      if (similar) {
        const double rms = rigid_rms(el, src, mapped);
        if (rms <= tolerance) {
          std::vector<uint32_t> key = mapped;
          std::sort(key.begin(), key.end());
          auto it = found.find(key);
          if (it == found.end() || rms < it->second.rms) found[key] = {mapped, rms};
        }
      }
    }
    return isomorphisms < o.max_isomorphisms;
  };
  auto vertex_eq = boost::make_property_map_equivalent(boost::get(boost::vertex_name, small), boost::get(boost::vertex_name, large));
  auto edge_eq = boost::make_property_map_equivalent(boost::get(boost::edge_name, small), boost::get(boost::edge_name, large));
  boost::vf2_subgraph_mono(small, large, callback, boost::vertex_order_by_mult(small),
                           boost::edges_equivalent(edge_eq).vertices_equivalent(vertex_eq));
  std::vector<TransferMatch> all;
  for (auto& [key, m] : found) all.push_back(std::move(m));
  std::stable_sort(all.begin(), all.end(), [](const TransferMatch& a, const TransferMatch& b) { return a.rms < b.rms; });
  // Disjoint matches, best first; reported in the source's member order (ascending ids).
  std::vector<uint8_t> taken(n, 0);
  std::vector<TransferMatch> out;
  for (TransferMatch& m : all) {
    bool free = true;
    for (uint32_t v : m.members) free = free && !taken[v];
    if (!free) continue;
    for (uint32_t v : m.members) taken[v] = 1;
    out.push_back(std::move(m));
    if (out.size() >= o.max_matches) break;
  }
  return out;
}

TransferredAbstraction abstract_with_transfer(const Mesh& scene, const std::vector<Element>& el, const ProximityGraph& g,
                                              const Candidate& group, const OperatorSettings& s, const TransferOptions& o) {
  TransferredAbstraction out;
  std::vector<uint32_t> src = group.members;
  std::sort(src.begin(), src.end());
  auto replacement = [&](const std::vector<uint32_t>& members, const Candidate& k) {
    switch (s.op) {
      case AbstractionOperator::summarize: return summarize_replacement(scene, el, k, s.summarize);
      case AbstractionOperator::base_shape: return base_shape_replacement(scene, el, members, s.base_shape);
      case AbstractionOperator::embrace: break;
    }
    try {
      return embrace_replacement(scene, el, members, s.embrace_shape);
    } catch (const Error&) {
      return embrace_replacement(scene, el, members, EmbraceShape::box);  // flat members
    }
  };
  std::vector<Replacement> reps{replacement(src, group)};
  for (TransferMatch& m : find_transfers(el, g, src, o)) {
    // The copy as a candidate: members mapped, a path mapped in order with its own centroids.
    Candidate k = group;
    std::map<uint32_t, uint32_t> map;
    for (size_t i = 0; i < src.size(); ++i) map[src[i]] = m.members[i];
    k.members = m.members;
    std::sort(k.members.begin(), k.members.end());
    k.ideal.clear();
    for (uint32_t& p : k.path) {
      p = map.at(p);
      k.ideal.push_back(el[p].centroid);
    }
    if (is_grid(k)) {
      // A grid's rows mapped; its lattice positions are the copies' own centroids.
      for (std::vector<uint32_t>& row : k.rows)
        for (uint32_t& p : row) p = map.at(p);
      for (uint32_t p : k.members) k.ideal.push_back(el[p].centroid);
    }
    try {
      reps.push_back(replacement(m.members, k));
      out.matches.push_back(std::move(m));
    } catch (const Error&) {
      // this copy cannot take the operator; the others still do
    }
  }
  out.mesh = apply_replacements(scene, el, reps);
  return out;
}

}  // namespace formwerk::gestalt
