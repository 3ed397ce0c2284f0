// Automatic abstraction and levels of detail (thesis Sec. 5.5.2 "Automatic Abstraction", 5.6.3 and
// 5.7.2): within a region of the scene (a lasso's elements, or all), Gestalt groups are abstracted
// one after another - proximity and similarity groups embraced, regularity groups summarised (or
// put on a base plate when they are thin), the more occluded a group the fewer exemplars kept -
// and the scene regrouped after each step, until it has no more than a target number of elements.
// Each step takes the largest conjoined group inside the region, or, when the region cuts through
// them all, the largest candidate group inside it.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/gestalt/grouping.h"
#include "formwerk/gestalt/operators.h"
#include "formwerk/gestalt/sketch.h"

namespace formwerk::gestalt {

struct AutoAbstractionOptions {
  size_t target_elements = 0;   // stop once the scene has at most this many elements (> 0)
  // A summarisation keeps keep x (0.5 + 0.5 x the members' mean visibility A(p)) of a group's
  // elements (at least 2): a fully visible row of 12 keeps 6, a hidden one 3.
  double keep = 0.5;
  std::vector<uint32_t> region; // element ids of the input that may be abstracted; empty = all.
                                // What replaces region elements stays in the region.
  EmbraceShape embrace_shape = EmbraceShape::convex_hull;  // box where the hull is flat
  double min_feature = 0;       // summarisation: smallest gap between exemplars, mesh units
  // A regularity group whose members are thinner than this fraction of their length and which
  // lies in a plane gets a base shape (bas-relief) instead of narrower exemplars.
  double thin = 0.12;
  double relief = 0.3;          // base shape: depth kept by the bas-relief
  // Embracing is for elements close together (Sec. 5.5.1): a group is embraced only when its
  // members form one cluster linking those within this x their median size (largest extent).
  double embrace_gap = 1.0;
  int max_steps = 200;
};

struct AbstractionStep {
  AbstractionOperator op = AbstractionOperator::embrace;
  GroupType type = GroupType::proximity;
  std::vector<std::string> members;  // names of the elements abstracted
  size_t exemplars = 0;              // summarisation: kept
  double visibility = 0;             // the members' mean A(p)
  size_t elements_after = 0;
  double seconds = 0;                // grouping and operator of this step
};

struct AutoAbstractionResult {
  Mesh mesh;
  std::vector<AbstractionStep> steps;
  size_t elements_before = 0, elements_after = 0;
  bool reached = false;              // elements_after <= target_elements
  double seconds = 0;
};

// progress(step, elements): called before each step; return false to stop (cancel) early, which
// keeps the steps done so far. Throws formwerk::Error for absurd options or a region element out
// of range.
// first: the scene's grouping to start from (e.g. with the user's cuts and joins), else it is
// grouped here; later steps regroup the abstracted scene.
AutoAbstractionResult auto_abstract(const Mesh& scene, const GroupingOptions& grouping, const AutoAbstractionOptions& options,
                                    const std::function<bool(int, size_t)>& progress = {}, const GroupingResult* first = nullptr);

// The elements a lasso encloses: those whose centroid projects inside the polygon of the sketch's
// strokes (all points in drawing order, closed from the last to the first), seen through the
// sketch's camera. Throws formwerk::Error for a sketch with fewer than 3 points.
std::vector<uint32_t> elements_in_lasso(const std::vector<Element>& elements, const Sketch& lasso);

// The cut tool: every group of several elements that the stroke's line (first to last point) passes
// through - its members' projected centroids on both sides and the stroke's segment crossing their
// bounding rectangle - is split into the two sides (split_group). Returns how many groups were
// cut. Throws formwerk::Error for a stroke without length.
size_t cut_groups(GroupingResult& grouping, const Sketch& cut, const GroupingOptions& options = {});

// The join tool: the elements a lasso encloses become one group (join_elements). Returns their ids.
// Throws formwerk::Error when it encloses fewer than 2 elements.
std::vector<uint32_t> join_lassoed(GroupingResult& grouping, const Sketch& lasso, const GroupingOptions& options = {});

std::string auto_abstraction_json(const AutoAbstractionResult& result, int indent = 1);

}  // namespace formwerk::gestalt
