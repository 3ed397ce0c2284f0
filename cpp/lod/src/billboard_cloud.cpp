// The optimisation of adaptive billboard clouds (Kratt et al. 2014 / thesis Sec. 3.2-3.3): initial
// sub-graphs by bounding-box size from the tips to the trunk, three generators per sub-graph chosen
// by quality (Eq. 3.4), split where the threshold is missed, merge where a parent passes, then
// texture baking with the core rasteriser into one atlas.
#include "formwerk/lod/billboard_cloud.h"
#include "formwerk/lod/options.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"
#include "formwerk/core/parallel.h"
#include "formwerk/core/rasterizer.h"
#include "formwerk/core/repair.h"
#include "formwerk/lod/billboard.h"
#include "formwerk/lod/billboard_atlas.h"
#include "formwerk/lod/skeleton.h"
#include "formwerk/lod/tree_parts.h"

namespace formwerk::lod {

namespace {

struct Subgraph {
  uint32_t node = 0;
  bool whole = true;  // the node's whole subtree, or only the node's own leaves and twigs
  std::vector<uint32_t> nodes;  // when not empty: exactly these nodes (node is their top)
};

struct Choice {
  BillboardSet set;
  double quality = -1;
};

struct Context {
  const Mesh& mesh;
  const TreeParts& parts;
  const TreeSkeleton& sk;
  double unit;            // mesh units per unit-cube unit
  double mean_occlusion;  // sigma-bar over all leaves (1 without occlusion weighting)
};

// Nodes of the subtree rooted at n (iterative DFS).
std::vector<uint32_t> subtree_nodes(const TreeSkeleton& sk, uint32_t n) {
  std::vector<uint32_t> out, stack{n};
  while (!stack.empty()) {
    uint32_t u = stack.back();
    stack.pop_back();
    out.push_back(u);
    for (uint32_t c : sk.nodes[u].children) stack.push_back(c);
  }
  return out;
}

// Triangles a sub-graph's billboards replace: its leaves and its thin wood.
std::vector<uint32_t> geometry(const Context& c, const Subgraph& g, double keep_radius) {
  std::vector<uint32_t> tris;
  auto add_node = [&](uint32_t n) {
    for (uint32_t l : c.sk.leaves[n]) tris.insert(tris.end(), c.parts.leaves[l].triangles.begin(), c.parts.leaves[l].triangles.end());
    if (c.sk.nodes[n].radius < keep_radius) tris.insert(tris.end(), c.sk.wood[n].begin(), c.sk.wood[n].end());
  };
  if (!g.nodes.empty())
    for (uint32_t n : g.nodes) add_node(n);
  else if (g.whole)
    for (uint32_t n : subtree_nodes(c.sk, g.node)) add_node(n);
  else
    add_node(g.node);
  return tris;
}


double diagonal_of(const Mesh& m, const std::vector<uint32_t>& tris) { return bounds(m, tris).diagonal(); }

Choice best_billboards(const Context& c, const Subgraph& g, const std::vector<uint32_t>& tris, double eps,
                       const std::vector<double>* field, int sections) {
  Choice best;
  const Point3 connector = c.sk.nodes[g.node].position;
  // The occlusion factor of Eq. 3.4 is the same for every candidate of one sub-graph, so the
  // candidates compete by coverage (ties go to fewer quads). The quality is then Eq. 3.4 relative to
  // the tree's mean occlusion, and only ever relaxing: C x max(1, sigma-bar(B) / sigma-bar(tree)),
  // capped at 1. A sub-graph more occluded than the average needs less coverage; an exposed one
  // needs the threshold's coverage, as without occlusion weighting (Eq. 3.4 as printed would make
  // every exposed sub-graph stricter and so cost triangles where they are seen).
  double best_coverage = -1;
  try {
    std::array<BillboardSet, 3> sets = all_generators(c.mesh, tris, connector, sections);
    const std::vector<double> cov = coverage(c.mesh, tris, {&sets[0], &sets[1], &sets[2]}, eps);
    for (size_t i = 0; i < sets.size(); ++i)
      if (cov[i] > best_coverage + 1e-9 ||
          (std::fabs(cov[i] - best_coverage) <= 1e-9 && sets[i].quads.size() < best.set.quads.size())) {
        best_coverage = cov[i];
        best.set = std::move(sets[i]);
      }
  } catch (const Error&) {
    // Geometry without extent (a single degenerate leaf): no billboard for it.
  }
  if (best_coverage < 0) return best;
  double sigma = 1;
  if (field) {
    sigma = 0;
    for (uint32_t t : tris) sigma += (*field)[t];
    sigma /= double(tris.size());
  }
  best.quality = std::min(1.0, std::min(1.0, best_coverage) * std::max(1.0, sigma / c.mean_occlusion));
  return best;
}

struct Outcome {
  std::vector<std::pair<Subgraph, Choice>> billboarded;
  std::vector<Subgraph> polygonal;
};

// The thesis's optimisation under a maximum error: sub-graphs that miss the threshold are split,
// those that cannot be split stay polygonal, and siblings merge where their parent passes.
Outcome optimise(const Context& c, const LodOptions& o, double eps, double threshold, double keep_radius,
                 double initial_size, const std::vector<double>* field) {
  Outcome out;
  // Initial sub-graphs (Sec. 3.2.2): the largest subtrees whose geometry fits the initial size.
  std::vector<Subgraph> queue;
  {
    std::vector<uint32_t> stack{0};
    while (!stack.empty()) {
      uint32_t n = stack.back();
      stack.pop_back();
      std::vector<uint32_t> tris = geometry(c, {n, true, {}}, keep_radius);
      if (tris.empty()) continue;
      if (diagonal_of(c.mesh, tris) <= initial_size || c.sk.nodes[n].children.empty()) {
        queue.push_back({n, true, {}});
      } else {
        queue.push_back({n, false, {}});
        for (uint32_t ch : c.sk.nodes[n].children) stack.push_back(ch);
      }
    }
  }
  // Keep or split, in rounds: the sub-graphs of a round are judged in parallel, those that miss
  // the threshold are split into the next round.
  while (!queue.empty()) {
    std::vector<Choice> choices(queue.size());
    std::vector<char> empty(queue.size(), 0);
    parallel_for(queue.size(), [&](size_t i) {
      const std::vector<uint32_t> tris = geometry(c, queue[i], keep_radius);
      if (tris.empty()) empty[i] = 1;
      else choices[i] = best_billboards(c, queue[i], tris, eps, field, o.strip_sections);
    });
    std::vector<Subgraph> next;
    for (size_t i = 0; i < queue.size(); ++i) {
      if (empty[i]) continue;
      const Subgraph& g = queue[i];
      Choice& ch = choices[i];
      if (ch.quality >= threshold) {
        out.billboarded.emplace_back(g, std::move(ch));
      } else if (g.whole && !c.sk.nodes[g.node].children.empty()) {
        next.push_back({g.node, false, {}});
        for (uint32_t n : c.sk.nodes[g.node].children) next.push_back({n, true, {}});
      } else {
        out.polygonal.push_back(g);
      }
    }
    queue = std::move(next);
  }
  // Merge: where every piece under a node is billboarded, try the node's whole subtree at once.
  std::map<uint32_t, std::pair<size_t, size_t>> failed_merges;  // parent -> (pieces, quads) at failure
  // In passes: every parent whose subtree is all billboards (from at least two entries) is tried in
  // parallel; successful merges apply deepest first, skipping any that overlaps one applied in the
  // same pass (it is tried again, with the merged piece, in the next pass).
  for (bool merged = true; merged;) {
    merged = false;
    std::vector<int> owner(c.sk.nodes.size(), -1);  // node -> index of the billboarded entry covering it
    for (size_t i = 0; i < out.billboarded.size(); ++i) {
      const Subgraph& g = out.billboarded[i].first;
      if (g.whole)
        for (uint32_t n : subtree_nodes(c.sk, g.node)) owner[n] = int(i);
      else
        owner[g.node] = int(i);
    }
    std::vector<bool> poly(c.sk.nodes.size(), false);
    for (const Subgraph& g : out.polygonal)
      for (uint32_t n : g.whole ? subtree_nodes(c.sk, g.node) : std::vector<uint32_t>{g.node}) poly[n] = true;
    struct Candidate {
      uint32_t parent;
      size_t subtree_size;
      std::vector<size_t> pieces;  // indices into out.billboarded
      size_t quads_before = 0;
      Choice choice;
    };
    std::vector<Candidate> cands;
    std::vector<bool> tried_parent(c.sk.nodes.size(), false);
    for (size_t i = 0; i < out.billboarded.size(); ++i) {
      const int p = c.sk.nodes[out.billboarded[i].first.node].parent;
      if (p < 0 || tried_parent[size_t(p)]) continue;
      tried_parent[size_t(p)] = true;
      const std::vector<uint32_t> nodes = subtree_nodes(c.sk, uint32_t(p));
      bool all_billboarded = true;
      std::vector<bool> seen(out.billboarded.size(), false);
      Candidate cd{uint32_t(p), nodes.size(), {}, 0, {}};
      for (uint32_t n : nodes) {
        if (poly[n]) all_billboarded = false;
        if (owner[n] >= 0 && !seen[size_t(owner[n])]) seen[size_t(owner[n])] = true, cd.pieces.push_back(size_t(owner[n]));
      }
      if (!all_billboarded || cd.pieces.size() < 2) continue;
      for (size_t j : cd.pieces) cd.quads_before += out.billboarded[j].second.set.quads.size();
      // A parent that failed with the same pieces under it fails again.
      const auto tried = failed_merges.find(uint32_t(p));
      if (tried != failed_merges.end() && tried->second == std::make_pair(cd.pieces.size(), cd.quads_before)) continue;
      cands.push_back(std::move(cd));
    }
    parallel_for(cands.size(), [&](size_t k) {
      const Subgraph whole{cands[k].parent, true, {}};
      cands[k].choice = best_billboards(c, whole, geometry(c, whole, keep_radius), eps, field, o.strip_sections);
    });
    std::stable_sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) { return a.subtree_size < b.subtree_size; });
    std::vector<bool> consumed(out.billboarded.size(), false);
    std::vector<std::pair<Subgraph, Choice>> added;
    for (Candidate& cd : cands) {
      if (!(cd.choice.quality >= threshold && cd.choice.set.quads.size() < cd.quads_before)) {
        failed_merges[cd.parent] = {cd.pieces.size(), cd.quads_before};
        continue;
      }
      bool overlaps = false;
      for (size_t j : cd.pieces) overlaps = overlaps || consumed[j];
      if (overlaps) continue;
      for (size_t j : cd.pieces) consumed[j] = true;
      added.emplace_back(Subgraph{cd.parent, true, {}}, std::move(cd.choice));
      merged = true;
    }
    if (merged) {
      std::vector<std::pair<Subgraph, Choice>> kept;
      for (size_t j = 0; j < out.billboarded.size(); ++j)
        if (!consumed[j]) kept.push_back(std::move(out.billboarded[j]));
      for (auto& a : added) kept.push_back(std::move(a));
      out.billboarded = std::move(kept);
    }
  }
  return out;
}

