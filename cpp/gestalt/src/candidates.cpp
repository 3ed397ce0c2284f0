// Candidate groups. Label costs (Sec. 5.3.2), each made dimensionless:
// - proximity: the inverse density, (vol(CH) - sum vol(p)) / sum vol(p): empty space per unit of
//   matter (the thesis's vol(CH) - vol(union), relative to the matter so scenes of any scale compare);
// - similarity: the variance of the members' pairwise shape distances over ts^2;
// - regularity: inverse density x var(step) / (tl mean step)^2 x var(turn) / ta^2 / |members|.
#include "formwerk/gestalt/candidates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "formwerk/core/error.h"
#include "formwerk/core/parallel.h"
#include "formwerk/core/union_find.h"
#include "formwerk/core/vec.h"

namespace formwerk::gestalt {

namespace {

double angle(const Point3& a, const Point3& b) {
  const double d = norm(a) * norm(b);
  return d > 0 ? std::acos(std::clamp(dot(a, b) / d, -1.0, 1.0)) : 0.0;
}
// Angle between two undirected axes, in [0, pi/2].
double axis_angle(const Point3& a, const Point3& b) { return std::acos(std::clamp(std::fabs(dot(a, b)), 0.0, 1.0)); }


double variance(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  double m = 0, s = 0;
  for (double x : v) m += x;
  m /= double(v.size());
  for (double x : v) s += (x - m) * (x - m);
  return s / double(v.size());
}

double inverse_density(const std::vector<Element>& el, const std::vector<uint32_t>& members, CandidateCache& cache) {
  std::vector<uint32_t> key = members;
  std::sort(key.begin(), key.end());
  auto it = cache.hull_volume.find(key);
  const double hull = it != cache.hull_volume.end() ? it->second : (cache.hull_volume[key] = hull_volume(el, key));
  double vol = 0;
  for (uint32_t m : members) vol += el[m].volume;
  if (!(hull > 0) || !(vol > 0)) return 0;
  return std::max(0.0, (hull - vol) / vol);
}

// Elements with a well-defined main axis (not a cube or sphere).
bool has_main_axis(const Element& e) { return e.extents[0] > 1.2 * e.extents[1]; }

}  // namespace

const Point3* ideal_position(const Candidate& c, uint32_t element) {
  if (c.type != GroupType::regularity) return nullptr;
  const std::vector<uint32_t>& order = c.rows.empty() ? c.path : c.members;
  for (size_t i = 0; i < order.size() && i < c.ideal.size(); ++i)
    if (order[i] == element) return &c.ideal[i];
  return nullptr;
}

const char* group_type_name(GroupType t) {
  switch (t) {
    case GroupType::proximity: return "proximity";
    case GroupType::similarity: return "similarity";
    case GroupType::regularity: return "regularity";
  }
  return "?";
}

double hull_volume(const std::vector<Element>& el, const std::vector<uint32_t>& members) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  // Architectural parts are full of coplanar points, where the hull's filtered predicates fall back
  // to exact arithmetic (slow, above all in wasm without GMP). A deterministic perturbation far
  // below any modelling precision (1e-9 of the group's size) removes the degeneracies; the volume
  // changes by a relative 1e-9 at most.
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (uint32_t m : members)
    for (const Point3& p : el[m].hull_points)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-300});
  std::vector<K::Point_3> pts;
  uint64_t h = 0x9e3779b97f4a7c15ull;
  auto noise = [&] {
    h ^= h >> 12, h ^= h << 25, h ^= h >> 27;  // xorshift
    return (double((h * 0x2545f4914f6cdd1dull) >> 11) / 9007199254740992.0 - 0.5) * 1e-9 * size;
  };
  for (uint32_t m : members)
    for (const Point3& p : el[m].hull_points) {
      const double x = p[0] + noise(), y = p[1] + noise(), z = p[2] + noise();
      pts.emplace_back(x, y, z);
    }
  if (pts.size() < 4) return 0;
  try {
    CGAL::Surface_mesh<K::Point_3> hull;
    CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
    if (!CGAL::is_closed(hull) || hull.number_of_faces() < 4) return 0;  // coplanar points
    return std::fabs(CGAL::Polygon_mesh_processing::volume(hull));
  } catch (...) {
    return 0;
  }
}

