// Conjoining Gestalt groups (thesis Sec. 5.3.2, Eq. 5.4-5.7 and 5.12): one label per candidate
// group plus "ungrouped", data, smoothness and label costs, minimised by alpha-expansion with label
// costs; restarts with slightly varied thresholds keep the lowest energy.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/gestalt/candidates.h"
#include "formwerk/gestalt/elements.h"
#include "formwerk/gestalt/label_costs.h"
#include "formwerk/gestalt/proximity_graph.h"
#include "formwerk/gestalt/visibility.h"

namespace formwerk::gestalt {

struct GroupingOptions {
  ElementOptions elements;
  ProximityOptions proximity;
  CandidateOptions candidates;
  // Data costs are dimensionless: a proximity member's nearest Hausdorff distance in the group over
  // the graph's median edge distance, a similarity member's mean shape distance over ts, a
  // regularity member's distance to its ideal position over the mean step.
  double ungrouped_cost = 1.5;    // data cost of an element left alone
  double smoothness_weight = 0.1; // times the normalised inverse Hausdorff distance (Eq. 5.5)
  double label_weight = 1.0;      // times (base_label_cost + h_l), Eq. 5.4
  double base_label_cost = 1.0;   // every group label costs at least this (fewer, larger groups)
  // Visibility (Eq. 5.12): data costs x (1 - A(p)), label costs x (1 - tau-bar). Off: both factors 1.
  bool use_visibility = true;
  VisibilityOptions visibility;
  // A user direction (Fig. 5.22; need not be unit length; zero = none): a group whose main
  // direction (a regular path's, else its members' principal axis) makes the angle theta with it
  // has its data and label costs scaled by 1 - direction_weight x (2 a^2 - 1), a = cos(theta) x
  // its linearity (1 for a straight row, 1 - sqrt(l1 / l0) of its members' centroids otherwise),
  // at least 0.05: aligned rows win their conflicts, groups across it or without a direction lose.
  // The smoothness between neighbours side by side across the direction is scaled by
  // 1 - direction_weight x (1 - cos^8) of their offset's angle with it (diagonals count as across).
  Point3 preferred_direction{0, 0, 0};
  double direction_weight = 0.9;  // in [0, 1)
  int restarts = 3;               // threshold sets tried: 1, then x0.9 and x1.1 alternately
  int max_cycles = 30;            // alpha-expansion sweeps
  // Scenes with more elements are refused (the similarity and neighbour searches are quadratic):
  // a clear error instead of minutes of work.
  size_t max_elements = 5000;
};

struct Group {
  GroupType type = GroupType::proximity;  // singletons report proximity
  std::vector<uint32_t> members;          // element ids, ascending
  int32_t candidate = -1;                 // index into GroupingResult::candidates; -1 = ungrouped
};

struct GroupingResult {
  std::vector<Element> elements;
  ProximityGraph graph;
  std::vector<Candidate> candidates;      // of the winning restart (with their dominance)
  std::vector<double> element_visibility; // A(p) per element (all 0 without visibility)
  std::vector<int32_t> label;             // per element: candidate index, -1 = ungrouped
  std::vector<Group> groups;              // every element in exactly one group, singletons included
  double energy = 0;
  int restart = 0;                        // which threshold set won
  double seconds = 0;                     // wall time of the whole grouping
  // Labels the user's cut and join tools hold (per element: -2 free, -1 ungrouped, else a
  // candidate); every later conjoining of this grouping keeps them. Empty = none held.
  std::vector<int32_t> held;
};

// Elements, proximity graph, candidates and their conjoining. Throws formwerk::Error for an empty
// scene, one with more than max_elements elements, or absurd options.
GroupingResult group_elements(const Mesh& scene, const GroupingOptions& options = {});

// The main direction of a candidate: a regular path's first-to-last direction, else the principal
// axis of its members' centroids (unit length; zero for a single element).
Point3 group_direction(const std::vector<Element>& elements, const Candidate& candidate);

// How line-like a candidate is, in [0, 1]: 1 for a straight regular row (0.5 for a turning one),
// else 1 - sqrt(l1 / l0) of its members' centroids.
double group_linearity(const std::vector<Element>& elements, const Candidate& candidate);

// The labeling problem for given elements, graph and candidates (label i < candidates.size() is
// candidate i, the last label is "ungrouped"); exposed for tests and for reweighting by sketches.
// element_visibility: A(p) per element (Eq. 5.12), or empty for none; candidates' dominance is used
// as stored.
LabelingProblem grouping_problem(const std::vector<Element>& elements, const ProximityGraph& graph,
                                 const std::vector<Candidate>& candidates, const GroupingOptions& options,
                                 const std::vector<double>& element_visibility = {});

// A new conjoining of an existing grouping's candidates in which one candidate is what the user
// means (a sketch targets it): Eq. 5.13 sets each of its members' data cost for it to
// intent_weight (wc) x the cheapest of that member's conflicting labels (the other candidates that
// hold it, and "ungrouped"), so the group wins the graph cut. Should it still lose members, the cut
// is repeated with its label cost waived, and then with its members held to it (visibility can
// leave well-visible members' data costs near zero, so that smoothness outweighs any
// reweighting). The rest of the scene is conjoined anew around it, from the grouping's labelling.
// Throws formwerk::Error for a candidate out of range or wc outside [0, 1].
enum class IntentForce { reweighted, label_cost_waived, pinned };
const char* intent_force_name(IntentForce force);
struct Regrouping {
  std::vector<int32_t> label;  // per element: candidate index, -1 = ungrouped
  std::vector<Group> groups;   // as GroupingResult::groups
  double energy = 0;           // of the reweighted problem
  IntentForce intent = IntentForce::reweighted;  // what it took for the group to win
};
Regrouping regroup_with_intent(const GroupingResult& grouping, uint32_t candidate, const GroupingOptions& options = {},
                               double intent_weight = 0.2);

// The cut and join tools (Sec. 5.5.2), editing a grouping in place. join_elements makes the
// members one group (a new proximity candidate without label cost, or similarity when all are
// alike) and holds them to it; split_group divides a group into parts (each of 2 or more elements a
// new candidate of the group's type, a regular path cut into its sub-paths; single elements become
// ungrouped) and holds them. Both conjoin the rest of the scene anew around the held labels.
// Throws formwerk::Error for fewer than 2 members, a group out of range, or parts that do not
// partition the group into at least two non-empty parts.
void join_elements(GroupingResult& grouping, std::vector<uint32_t> members, const GroupingOptions& options = {});
void split_group(GroupingResult& grouping, size_t group, const std::vector<std::vector<uint32_t>>& parts,
                 const GroupingOptions& options = {});

// Groups (every element in one, singletons included, sorted by first member) of a labelling.
std::vector<Group> groups_of_labels(const std::vector<int32_t>& label, const std::vector<Candidate>& candidates);

// Per triangle of the scene: the index into result.groups of its element's group, -1 for triangles
// of no element (without area). For colouring a display of the scene.
std::vector<int32_t> triangle_groups(const GroupingResult& result, size_t triangle_count);

// The gestalt JSON of the CLI: elements, candidates, final groups and energy.
std::string grouping_json(const GroupingResult& result, int indent = -1);

}  // namespace formwerk::gestalt