// Budget mode: the epsilon of a sub-graph's quality is this fraction of its bounding-box diagonal
// (at least LodOptions::epsilon), and kept wood takes at most this share of the budget.
constexpr double kRelativeEpsilon = 0.12;
constexpr double kWoodShare = 0.1;

// Under a triangle budget (top-down refinement): start from the whole tree as one sub-graph and
// repeatedly split the sub-graph with the largest remaining error in two at the skeleton edge that
// divides its geometry most evenly, as long as the billboards still fit the budget. Error: the
// geometry's area x its extent x (1.05 - quality), with the quality (Eq. 3.4, relative to the
// tree's occlusion) at an epsilon of kRelativeEpsilon x the sub-graph's extent, so that every
// split is judged by how much flatter its parts are, at every scale. Wood thicker than
// keep_radius stays polygonal and is not counted here.
Outcome refine_to_budget(const Context& c, const LodOptions& o, size_t quad_budget, double keep_radius,
                         double min_eps, const std::vector<double>* field, const std::vector<double>& tri_area) {
  struct Entry {
    Subgraph g;
    Choice choice;
    double priority = 0;
  };
  auto evaluate = [&](Subgraph g) -> Entry {
    Entry e;
    e.g = std::move(g);
    const std::vector<uint32_t> tris = geometry(c, e.g, keep_radius);
    if (tris.empty()) {
      e.choice.quality = -1;
      return e;
    }
    const double diag = diagonal_of(c.mesh, tris);
    const double eps = std::max(min_eps, kRelativeEpsilon * diag);
    e.choice = best_billboards(c, e.g, tris, eps, field, o.strip_sections);
    double area = 0;
    for (uint32_t t : tris) area += tri_area[t];
    e.priority = area * diag * (1.05 - std::max(0.0, e.choice.quality));
    return e;
  };
  auto cost = [](const Entry& e) { return e.choice.quality < 0 ? size_t(0) : e.choice.set.quads.size(); };
  // Geometry area per skeleton node (its leaves and its baked wood).
  std::vector<double> node_area(c.sk.nodes.size(), 0);
  for (size_t n = 0; n < c.sk.nodes.size(); ++n) {
    for (uint32_t l : c.sk.leaves[n])
      for (uint32_t t : c.parts.leaves[l].triangles) node_area[n] += tri_area[t];
    if (c.sk.nodes[n].radius < keep_radius)
      for (uint32_t t : c.sk.wood[n]) node_area[n] += tri_area[t];
  }
  // One split of a sub-graph (a connected set of skeleton nodes, in pre-order from its top): cut
  // the edge of the skeleton tree that divides its geometry area most evenly, giving the part below
  // the cut and the rest. Empty when no cut leaves area on both sides.
  std::vector<double> below(c.sk.nodes.size(), 0);
  std::vector<char> inside(c.sk.nodes.size(), 0);
  auto split = [&](const Subgraph& g) {
    std::vector<Subgraph> parts;
    const std::vector<uint32_t> nodes = g.nodes.empty() ? subtree_nodes(c.sk, g.node) : g.nodes;
    if (nodes.size() < 2) return parts;
    for (uint32_t n : nodes) inside[n] = 1, below[n] = node_area[n];
    for (size_t k = nodes.size(); k-- > 1;) {
      const int p = c.sk.nodes[nodes[k]].parent;
      if (p >= 0 && inside[size_t(p)]) below[size_t(p)] += below[nodes[k]];
    }
    const double total = below[nodes[0]];
    uint32_t cut = nodes[0];
    double best = 0;
    for (size_t k = 1; k < nodes.size(); ++k) {
      const double balance = std::min(below[nodes[k]], total - below[nodes[k]]);
      if (balance > best) best = balance, cut = nodes[k];
    }
    if (cut != nodes[0]) {
      std::vector<uint32_t> lower, rest;
      std::vector<uint32_t> stack{cut};
      while (!stack.empty()) {  // the cut's subtree within the sub-graph, in pre-order
        const uint32_t u = stack.back();
        stack.pop_back();
        lower.push_back(u);
        inside[u] = 2;
        for (auto it = c.sk.nodes[u].children.rbegin(); it != c.sk.nodes[u].children.rend(); ++it)
          if (inside[*it]) stack.push_back(*it);
      }
      for (uint32_t n : nodes)
        if (inside[n] == 1) rest.push_back(n);
      parts.push_back(Subgraph{nodes[0], false, rest});
      parts.push_back(Subgraph{cut, false, lower});
    }
    for (uint32_t n : nodes) inside[n] = 0;
    return parts;
  };
  std::vector<Entry> final_entries;
  auto cmp = [](const Entry& a, const Entry& b) { return a.priority < b.priority; };
  std::vector<Entry> heap;
  heap.push_back(evaluate(Subgraph{0, true, {}}));
  size_t used = cost(heap.front());
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), cmp);
    Entry e = std::move(heap.back());
    heap.pop_back();
    std::vector<Entry> children;
    size_t child_cost = 0;
    for (Subgraph& p : split(e.g)) {
      Entry ce = evaluate(std::move(p));
      if (ce.choice.quality < 0 && geometry(c, ce.g, keep_radius).empty()) continue;  // thick wood only
      child_cost += cost(ce);
      children.push_back(std::move(ce));
    }
    // Unsplittable, or the split does not fit: the sub-graph stays as it is.
    if (children.empty() || used - cost(e) + child_cost > quad_budget) {
      final_entries.push_back(std::move(e));
      continue;
    }
    used = used - cost(e) + child_cost;
    for (Entry& ce : children) {
      heap.push_back(std::move(ce));
      std::push_heap(heap.begin(), heap.end(), cmp);
    }
  }
  Outcome out;
  for (Entry& e : final_entries)
    if (e.choice.quality >= 0) out.billboarded.emplace_back(std::move(e.g), std::move(e.choice));
  return out;
}