void check_candidate_options(const CandidateOptions& o) {
  if (!(o.proximity_threshold > 0) || !(o.similarity_threshold > 0 && o.similarity_threshold <= 1) ||
      !(o.length_tolerance > 0 && o.length_tolerance < 1) || !(o.angle_tolerance > 0 && o.angle_tolerance < 1.6))
    throw Error("grouping thresholds out of range (tp > 0, 0 < ts <= 1, 0 < tl < 1, 0 < ta < pi/2)");
  if (o.min_regular < 3 || o.min_group < 2) throw Error("groups need at least 2 (regular: 3) elements");
  if (o.proximity_scales < 1 || o.proximity_scales > 16) throw Error("proximity scales must be between 1 and 16");
  if (!(o.max_turn >= 0 && o.max_turn <= 3.15)) throw Error("the largest turning angle must be in [0, pi] radians");
}

namespace {

// The candidates found so far, each (type, sorted members) once.
struct CandidateSet {
  std::vector<Candidate> out;
  std::set<std::pair<int, std::vector<uint32_t>>> seen;
  void add(Candidate c) {
    std::sort(c.members.begin(), c.members.end());
    if (seen.insert({int(c.type), c.members}).second) out.push_back(std::move(c));
  }
  bool has(GroupType type, const std::vector<uint32_t>& sorted_members) const { return seen.count({int(type), sorted_members}) > 0; }
};

// Proximity: connected under edges within tp x the median edge distance, and at finer scales
// (tp x median / 2^k): where large parts dominate the graph's distances (a stylobate under a
// colonnade), the median links the whole scene, while elements much nearer to each other than
// that (stacked plates) are a group of their own.
void proximity_groups(const std::vector<Element>& el, const ProximityGraph& g, const CandidateOptions& o,
                      CandidateCache& cache, CandidateSet& set) {
  const size_t n = el.size();
  std::vector<double> weights;
  for (const ProximityEdge& e : g.edges) weights.push_back(e.hausdorff);
  if (weights.empty()) return;
  std::nth_element(weights.begin(), weights.begin() + long(weights.size() / 2), weights.end());
  const double median = weights[weights.size() / 2];
  for (int level = 0; level < o.proximity_scales; ++level) {
    const double limit = o.proximity_threshold * median / double(1 << level);
    UnionFind sets(n);
    for (const ProximityEdge& e : g.edges)
      if (e.hausdorff <= limit) sets.unite(e.a, e.b);
    // Components in the order of their smallest element.
    std::vector<std::vector<uint32_t>> comp;
    std::map<uint32_t, size_t> index;
    for (uint32_t i = 0; i < n; ++i) {
      auto [it, fresh] = index.emplace(sets.find(i), comp.size());
      if (fresh) comp.emplace_back();
      comp[it->second].push_back(i);
    }
    for (auto& c : comp)
      if (c.size() >= o.min_group && c.size() < n && !set.has(GroupType::proximity, c)) {
        Candidate cand;
        cand.type = GroupType::proximity;
        cand.members = c;
        cand.label_cost = inverse_density(el, c, cache);
        set.add(std::move(cand));
      }
  }
}

// Which elements are alike: shape distance below ts, computed between shape classes (congruent
// copies are at distance 0). The pairwise distances (the quadratic part) are kept in the cache
// below a limit with room for restarts at other thresholds.
struct Likeness {
  std::vector<uint32_t> class_of;                     // per element; elements without a class get one of their own
  std::vector<std::vector<uint32_t>> similar_classes;  // per class: the classes similar to it (itself included), ascending
  std::vector<size_t> class_size;
  bool similar(uint32_t a, uint32_t b) const {
    const std::vector<uint32_t>& s = similar_classes[class_of[a]];
    return a != b && std::binary_search(s.begin(), s.end(), class_of[b]);
  }
  // Whether the element has any similar element.
  bool has_similar(uint32_t a) const {
    for (uint32_t c : similar_classes[class_of[a]])
      if (c != class_of[a] || class_size[c] > 1) return true;
    return false;
  }
};

Likeness likeness(const std::vector<Element>& el, const CandidateOptions& o, CandidateCache& cache) {
  const size_t n = el.size();
  Likeness like;
  int32_t classes = 0;
  for (const Element& e : el) classes = std::max(classes, e.shape_class + 1);
  like.class_of.resize(n);
  std::vector<uint32_t> first_of;
  std::vector<int32_t> class_first(size_t(classes), -1);
  for (uint32_t i = 0; i < n; ++i) {
    const int32_t c = el[i].shape_class;
    if (c >= 0 && class_first[size_t(c)] >= 0) {
      like.class_of[i] = uint32_t(class_first[size_t(c)]);
      continue;
    }
    like.class_of[i] = uint32_t(first_of.size());
    if (c >= 0) class_first[size_t(c)] = int32_t(first_of.size());
    first_of.push_back(i);
  }
  const size_t nc = first_of.size();
  if (cache.shape_limit < o.similarity_threshold || cache.shape_near.size() != nc) {
    cache.shape_limit = std::min(1.0, 1.5 * o.similarity_threshold);
    std::vector<std::vector<std::pair<uint32_t, double>>> upper(nc);
    parallel_for(nc, [&](size_t i) {
      for (size_t j = i + 1; j < nc; ++j) {
        const double d = shape_distance(el[first_of[i]], el[first_of[j]]);
        if (d < cache.shape_limit) upper[i].emplace_back(uint32_t(j), d);
      }
    });
    cache.shape_near.assign(nc, {});
    for (uint32_t i = 0; i < nc; ++i) {
      cache.shape_near[i].emplace_back(i, 0.0);
      for (const auto& [j, d] : upper[i]) cache.shape_near[i].emplace_back(j, d), cache.shape_near[j].emplace_back(i, d);
    }
    for (auto& v : cache.shape_near) std::sort(v.begin(), v.end());
  }
  like.similar_classes.assign(nc, {});
  like.class_size.assign(nc, 0);
  for (uint32_t i = 0; i < n; ++i) ++like.class_size[like.class_of[i]];
  for (uint32_t i = 0; i < nc; ++i)
    for (const auto& [j, d] : cache.shape_near[i])
      if (d < o.similarity_threshold) like.similar_classes[i].push_back(j);
  return like;
}

// Similarity: complete linkage under ts (every pair similar), by leader clustering in id order
// within the components of the similarity relation.
void similarity_groups(const std::vector<Element>& el, const CandidateOptions& o, const Likeness& like, CandidateSet& set) {
  std::vector<std::vector<uint32_t>> clusters;
  for (uint32_t i = 0; i < el.size(); ++i) {
    if (!like.has_similar(i)) continue;
    bool placed = false;
    for (size_t c = 0; c < clusters.size() && !placed; ++c) {
      bool all = true;
      for (uint32_t m : clusters[c])
        if (!like.similar(i, m)) {
          all = false;
          break;
        }
      if (all) clusters[c].push_back(i), placed = true;
    }
    if (!placed) clusters.push_back({i});
  }
  for (auto& c : clusters)
    if (c.size() >= o.min_group) {
      Candidate cand;
      cand.type = GroupType::similarity;
      cand.members = c;
      std::vector<double> d;
      for (size_t a = 0; a < c.size() && d.size() < 20000; ++a)
        for (size_t b = a + 1; b < c.size() && d.size() < 20000; ++b) d.push_back(shape_distance(el[c[a]], el[c[b]]));
      cand.label_cost = variance(d) / (o.similarity_threshold * o.similarity_threshold);
      set.add(std::move(cand));
    }
}

// A path traced from one directed edge, with its steps and turning angles.
struct TracedPath {
  std::vector<uint32_t> path;
  std::vector<double> steps, turns;
};

// Extends the path (start, second) greedily by the neighbour that deviates least from its mean step,
// turn and rotation between main axes (Eq. 5.2-5.3). `in_path` is all zero on entry and marks the path
// on return.
TracedPath trace_path(const std::vector<Element>& el, const std::vector<std::vector<uint32_t>>& nbr, const CandidateOptions& o,
                      const Likeness& like, uint32_t start, uint32_t second, std::vector<uint8_t>& in_path) {
  TracedPath t;
  std::vector<uint32_t>& path = t.path;
  path = {start, second};
  t.steps = {norm(sub(el[second].centroid, el[start].centroid))};
  std::vector<double> rotations;
  double step_sum = t.steps[0], turn_sum = 0, rotation_sum = 0;  // running sums for the means
  in_path[start] = in_path[second] = 1;
  while (true) {
    const uint32_t u = path[path.size() - 2], v = path.back();
    const Point3 ev = sub(el[v].centroid, el[u].centroid);
    const double mean_step = step_sum / double(t.steps.size());
    int64_t best = -1;
    double best_score = 1e300, best_turn = 0, best_rot = 0, best_len = 0;
    for (uint32_t w : nbr[v]) {
      if (in_path[w] || !like.similar(v, w)) continue;
      const Point3 ew = sub(el[w].centroid, el[v].centroid);
      const double len = norm(ew);
      if (std::fabs(len - mean_step) > o.length_tolerance * mean_step) continue;
      const double turn = angle(ev, ew);
      if (turn > o.max_turn) continue;
      double score = std::fabs(len - mean_step) / (o.length_tolerance * mean_step);
      if (!t.turns.empty()) {
        const double mean_turn = turn_sum / double(t.turns.size());
        if (std::fabs(turn - mean_turn) > o.angle_tolerance) continue;
        score += std::fabs(turn - mean_turn) / o.angle_tolerance;
        // A consistent spiral keeps the angle over two steps too (a zig-zag does not).
        if (path.size() >= 3) {
          const Point3 eu = sub(el[u].centroid, el[path[path.size() - 3]].centroid);
          const double two = angle(eu, ew), mean_two = 2 * mean_turn;
          if (mean_turn > o.angle_tolerance && std::fabs(two - mean_two) > 2 * o.angle_tolerance) continue;
        }
      }
      double rot = 0;
      if (has_main_axis(el[v]) && has_main_axis(el[w])) {
        rot = axis_angle(el[v].axes[0], el[w].axes[0]);
        if (!rotations.empty()) {
          const double mean_rot = rotation_sum / double(rotations.size());
          if (std::fabs(rot - mean_rot) > o.angle_tolerance) continue;
        }
      }
      if (score < best_score) best = w, best_score = score, best_turn = turn, best_rot = rot, best_len = len;
    }
    if (best < 0) break;
    path.push_back(uint32_t(best));
    in_path[size_t(best)] = 1;
    t.steps.push_back(best_len);
    t.turns.push_back(best_turn);
    step_sum += best_len, turn_sum += best_turn;
    if (has_main_axis(el[v]) && has_main_axis(el[size_t(best)])) rotations.push_back(best_rot), rotation_sum += best_rot;
  }
  return t;
}

// A traced path as a regularity candidate: its mean step and turn, ideal positions (a straight row
// is the least-squares line over the path index; a turning path puts each element one mean step
// from its predecessor along the actual direction) and label cost without the inverse density.
Candidate regular_path(const std::vector<Element>& el, const CandidateOptions& o, TracedPath t) {
  Candidate c;
  c.type = GroupType::regularity;
  const std::vector<uint32_t>& path = t.path;
  c.path = path;
  c.members = path;
  c.mean_step = std::accumulate(t.steps.begin(), t.steps.end(), 0.0) / double(t.steps.size());
  c.mean_turn = t.turns.empty() ? 0.0 : std::accumulate(t.turns.begin(), t.turns.end(), 0.0) / double(t.turns.size());
  const size_t m = path.size();
  c.ideal.resize(m);
  if (c.mean_turn <= o.angle_tolerance) {
    double si = 0, sii = 0;
    Point3 sp{0, 0, 0}, sip{0, 0, 0};
    for (size_t i = 0; i < m; ++i)
      for (int k = 0; k < 3; ++k) sp[k] += el[path[i]].centroid[k], sip[k] += double(i) * el[path[i]].centroid[k];
    for (size_t i = 0; i < m; ++i) si += double(i), sii += double(i) * double(i);
    const double den = double(m) * sii - si * si;
    for (int k = 0; k < 3; ++k) {
      const double b = (double(m) * sip[k] - si * sp[k]) / den, a = (sp[k] - b * si) / double(m);
      for (size_t i = 0; i < m; ++i) c.ideal[i][k] = a + b * double(i);
    }
  } else {
    c.ideal[0] = el[path[0]].centroid;
    for (size_t i = 1; i < m; ++i) {
      const Point3 d = sub(el[path[i]].centroid, el[path[i - 1]].centroid);
      const double l = norm(d);
      for (int k = 0; k < 3; ++k) c.ideal[i][k] = el[path[i - 1]].centroid[k] + (l > 0 ? d[k] / l * c.mean_step : 0.0);
    }
  }
  const double step_var = variance(t.steps) / std::pow(o.length_tolerance * c.mean_step, 2);
  const double turn_var = variance(t.turns) / (o.angle_tolerance * o.angle_tolerance);
  c.label_cost = step_var * turn_var / double(m);
  return c;
}

// The maximal paths, in their order: exact repeats go first (the same row is found from each of its
// edges in both directions), then a path whose members all lie in a longer (or equal, earlier) one.
std::vector<Candidate> maximal_paths(std::vector<Candidate> paths) {
  std::set<std::vector<uint32_t>> once;
  std::vector<Candidate> unique;
  for (Candidate& c : paths) {
    std::vector<uint32_t> key = c.members;
    std::sort(key.begin(), key.end());
    if (once.insert(std::move(key)).second) unique.push_back(std::move(c));
  }
  std::vector<std::vector<uint32_t>> sorted(unique.size());
  for (size_t i = 0; i < unique.size(); ++i) {
    sorted[i] = unique[i].members;
    std::sort(sorted[i].begin(), sorted[i].end());
  }
  std::vector<size_t> order(unique.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return sorted[a].size() > sorted[b].size(); });
  std::vector<size_t> kept;
  for (size_t i : order) {
    bool contained = false;
    for (size_t k : kept)
      if (std::includes(sorted[k].begin(), sorted[k].end(), sorted[i].begin(), sorted[i].end())) {
        contained = true;
        break;
      }
    if (!contained) kept.push_back(i);
  }
  std::sort(kept.begin(), kept.end());
  std::vector<Candidate> out;
  for (size_t i : kept) out.push_back(std::move(unique[i]));
  return out;
}

