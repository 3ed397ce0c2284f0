#include "formwerk/gestalt/grouping.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"
#include "formwerk/core/pca.h"

namespace formwerk::gestalt {

namespace {

double median_hausdorff(const ProximityGraph& g) {
  std::vector<double> w;
  for (const ProximityEdge& e : g.edges) w.push_back(e.hausdorff);
  if (w.empty()) return 1;
  std::nth_element(w.begin(), w.begin() + long(w.size() / 2), w.end());
  return std::max(w[w.size() / 2], 1e-12);
}

void check_options(const GroupingOptions& o) {
  if (!(o.ungrouped_cost > 0) || !std::isfinite(o.ungrouped_cost)) throw Error("the ungrouped cost must be a positive number");
  if (!(o.smoothness_weight >= 0) || !std::isfinite(o.smoothness_weight)) throw Error("the smoothness weight must be >= 0");
  if (!(o.label_weight >= 0) || !std::isfinite(o.label_weight)) throw Error("the label weight must be >= 0");
  if (!(o.base_label_cost >= 0) || !std::isfinite(o.base_label_cost)) throw Error("the base label cost must be >= 0");
  if (o.restarts < 1 || o.restarts > 20) throw Error("restarts must be between 1 and 20");
  check_candidate_options(o.candidates);
  if (o.proximity.neighbours < 1 || o.proximity.neighbours > 64) throw Error("neighbours must be between 1 and 64 per element");
  if (o.visibility.views < 1 || o.visibility.views > 2000) throw Error("visibility views must be between 1 and 2000");
  if (!(o.direction_weight >= 0 && o.direction_weight < 1)) throw Error("the direction weight must be in [0, 1)");
  for (double x : o.preferred_direction)
    if (!std::isfinite(x)) throw Error("the preferred direction must be finite");
}

}  // namespace

Point3 group_direction(const std::vector<Element>& el, const Candidate& k) {
  if (is_grid(k)) {
    const double l = std::sqrt(k.lattice[0][0] * k.lattice[0][0] + k.lattice[0][1] * k.lattice[0][1] + k.lattice[0][2] * k.lattice[0][2]);
    if (l > 0) return {k.lattice[0][0] / l, k.lattice[0][1] / l, k.lattice[0][2] / l};
  }
  if (k.type == GroupType::regularity && k.ideal.size() >= 2) {
    Point3 d{k.ideal.back()[0] - k.ideal.front()[0], k.ideal.back()[1] - k.ideal.front()[1], k.ideal.back()[2] - k.ideal.front()[2]};
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (l > 0) return {d[0] / l, d[1] / l, d[2] / l};
  }
  if (k.members.size() < 2) return {0, 0, 0};
  std::vector<float> pts;
  for (uint32_t m : k.members)
    for (double c : el.at(m).centroid) pts.push_back(float(c));
  const PcaResult p = pca(pts);
  if (!(p.eigenvalues[0] > 0)) return {0, 0, 0};
  return p.axes[0];
}

double group_linearity(const std::vector<Element>& el, const Candidate& k) {
  if (is_grid(k)) return 0;  // two directions: not line-like
  if (k.type == GroupType::regularity) return std::fabs(k.mean_turn) < 0.05 ? 1.0 : 0.5;  // rows; spirals half
  if (k.members.size() < 2) return 0;
  std::vector<float> pts;
  for (uint32_t m : k.members)
    for (double c : el.at(m).centroid) pts.push_back(float(c));
  const PcaResult p = pca(pts);
  return p.eigenvalues[0] > 0 ? 1 - std::sqrt(std::max(0.0, p.eigenvalues[1]) / p.eigenvalues[0]) : 0.0;
}

LabelingProblem grouping_problem(const std::vector<Element>& el, const ProximityGraph& g, const std::vector<Candidate>& cands,
                                 const GroupingOptions& o, const std::vector<double>& vis) {
  check_options(o);
  if (!vis.empty() && vis.size() != el.size()) throw Error("element visibility needs one value per element");
  const size_t n = el.size(), L = cands.size() + 1;
  LabelingProblem pr;
  pr.sites = n;
  pr.labels = L;
  pr.data.assign(n * L, LabelingProblem::kForbidden);
  pr.label_cost.assign(L, 0);
  const double median = median_hausdorff(g);
  Point3 dir = o.preferred_direction;
  const double dl = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  const bool preferred = dl > 0;
  if (preferred)
    for (double& x : dir) x /= dl;
  const double ts = o.candidates.similarity_threshold;
  // Hausdorff distance between graph neighbours, for the proximity data cost.
  std::map<std::pair<uint32_t, uint32_t>, double> edge;
  for (const ProximityEdge& e : g.edges) edge[{e.a, e.b}] = e.hausdorff;
  for (size_t c = 0; c < cands.size(); ++c) {
    const Candidate& k = cands[c];
    std::vector<uint8_t> member(n, 0);
    for (uint32_t m : k.members) member[m] = 1;
    for (size_t i = 0; i < k.members.size(); ++i) {
      const uint32_t p = k.members[i];
      double d = 0;
      if (k.type == GroupType::proximity) {
        // Eq. 5.6, proximity: the closest distance to another member (through the graph).
        double best = 1e300;
        for (uint32_t ei : g.incident[p]) {
          const ProximityEdge& e = g.edges[ei];
          const uint32_t q = e.a == p ? e.b : e.a;
          if (member[q]) best = std::min(best, e.hausdorff);
        }
        d = best < 1e300 ? best / median : o.ungrouped_cost * 2;
      } else if (k.type == GroupType::similarity) {
        // Mean shape distance to the other members (at most 256 of them, evenly spread).
        const size_t m = k.members.size(), stride = std::max<size_t>(1, (m - 1) / 256);
        double s = 0;
        size_t count = 0;
        for (size_t j = 0; j < m; j += stride)
          if (k.members[j] != p) s += shape_distance(el[p], el[k.members[j]]), ++count;
        d = count ? s / double(count) / ts : 0.0;
      } else {
        // Distance to the ideal, perfectly regular position.
        const Point3* ideal = ideal_position(k, p);
        if (!ideal) throw Error("a regularity group has no ideal position for one of its members");
        const Point3& q = *ideal;
        double s = 0;
        for (int x = 0; x < 3; ++x) s += (el[p].centroid[x] - q[x]) * (el[p].centroid[x] - q[x]);
        d = std::sqrt(s) / std::max(k.mean_step, 1e-12);
      }
      pr.cost(p, c) = d;
    }
    pr.label_cost[c] = o.label_weight * (o.base_label_cost + k.label_cost) * (1 - std::clamp(k.dominance, 0.0, 1.0));
    if (preferred) {
      // Aligned, line-like groups cost less; across the direction, or without a direction (a
      // grid, a cluster), more.
      const Point3 d = group_direction(el, k);
      const double a = (d[0] * dir[0] + d[1] * dir[1] + d[2] * dir[2]) * group_linearity(el, k);
      const double f = std::max(0.05, 1 - o.direction_weight * (2 * a * a - 1));
      for (uint32_t p : k.members) pr.cost(p, c) *= f;
      pr.label_cost[c] *= f;
    }
  }
  for (size_t p = 0; p < n; ++p) pr.cost(p, L - 1) = o.ungrouped_cost;
  // Eq. 5.12: an element's data costs weigh less the more visible it is.
  if (!vis.empty())
    for (size_t p = 0; p < n; ++p) {
      const double w = 1 - std::clamp(vis[p], 0.0, 1.0);
      for (size_t l = 0; l < L; ++l)
        if (std::isfinite(pr.cost(p, l))) pr.cost(p, l) *= w;
    }
  // Smoothness, Eq. 5.5: inverse Hausdorff distances normalised to [0, 1] over the graph.
  double dmin = 1e300, dmax = 0;
  for (const ProximityEdge& e : g.edges) dmin = std::min(dmin, e.hausdorff), dmax = std::max(dmax, e.hausdorff);
  for (const ProximityEdge& e : g.edges) {
    double w = 1;
    if (dmax > dmin && dmin > 0) w = (1 / std::max(e.hausdorff, 1e-300) - 1 / dmax) / (1 / dmin - 1 / dmax);
    if (preferred) {
      // Neighbours side by side across the direction are cheap to separate.
      const Point3 &ca = el[e.a].centroid, &cb = el[e.b].centroid;
      const Point3 d{cb[0] - ca[0], cb[1] - ca[1], cb[2] - ca[2]};
      const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double c = l > 0 ? (d[0] * dir[0] + d[1] * dir[1] + d[2] * dir[2]) / l : 1.0;
      const double c2 = c * c;
      w *= 1 - o.direction_weight * (1 - c2 * c2 * c2 * c2);  // cos^8: diagonals count as across
    }
    pr.pairs.push_back({e.a, e.b, o.smoothness_weight * std::clamp(w, 0.0, 1.0)});
  }
  return pr;
}

GroupingResult group_elements(const Mesh& scene, const GroupingOptions& o) {
  check_options(o);
  const auto t0 = std::chrono::steady_clock::now();
  GroupingResult r;
  r.elements = scene_elements(scene, o.elements);
  if (r.elements.size() > o.max_elements)
    throw Error("the scene has " + std::to_string(r.elements.size()) + " elements; grouping handles at most " +
                std::to_string(o.max_elements));
  r.graph = proximity_graph(r.elements, o.proximity);
  const size_t n = r.elements.size();
  std::vector<double> vis;
  std::unique_ptr<VisibilityMeter> meter;
  std::map<std::vector<uint32_t>, double> dominance_of;  // candidates recur across restarts
  if (o.use_visibility) {
    meter = std::make_unique<VisibilityMeter>(scene, r.elements, o.visibility);
    vis = meter->element_visibility();
  }
  double best = std::numeric_limits<double>::infinity();
  CandidateCache cache;
  for (int attempt = 0; attempt < o.restarts; ++attempt) {
    // 1, 0.9, 1.1, 0.8, 1.2, ...
    const double s = attempt == 0 ? 1.0 : 1.0 + (attempt % 2 ? -1.0 : 1.0) * 0.1 * double((attempt + 1) / 2);
    CandidateOptions co = o.candidates;
    co.proximity_threshold *= s;
    co.similarity_threshold = std::min(1.0, co.similarity_threshold * s);
    co.length_tolerance = std::min(0.99, co.length_tolerance * s);
    co.angle_tolerance = std::min(1.5, co.angle_tolerance * s);
    std::vector<Candidate> cands = candidate_groups(r.elements, r.graph, co, &cache);
    if (meter) {
      std::vector<Candidate> fresh;
      std::vector<size_t> where;
      for (size_t c = 0; c < cands.size(); ++c) {
        auto it = dominance_of.find(cands[c].members);
        if (it != dominance_of.end()) cands[c].dominance = it->second;
        else fresh.push_back(cands[c]), where.push_back(c);
      }
      const std::vector<double> d = meter->dominance(fresh);
      for (size_t i = 0; i < fresh.size(); ++i) cands[where[i]].dominance = dominance_of[fresh[i].members] = d[i];
    }
    const LabelingProblem pr = grouping_problem(r.elements, r.graph, cands, o, vis);
    ExpansionOptions eo;
    eo.max_cycles = o.max_cycles;
    // Start from each element's cheapest label with the label's cost shared among the group's
    // members: a single move cannot empty a large group whose members all prefer smaller ones.
    eo.initial.assign(n, uint32_t(pr.labels - 1));
    for (size_t p = 0; p < n; ++p) {
      double best_cost = pr.cost(p, pr.labels - 1);
      for (size_t c = 0; c < cands.size(); ++c) {
        const double d = pr.cost(p, c);
        if (!std::isfinite(d)) continue;
        const double shared = d + pr.label_cost[c] / double(cands[c].members.size());
        if (shared < best_cost) best_cost = shared, eo.initial[p] = uint32_t(c);
      }
    }
    const Labeling lab = expand_labels(pr, eo);
    if (lab.energy < best - 1e-12) {
      best = lab.energy;
      r.candidates = std::move(cands);
      r.label.assign(n, -1);
      for (size_t p = 0; p < n; ++p)
        if (lab.label[p] + 1 < pr.labels) r.label[p] = int32_t(lab.label[p]);
      r.energy = lab.energy;
      r.restart = attempt;
    }
  }
  r.element_visibility = vis.empty() ? std::vector<double>(n, 0.0) : vis;
  r.groups = groups_of_labels(r.label, r.candidates);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::vector<Group> groups_of_labels(const std::vector<int32_t>& label, const std::vector<Candidate>& cands) {
  std::vector<Group> groups;
  std::map<int32_t, std::vector<uint32_t>> by_label;
  for (uint32_t p = 0; p < label.size(); ++p) {
    if (label[p] < 0) groups.push_back({GroupType::proximity, {p}, -1});
    else if (size_t(label[p]) >= cands.size()) throw Error("a label refers to a candidate that does not exist");
    else by_label[label[p]].push_back(p);
  }
  for (auto& [c, members] : by_label) groups.push_back({cands[size_t(c)].type, members, c});
  std::sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) { return a.members[0] < b.members[0]; });
  return groups;
}