size_t count_triangles(const Context& c, const Outcome& r, double keep_radius, size_t* wood, size_t* leaves) {
  size_t w = 0, l = 0, quads = 0;
  for (size_t n = 0; n < c.sk.nodes.size(); ++n)
    if (c.sk.nodes[n].radius >= keep_radius) w += c.sk.wood[n].size();
  for (const Subgraph& g : r.polygonal) l += geometry(c, g, keep_radius).size();
  for (const auto& b : r.billboarded) quads += b.second.set.quads.size();
  if (wood) *wood = w;
  if (leaves) *leaves = l;
  return w + l + 2 * quads;
}

// Copies the given triangles of `src` (with attributes, materials and textures) as one element.
void copy_triangles(Mesh& dst, const Mesh& src, const std::vector<uint32_t>& tris, uint32_t element,
                    uint32_t material_offset) {
  std::vector<int64_t> remap(src.vertex_count(), -1);
  for (uint32_t t : tris) {
    for (int i = 0; i < 3; ++i) {
      const uint32_t v = src.triangles[3 * t + i];
      if (remap[v] < 0) {
        remap[v] = int64_t(dst.vertex_count());
        dst.positions.insert(dst.positions.end(), &src.positions[3 * v], &src.positions[3 * v] + 3);
        if (!src.normals.empty()) dst.normals.insert(dst.normals.end(), &src.normals[3 * v], &src.normals[3 * v] + 3);
        else dst.normals.insert(dst.normals.end(), {0, 1, 0});
        if (!src.uvs.empty()) dst.uvs.insert(dst.uvs.end(), &src.uvs[2 * v], &src.uvs[2 * v] + 2);
        else dst.uvs.insert(dst.uvs.end(), {0, 0});
      }
      dst.triangles.push_back(uint32_t(remap[v]));
    }
    dst.element_ids.push_back(element);
    dst.material_ids.push_back(material_offset + src.material_of(t));
  }
}