// Regularity: paths in G with near-constant step length and turning angle, similar elements and
// near-constant rotation between consecutive main axes, started from every directed edge; the
// maximal ones are kept, their label cost times the inverse density.
void regular_path_groups(const std::vector<Element>& el, const ProximityGraph& g, const CandidateOptions& o,
                         const Likeness& like, CandidateCache& cache, CandidateSet& set) {
  const size_t n = el.size();
  std::vector<std::vector<uint32_t>> nbr(n);
  for (const ProximityEdge& e : g.edges) nbr[e.a].push_back(e.b), nbr[e.b].push_back(e.a);
  std::vector<Candidate> paths;
  std::vector<uint8_t> in_path(n, 0);
  for (uint32_t start = 0; start < n; ++start)
    for (uint32_t second : nbr[start]) {
      if (!like.similar(start, second)) continue;
      TracedPath t = trace_path(el, nbr, o, like, start, second, in_path);
      for (uint32_t m : t.path) in_path[m] = 0;
      if (t.path.size() < o.min_regular) continue;
      paths.push_back(regular_path(el, o, std::move(t)));
    }
  for (Candidate& c : maximal_paths(std::move(paths))) {
    if (c.label_cost > 0) c.label_cost *= inverse_density(el, c.path, cache);
    set.add(std::move(c));
  }
}