namespace {

// The user's held labels as hard constraints (every other label forbidden), except for the
// elements in `free` (what a newer action decides).
void hold_labels(LabelingProblem& pr, const GroupingResult& r, const std::vector<uint32_t>* free = nullptr) {
  if (r.held.empty()) return;
  std::vector<uint8_t> skip(pr.sites, 0);
  if (free)
    for (uint32_t p : *free) skip[p] = 1;
  for (size_t p = 0; p < pr.sites && p < r.held.size(); ++p) {
    if (r.held[p] < -1 || skip[p]) continue;
    const size_t keep = r.held[p] < 0 ? pr.labels - 1 : size_t(r.held[p]);
    for (size_t l = 0; l < pr.labels; ++l)
      if (l != keep) pr.cost(p, l) = LabelingProblem::kForbidden;
    if (!std::isfinite(pr.cost(p, keep))) pr.cost(p, keep) = 0;
  }
}

// The grouping's labelling as a start, moved onto held labels where they differ.
std::vector<uint32_t> initial_labels(const LabelingProblem& pr, const GroupingResult& r) {
  std::vector<uint32_t> init(pr.sites);
  for (size_t p = 0; p < pr.sites; ++p) {
    init[p] = r.label[p] < 0 ? uint32_t(pr.labels - 1) : uint32_t(r.label[p]);
    if (!std::isfinite(pr.cost(p, init[p])))
      for (uint32_t l = 0; l < pr.labels; ++l)
        if (std::isfinite(pr.cost(p, l))) {
          init[p] = l;
          break;
        }
  }
  return init;
}

// Conjoins the grouping anew with its held labels (after a cut or a join).
void reconjoin(GroupingResult& r, const GroupingOptions& o) {
  LabelingProblem pr = grouping_problem(r.elements, r.graph, r.candidates, o, r.element_visibility);
  hold_labels(pr, r);
  ExpansionOptions eo;
  eo.max_cycles = o.max_cycles;
  eo.initial = initial_labels(pr, r);
  const Labeling lab = expand_labels(pr, eo);
  for (size_t p = 0; p < r.elements.size(); ++p) r.label[p] = lab.label[p] + 1 < pr.labels ? int32_t(lab.label[p]) : -1;
  r.groups = groups_of_labels(r.label, r.candidates);
  r.energy = lab.energy;
}

}  // namespace