// The options the faces offer are checked against their schema (lod/options.cpp); these are the rest.
void check_build_options(const LodOptions& o) {
  check_lod_options(o);
  if (!(o.initial_size > 0 && o.initial_size <= 2)) throw Error("the initial sub-graph size must be in (0, 2] unit-cube units");
  if (o.strip_sections < 1 || o.strip_sections > 16) throw Error("strip sections must be between 1 and 16");
  if (!(o.bake_view_spread >= 0 && o.bake_view_spread < 80)) throw Error("the baking view spread must be in [0, 80) degrees");
  if (o.triangle_budget > 0 && o.triangle_budget < 4)
    throw Error("budget below 4 triangles cannot hold a billboard cross (2 quads)");
}

}  // namespace

struct BillboardCloudBuilder::Analysis {
  const Mesh& tree;
  double unit = 1;  // mesh units per unit-cube unit
  TreeParts parts;
  TreeSkeleton sk;
  std::vector<Point3> centers;
  double median_leaf = 0;
  // Occlusion for the last influence radius asked for.
  double sigma_radius = -1;
  std::vector<double> sigma;
  double mean_sigma = 1;
  explicit Analysis(const Mesh& t) : tree(t) {}
};

BillboardCloudBuilder::BillboardCloudBuilder(const Mesh& tree) : a_(std::make_unique<Analysis>(tree)) {
  check_consistent(tree);
  if (tree.triangles.empty()) throw Error("the tree model is empty");
  Bounds b = bounds(tree);
  const auto ext = b.extent();
  a_->unit = std::max({ext[0], ext[1], ext[2]});
  if (!(a_->unit > 0)) throw Error("the tree model has no extent");
  a_->parts = split_tree(tree);
  if (a_->parts.leaves.empty()) throw Error("the model has no foliage (no leaf elements and no small flat parts): nothing to turn into billboards");
  a_->sk = build_skeleton(tree, a_->parts);
  std::vector<double> sizes;
  for (const Leaf& l : a_->parts.leaves) {
    a_->centers.push_back(l.center);
    sizes.push_back(l.size);
  }
  std::nth_element(sizes.begin(), sizes.begin() + long(sizes.size() / 2), sizes.end());
  a_->median_leaf = sizes[sizes.size() / 2];
}

