// Candidate Gestalt groups (thesis Sec. 5.3.1): proximity, similarity and regularity groups found
// on the proximity graph, each with its label cost (Sec. 5.3.2). Candidates overlap; the
// conjoining step (grouping.h) picks one group per element.
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "formwerk/gestalt/elements.h"
#include "formwerk/gestalt/proximity_graph.h"

namespace formwerk::gestalt {

enum class GroupType { proximity, similarity, regularity };
const char* group_type_name(GroupType t);

struct CandidateOptions {
  // tp: proximity groups are connected under edges whose Hausdorff distance is at most this times
  // the graph's median edge distance.
  double proximity_threshold = 1.0;
  // Proximity groups are also taken at finer scales, tp / 2, tp / 4, ...: this many scales in all
  // (1 = the threshold alone).
  int proximity_scales = 3;
  // ts: elements are similar when their shape distance (elements.h) is below this.
  double similarity_threshold = 0.06;
  // tl: along a regular path every step length is within this fraction of the path's mean step.
  double length_tolerance = 0.1;
  // ta: every turning angle is within this of the path's mean turning angle (radians; 5 degrees),
  // and the angle between consecutive elements' main axes within this of its mean.
  double angle_tolerance = 0.0873;
  // Largest turning angle of a regular path (radians): sharper turns, such as the corners of a
  // grid, do not continue one pattern.
  double max_turn = 0.8;
  size_t min_regular = 3;  // elements of a regularity group, at least
  // Grids: two or more parallel rows of similar elements at equal steps whose rows are evenly
  // offset, with at least this many members (and three along a row). 0 = no grids.
  size_t min_grid = 6;
  size_t min_group = 2;    // elements of a proximity or similarity group, at least
};

struct Candidate {
  GroupType type = GroupType::proximity;
  std::vector<uint32_t> members;  // element ids, ascending
  // Regularity groups: members in path order, the perfectly regular positions (mean step and mean
  // turn from the first element) and the path's statistics.
  // Grids (two families of straight rows, Sec. 5.3.1) are regularity groups too: their `rows`
  // (members in lattice order, row by row along the first family; a row may have holes), `path`
  // empty, `ideal` the lattice positions in `members` order, `lattice` the two step vectors
  // (along a row, from row to row), mean_step the length of the first.
  std::vector<uint32_t> path;
  std::vector<Point3> ideal;
  std::vector<std::vector<uint32_t>> rows;
  std::array<Point3, 2> lattice{};
  double mean_step = 0;           // mesh units
  double mean_turn = 0;           // radians
  double label_cost = 0;          // h_l of Sec. 5.3.2 (normalised, see candidates.cpp)
  double dominance = 0;           // average group dominance tau-bar, Eq. 5.10 (0 until measured)
};

// What candidate searches over the same elements share (restarts with varied thresholds, later
// sketches): pairwise shape distances below `shape_limit` between shape classes (elements.h;
// congruent copies are one class, an element without a class is one of its own; classes are
// numbered by their first element), and hull volumes by member set. Filled on first use; only
// valid for one element list.
struct CandidateCache {
  double shape_limit = -1;                                          // distances kept below this
  std::vector<std::vector<std::pair<uint32_t, double>>> shape_near;  // per class: (class, d), ascending
  std::map<std::vector<uint32_t>, double> hull_volume;             // sorted members -> volume
};

// A grid: a regularity group of rows (see Candidate).
inline bool is_grid(const Candidate& c) { return c.type == GroupType::regularity && !c.rows.empty(); }

// The perfectly regular position of a regularity group's member (path or grid), or null for an
// element that is not one of its members or a group of another type.
const Point3* ideal_position(const Candidate& c, uint32_t element);

// Deterministic; candidates with the same type and members are reported once, and a regularity
// path contained in a longer one is dropped. Throws formwerk::Error for absurd thresholds or a
// graph that does not match the elements.
std::vector<Candidate> candidate_groups(const std::vector<Element>& elements, const ProximityGraph& graph,
                                        const CandidateOptions& options = {}, CandidateCache* cache = nullptr);

// Throws formwerk::Error for thresholds out of range.
void check_candidate_options(const CandidateOptions& options);

// Volume of the convex hull of the members (their hull points), mesh units^3, through CGAL; 0 for
// coplanar or fewer than four points.
double hull_volume(const std::vector<Element>& elements, const std::vector<uint32_t>& members);

}  // namespace formwerk::gestalt