void join_elements(GroupingResult& r, std::vector<uint32_t> members, const GroupingOptions& o) {
  std::sort(members.begin(), members.end());
  members.erase(std::unique(members.begin(), members.end()), members.end());
  if (members.size() < 2) throw Error("joining needs at least 2 elements");
  for (uint32_t m : members)
    if (m >= r.elements.size()) throw Error("a joined element does not exist");
  Candidate c;
  c.type = GroupType::similarity;
  for (uint32_t m : members)
    if (shape_distance(r.elements[m], r.elements[members[0]]) >= o.candidates.similarity_threshold) c.type = GroupType::proximity;
  c.members = members;
  c.dominance = 0;
  r.candidates.push_back(c);
  if (r.held.empty()) r.held.assign(r.elements.size(), -2);
  for (uint32_t m : members) r.held[m] = int32_t(r.candidates.size() - 1);
  reconjoin(r, o);
}

void split_group(GroupingResult& r, size_t group, const std::vector<std::vector<uint32_t>>& parts, const GroupingOptions& o) {
  if (group >= r.groups.size()) throw Error("the group to split does not exist");
  const Group g = r.groups[group];
  std::vector<uint32_t> all;
  size_t non_empty = 0;
  for (const auto& part : parts) {
    all.insert(all.end(), part.begin(), part.end());
    non_empty += !part.empty();
  }
  std::sort(all.begin(), all.end());
  if (non_empty < 2 || all != g.members) throw Error("a cut must divide the group into at least two parts");
  if (r.held.empty()) r.held.assign(r.elements.size(), -2);
  for (const auto& part : parts) {
    if (part.empty()) continue;
    if (part.size() == 1) {
      r.held[part[0]] = -1;
      continue;
    }
    Candidate c;
    c.type = g.type;
    c.members = part;
    std::sort(c.members.begin(), c.members.end());
    if (g.candidate >= 0) {
      const Candidate& parent = r.candidates[size_t(g.candidate)];
      c.dominance = parent.dominance;
      c.label_cost = parent.label_cost;
      if (parent.type == GroupType::regularity) {
        // The part's run along the parent's path (a cut across a row leaves two sub-rows).
        std::vector<uint8_t> in(r.elements.size(), 0);
        for (uint32_t m : part) in[m] = 1;
        for (size_t i = 0; i < parent.path.size(); ++i)
          if (in[parent.path[i]]) c.path.push_back(parent.path[i]), c.ideal.push_back(parent.ideal[i]);
        c.mean_step = parent.mean_step, c.mean_turn = parent.mean_turn;
        if (c.path.size() != c.members.size()) c.type = GroupType::proximity, c.path.clear(), c.ideal.clear();
      }
    }
    r.candidates.push_back(c);
    for (uint32_t m : part) r.held[m] = int32_t(r.candidates.size() - 1);
  }
  reconjoin(r, o);
}