// The least-squares lattice through the grid's elements: centroid = origin + i a + j b, as
// {origin, a, b}; false when the normal equations are singular.
bool fit_lattice(const std::vector<Element>& el, const std::map<std::pair<long, long>, uint32_t>& grid, Point3 X[3]) {
  double M[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, R[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (const auto& [q, e] : grid) {
    const double f[3] = {1.0, double(q.first), double(q.second)};
    const Point3& c = el[e].centroid;
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) M[r][k] += f[r] * f[k];
      for (int k = 0; k < 3; ++k) R[r][k] += f[r] * c[size_t(k)];
    }
  }
  // Solve M X = R (3 x 3, symmetric positive definite for a 2-D lattice) by Cramer's rule.
  auto det3 = [](const double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double D = det3(M);
  if (!(std::fabs(D) > 0)) return false;
  for (int unknown = 0; unknown < 3; ++unknown)
    for (int k = 0; k < 3; ++k) {
      double T[3][3];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) T[r][c] = c == unknown ? R[r][k] : M[r][c];
      X[unknown][size_t(k)] = det3(T) / D;
    }
  return true;
}

// The grid a straight row seeds (see grid_groups), or false.
bool grid_from_row(const std::vector<Element>& el, const CandidateOptions& o, const Likeness& like, const std::vector<Candidate>& rows,
                   const std::vector<size_t>& straight, const std::vector<Point3>& dir, size_t r0, Candidate& c) {
  const Candidate& seed = rows[r0];
  const Point3 u = dir[r0], o0 = seed.ideal.front();
  const double step = seed.mean_step;
  const uint32_t ref = seed.path.front();
  auto alike = [&](uint32_t e) { return e == ref || like.similar(e, ref); };
  // The second lattice vector: the nearest offset of a parallel row of the same step and elements.
  Point3 v{0, 0, 0};
  double best = 1e300;
  for (size_t r : straight) {
    if (r == r0 || axis_angle(dir[r], u) > o.angle_tolerance || std::fabs(rows[r].mean_step - step) > o.length_tolerance * step ||
        !alike(rows[r].path.front()))
      continue;
    for (const Point3& q : rows[r].ideal) {
      const Point3 d = sub(q, o0);
      const double t = dot(d, u) / step, whole = std::round(t);
      if (std::fabs(t - whole) > o.length_tolerance) continue;  // a staggered row
      const Point3 off{d[0] - whole * step * u[0], d[1] - whole * step * u[1], d[2] - whole * step * u[2]};
      const double l = norm(off);
      if (l > o.length_tolerance * step && l < best) best = l, v = off;
    }
  }
  if (!(best < 1e300) || angle(v, u) < 0.25 * kPi) return false;
  const Point3 a{step * u[0], step * u[1], step * u[2]};
  const double aa = dot(a, a), ab = dot(a, v), bb = dot(v, v), det = aa * bb - ab * ab;
  if (!(det > 0)) return false;
  // Every element like the row's at a lattice node within tl of a step.
  const double tol = o.length_tolerance * std::min(step, std::sqrt(bb));
  std::map<std::pair<long, long>, std::pair<double, uint32_t>> node;  // (i, j) -> (residual, element)
  for (uint32_t e = 0; e < el.size(); ++e) {
    if (!alike(e)) continue;
    const Point3 d = sub(el[e].centroid, o0);
    const double x = (bb * dot(a, d) - ab * dot(v, d)) / det, y = (aa * dot(v, d) - ab * dot(a, d)) / det;
    const long i = std::lround(x), j = std::lround(y);
    const Point3 res{d[0] - i * a[0] - j * v[0], d[1] - i * a[1] - j * v[1], d[2] - i * a[2] - j * v[2]};
    const double r = norm(res);
    if (r > tol) continue;
    auto [it, fresh] = node.emplace(std::make_pair(i, j), std::make_pair(r, e));
    if (!fresh && r < it->second.first) it->second = {r, e};
  }
  // The occupied nodes connected to the seed's first element along the lattice axes, across
  // single holes too (a column of doors does not split a window grid).
  if (!node.count({0, 0})) return false;
  std::map<std::pair<long, long>, uint32_t> grid;
  std::vector<std::pair<long, long>> stack{{0, 0}};
  while (!stack.empty()) {
    const auto q = stack.back();
    stack.pop_back();
    const auto at = node.find(q);
    if (at == node.end() || !grid.emplace(q, at->second.second).second) continue;
    for (long hop : {1L, 2L})
      for (const auto& [di, dj] : {std::make_pair(hop, 0L), std::make_pair(-hop, 0L), std::make_pair(0L, hop), std::make_pair(0L, -hop)})
        stack.push_back({q.first + di, q.second + dj});
  }
  // Rows run along the family with the longer rows (a facade's floors rather than its window
  // columns), whichever row seeded the grid.
  std::map<long, std::vector<std::pair<long, uint32_t>>> by_row, by_column;
  for (const auto& [q, e] : grid) by_row[q.second].push_back({q.first, e}), by_column[q.first].push_back({q.second, e});
  size_t longest = 0, tallest = 0;
  for (const auto& [j, row] : by_row) longest = std::max(longest, row.size());
  for (const auto& [i, column] : by_column) tallest = std::max(tallest, column.size());
  const bool swap = tallest > longest;
  if (swap) std::swap(by_row, by_column), std::swap(longest, tallest);
  if (by_row.size() < 2 || longest < 3 || grid.size() < std::max<size_t>(o.min_grid, 4)) return false;
  Point3 X[3];  // origin, a, b
  if (!fit_lattice(el, grid, X)) return false;
  c = Candidate{};
  c.type = GroupType::regularity;
  for (const auto& [j, row] : by_row) {
    c.rows.emplace_back();
    for (const auto& [i, e] : row) c.rows.back().push_back(e), c.members.push_back(e);
  }
  std::sort(c.members.begin(), c.members.end());
  std::map<uint32_t, std::pair<long, long>> index_of;
  for (const auto& [q, e] : grid) index_of[e] = q;
  double r2 = 0;
  for (uint32_t e : c.members) {
    const auto [i, j] = index_of[e];
    Point3 p;
    for (int k = 0; k < 3; ++k) p[size_t(k)] = X[0][size_t(k)] + double(i) * X[1][size_t(k)] + double(j) * X[2][size_t(k)];
    c.ideal.push_back(p);
    const double r = norm(sub(el[e].centroid, p));
    r2 += r * r;
  }
  c.lattice = swap ? std::array<Point3, 2>{X[2], X[1]} : std::array<Point3, 2>{X[1], X[2]};
  c.mean_step = norm(c.lattice[0]);
  c.mean_turn = 0;
  r2 /= double(c.members.size());
  c.label_cost = r2 / std::pow(o.length_tolerance * c.mean_step, 2) / double(c.members.size());
  return true;
}