BillboardCloudBuilder::~BillboardCloudBuilder() = default;

LodResult build_billboard_cloud(const Mesh& tree, const LodOptions& o) {
  check_build_options(o);
  return BillboardCloudBuilder(tree).build(o);
}

LodResult BillboardCloudBuilder::build(const LodOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  check_build_options(o);
  const Mesh& tree = a_->tree;
  const double unit = a_->unit;
  const TreeParts& parts = a_->parts;
  const TreeSkeleton& sk = a_->sk;
  // The thesis's radius (0.01 of the unit cube) assumes leaves smaller than that; with larger
  // leaves every generator would be an isolated spike, so the radius is at least twice the median
  // leaf size.
  const double radius = std::max(o.influence_radius * unit, 2 * a_->median_leaf);
  if (o.occlusion && radius != a_->sigma_radius) {
    OcclusionField field(a_->centers, radius);
    a_->sigma = field.triangle_occlusion(tree);
    double sum = 0;
    for (const Point3& p : a_->centers) sum += field.occlusion(p);
    a_->mean_sigma = std::max(1e-6, sum / double(a_->centers.size()));
    a_->sigma_radius = radius;
  }
  const std::vector<double>* f = o.occlusion ? &a_->sigma : nullptr;
  Context c{tree, parts, sk, unit, o.occlusion ? a_->mean_sigma : 1.0};

  // What the statistics report: epsilon and threshold as used (under a budget the epsilon is the
  // floor of the relative one and no threshold applies), and the kept-wood radius.
  double eps = o.epsilon, threshold = o.quality_threshold, keep = o.keep_wood_radius;
  Outcome r;
  if (o.triangle_budget == 0) {
    r = optimise(c, o, o.epsilon * unit, o.quality_threshold, o.keep_wood_radius * unit, o.initial_size * unit, f);
  } else {
    // Wood stays polygonal from the thickest node down while it takes at most kWoodShare of the
    // budget; thinner wood is baked into the billboards.
    std::vector<uint32_t> by_radius(sk.nodes.size());
    for (size_t n = 0; n < by_radius.size(); ++n) by_radius[n] = uint32_t(n);
    std::stable_sort(by_radius.begin(), by_radius.end(), [&](uint32_t a, uint32_t b2) { return sk.nodes[a].radius > sk.nodes[b2].radius; });
    size_t wood_tris = 0;
    double keep_wood = std::numeric_limits<double>::infinity();  // mesh units
    for (uint32_t n : by_radius) {
      if (sk.wood[n].empty()) continue;
      if (double(wood_tris + sk.wood[n].size()) > o.triangle_budget * kWoodShare) break;
      wood_tris += sk.wood[n].size();
      keep_wood = sk.nodes[n].radius;
    }
    // Every node at least as thick as the last kept one stays (ties included).
    size_t kept = 0;
    for (size_t n = 0; n < sk.nodes.size(); ++n)
      if (sk.nodes[n].radius >= keep_wood) kept += sk.wood[n].size();
    if (double(kept) > o.triangle_budget * 2 * kWoodShare) keep_wood = std::numeric_limits<double>::infinity(), kept = 0;
    std::vector<double> area(tree.triangle_count());
    for (size_t t = 0; t < area.size(); ++t) area[t] = triangle_area(tree, t);
    r = refine_to_budget(c, o, (o.triangle_budget - kept) / 2, keep_wood, o.epsilon * unit, f, area);
    keep_wood = std::isfinite(keep_wood) ? keep_wood / unit : std::numeric_limits<double>::infinity();
    keep = keep_wood;
    threshold = 0;
  }
  LodStats st;
  st.epsilon = eps;
  st.quality_threshold = threshold;
  st.triangles = count_triangles(c, r, keep * unit, &st.wood_triangles, &st.leaf_triangles);
  if (o.triangle_budget > 0 && st.triangles > o.triangle_budget)
    throw Error("could not meet the triangle budget of " + std::to_string(o.triangle_budget) + " (best: " +
                std::to_string(st.triangles) + ")");

  // Output geometry: kept wood, polygonal foliage, billboards.
  LodResult out;
  Mesh& m = out.mesh;
  m.element_names = {"wood", "leaves", "billboards"};
  m.materials = tree.materials.empty() ? std::vector<Material>{Material{"default"}} : tree.materials;
  m.textures = tree.textures;
  std::vector<uint32_t> wood;
  for (size_t n = 0; n < sk.nodes.size(); ++n)
    if (sk.nodes[n].radius >= keep * unit) wood.insert(wood.end(), sk.wood[n].begin(), sk.wood[n].end());
  copy_triangles(m, tree, wood, 0, 0);
  if (o.wood_error > 0 && o.triangle_budget == 0 && !wood.empty()) {
    // The kept wood within (a fraction of) epsilon of itself, as the billboards of the foliage.
    Mesh simple = decimated(m, DecimateOptions{o.wood_error * o.epsilon * unit});
    m.positions = std::move(simple.positions);
    m.normals = std::move(simple.normals);
    m.uvs = std::move(simple.uvs);
    m.triangles = std::move(simple.triangles);
    m.material_ids = std::move(simple.material_ids);
    m.element_ids.assign(m.triangle_count(), 0);
    st.wood_triangles = m.triangle_count();
  }
  for (const Subgraph& g : r.polygonal) copy_triangles(m, tree, geometry(c, g, keep * unit), 1, 0);

  std::vector<BillboardGroup> groups;
  for (const auto& bb : r.billboarded) groups.push_back({bb.second.set.quads, geometry(c, bb.first, keep * unit)});
  const auto bake_start = std::chrono::steady_clock::now();
  // Levels of a chain (epsilon mode) bake the oblique views at half resolution, for speed; a level
  // under a budget, usually the one impostor of a tree, at full resolution.
  const AtlasInfo atlas = bake_billboards(tree, groups, o.atlas_texels, m, 2, o.bake_view_spread, o.triangle_budget > 0 ? 1 : 2);
  st.bake_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - bake_start).count();
  check_consistent(m);

  st.billboards = atlas.quads;
  st.leaves = parts.leaves.size();
  st.leaf_prototypes = parts.prototypes.size();
  st.subgraphs = r.billboarded.size();
  double qsum = 0;
  for (const auto& bb : r.billboarded) {
    ++st.by_generator[size_t(bb.second.set.generator)];
    qsum += bb.second.quality;
  }
  st.mean_quality = r.billboarded.empty() ? 0 : qsum / double(r.billboarded.size());
  st.atlas_width = atlas.width;
  st.atlas_height = atlas.height;
  st.triangles = m.triangle_count();
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.stats = st;
  return out;
}

std::string lod_stats_json(const LodStats& s, int indent) {
  nlohmann::ordered_json j;
  j["triangles"] = s.triangles;
  j["triangle_rule"] = "a billboard quad counts as 2 triangles";
  j["billboards"] = s.billboards;
  j["subgraphs_by_generator"] = {{"basic_cross", s.by_generator[0]}, {"plane_fit", s.by_generator[1]},
                                 {"plane_fit_strip", s.by_generator[2]}};
  j["leaves"] = s.leaves;
  j["leaf_prototypes"] = s.leaf_prototypes;
  j["wood_triangles"] = s.wood_triangles;
  j["polygonal_leaf_triangles"] = s.leaf_triangles;
  j["atlas"] = {{"width", s.atlas_width}, {"height", s.atlas_height}};
  j["epsilon"] = s.epsilon;
  j["quality_threshold"] = s.quality_threshold;
  j["mean_quality"] = s.mean_quality;
  j["seconds"] = s.seconds;
  j["bake_seconds"] = s.bake_seconds;
  return j.dump(indent);
}

}  // namespace formwerk::lod
