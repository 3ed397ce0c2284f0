// Abstraction operators on Gestalt groups (thesis Sec. 5.5.1). Each returns a new scene mesh in
// which the group's elements are replaced; every other element is kept as it was (same order),
// and the replacement is appended as one new element.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/gestalt/candidates.h"
#include "formwerk/gestalt/elements.h"

namespace formwerk::gestalt {

enum class EmbraceShape {
  box,          // the members' bounding box along their common PCA axes
  convex_hull,  // the convex hull of the members
};

// Embracing object: one closed shape around the members. Throws formwerk::Error for an empty or
// out-of-range member list, or members without volume (all coplanar: no hull).
Mesh embrace(const Mesh& scene, const std::vector<Element>& elements, const std::vector<uint32_t>& members,
             EmbraceShape shape, const std::string& name = "embraced");

struct SummarizeOptions {
  size_t count = 0;          // exemplars to keep; 0 = half of the group (at least 2)
  double min_feature = 0;    // mesh units: the gap between exemplars never falls below this
                             // (fewer exemplars are used instead), e.g. a printable feature size
};

// Visual summarization of a regularity group: fewer exemplars spaced evenly along the group's
// path, each a copy of the member nearest to its place, scaled along the path direction so the
// group keeps its extent. Throws formwerk::Error for a group that is not a regularity group with a
// path of at least 3 elements, or a count not below the group's size.
Mesh summarize(const Mesh& scene, const std::vector<Element>& elements, const Candidate& group,
               const SummarizeOptions& options = {});

}  // namespace formwerk::gestalt