Regrouping regroup_with_intent(const GroupingResult& r, uint32_t candidate, const GroupingOptions& o, double wc) {
  if (candidate >= r.candidates.size()) throw Error("the intended group is not one of the candidates");
  if (!(wc >= 0 && wc <= 1)) throw Error("the intent weight wc must be in [0, 1]");
  const size_t n = r.elements.size();
  if (r.label.size() != n) throw Error("the grouping is incomplete");
  LabelingProblem pr = grouping_problem(r.elements, r.graph, r.candidates, o, r.element_visibility);
  hold_labels(pr, r, &r.candidates[candidate].members);
  for (uint32_t p : r.candidates[candidate].members) {
    double cheapest = LabelingProblem::kForbidden;
    for (size_t l = 0; l < pr.labels; ++l)
      if (l != candidate) cheapest = std::min(cheapest, pr.cost(p, l));
    pr.cost(p, candidate) = wc * cheapest;  // Eq. 5.13 ("ungrouped" is always allowed: finite)
  }
  ExpansionOptions eo;
  eo.max_cycles = o.max_cycles;
  eo.initial = initial_labels(pr, r);
  Labeling lab = expand_labels(pr, eo);
  Regrouping out;
  auto all_won = [&] {
    for (uint32_t p : r.candidates[candidate].members)
      if (lab.label[p] != candidate) return false;
    return true;
  };
  if (!all_won()) {
    pr.label_cost[candidate] = 0;
    eo.initial = lab.label;
    lab = expand_labels(pr, eo);
    out.intent = IntentForce::label_cost_waived;
  }
  if (!all_won()) {
    // Visibility can leave the data costs of well-visible members near zero, so that smoothness
    // towards their other groups outweighs any reweighting: then the members are held to the group.
    eo.initial = lab.label;
    for (uint32_t p : r.candidates[candidate].members) {
      for (size_t l = 0; l < pr.labels; ++l)
        if (l != candidate) pr.cost(p, l) = LabelingProblem::kForbidden;
      eo.initial[p] = candidate;
    }
    lab = expand_labels(pr, eo);
    out.intent = IntentForce::pinned;
  }
  out.label.assign(n, -1);
  for (size_t p = 0; p < n; ++p)
    if (lab.label[p] + 1 < pr.labels) out.label[p] = int32_t(lab.label[p]);
  out.groups = groups_of_labels(out.label, r.candidates);
  out.energy = lab.energy;
  return out;
}