// Grids: two families of rows (Nan et al.; Sec. 5.3.1). A straight row seeds a lattice: its step
// along the row, and from row to row the nearest offset of a parallel row of the same step and
// elements (reduced modulo the row step; rows shifted by a fraction of a step do not count).
// Every element like the row's lies at a lattice node within tl of a step or is no member; the
// grid is the 4-connected set of occupied nodes around the seed row (holes, such as doors in a
// window grid, are allowed).
void grid_groups(const std::vector<Element>& el, const CandidateOptions& o, const Likeness& like, CandidateCache& cache,
                 CandidateSet& set) {
  if (o.min_grid == 0) return;
  const std::vector<Candidate>& rows = set.out;
  std::vector<size_t> straight;
  for (size_t i = 0; i < rows.size(); ++i)
    if (rows[i].type == GroupType::regularity && rows[i].path.size() >= 3 && rows[i].mean_turn <= o.angle_tolerance) straight.push_back(i);
  std::vector<Point3> dir(rows.size());
  for (size_t r : straight) {
    const Point3 d = sub(rows[r].ideal.back(), rows[r].ideal.front());
    const double l = norm(d);
    dir[r] = l > 0 ? Point3{d[0] / l, d[1] / l, d[2] / l} : Point3{0, 0, 0};
  }
  std::vector<Candidate> grids;
  for (size_t r0 : straight) {
    const Candidate& seed = rows[r0];
    const double step = seed.mean_step;
    // A row of a grid found already (one of its lattice steps) would find that grid again.
    bool known = false;
    for (const Candidate& gr : grids) {
      bool inside = true;
      for (uint32_t m : seed.path) inside = inside && std::binary_search(gr.members.begin(), gr.members.end(), m);
      for (const Point3& l : gr.lattice)
        known = known || (inside && axis_angle(l, dir[r0]) <= o.angle_tolerance && std::fabs(norm(l) - step) <= o.length_tolerance * step);
    }
    if (known) continue;
    Candidate c;
    if (!grid_from_row(el, o, like, rows, straight, dir, r0, c)) continue;
    if (c.label_cost > 0) c.label_cost *= inverse_density(el, c.members, cache);
    grids.push_back(std::move(c));
  }
  for (Candidate& c : grids) set.add(std::move(c));
}

}  // namespace

std::vector<Candidate> candidate_groups(const std::vector<Element>& el, const ProximityGraph& g, const CandidateOptions& o,
                                        CandidateCache* shared) {
  check_candidate_options(o);
  CandidateCache local;
  CandidateCache& cache = shared ? *shared : local;
  if (g.incident.size() != el.size()) throw Error("the proximity graph does not match the elements");
  CandidateSet set;
  proximity_groups(el, g, o, cache, set);
  const Likeness like = likeness(el, o, cache);
  similarity_groups(el, o, like, set);
  regular_path_groups(el, g, o, like, cache, set);
  grid_groups(el, o, like, cache, set);
  // A regular path says more than a similarity group of the same members (its members are alike
  // and also evenly placed): the similarity duplicate goes, so that the two cannot tie.
  std::vector<Candidate>& out = set.out;
  std::set<std::vector<uint32_t>> regular;
  for (const Candidate& c : out)
    if (c.type == GroupType::regularity) regular.insert(c.members);
  out.erase(std::remove_if(out.begin(), out.end(),
                           [&](const Candidate& c) { return c.type == GroupType::similarity && regular.count(c.members); }),
            out.end());
  return std::move(out);
}

}  // namespace formwerk::gestalt