const char* intent_force_name(IntentForce f) {
  switch (f) {
    case IntentForce::reweighted: return "reweighted";
    case IntentForce::label_cost_waived: return "label_cost_waived";
    case IntentForce::pinned: return "pinned";
  }
  return "reweighted";
}

std::vector<int32_t> triangle_groups(const GroupingResult& r, size_t triangle_count) {
  std::vector<int32_t> out(triangle_count, -1);
  for (size_t g = 0; g < r.groups.size(); ++g)
    for (uint32_t e : r.groups[g].members)
      for (uint32_t t : r.elements.at(e).triangles) {
        if (t >= triangle_count) throw Error("the grouping belongs to a larger scene");
        out[t] = int32_t(g);
      }
  return out;
}

std::string grouping_json(const GroupingResult& r, int indent) {
  nlohmann::ordered_json j;
  j["elements"] = nlohmann::ordered_json::array();
  for (const Element& e : r.elements)
    j["elements"].push_back({{"id", e.id}, {"name", e.name}, {"triangles", e.triangles.size()}});
  j["candidates"] = nlohmann::ordered_json::array();
  for (size_t c = 0; c < r.candidates.size(); ++c) {
    const Candidate& k = r.candidates[c];
    j["candidates"].push_back({{"id", c},
                               {"type", group_type_name(k.type)},
                               {"members", k.members},
                               {"label_cost", k.label_cost},
                               {"dominance", k.dominance}});
    if (is_grid(k)) j["candidates"].back()["rows"] = k.rows;  // a grid: its rows, in lattice order
  }
  j["groups"] = nlohmann::ordered_json::array();
  for (size_t i = 0; i < r.groups.size(); ++i) {
    const Group& g = r.groups[i];
    nlohmann::ordered_json gj = {{"id", i}, {"type", g.candidate < 0 ? "ungrouped" : group_type_name(g.type)}, {"members", g.members}};
    if (g.candidate >= 0) gj["candidate"] = g.candidate;
    if (g.candidate >= 0 && is_grid(r.candidates[size_t(g.candidate)])) {
      // The rows with members in the group, and the longest of them.
      size_t rows = 0, columns = 0;
      for (const std::vector<uint32_t>& row : r.candidates[size_t(g.candidate)].rows) {
        size_t in = 0;
        for (uint32_t m : row) in += std::binary_search(g.members.begin(), g.members.end(), m);
        rows += in > 0, columns = std::max(columns, in);
      }
      gj["grid"] = {{"rows", rows}, {"columns", columns}};
    }
    j["groups"].push_back(gj);
  }
  j["energy"] = r.energy;
  j["seconds"] = r.seconds;
  return j.dump(indent);
}

}  // namespace formwerk::gestalt
