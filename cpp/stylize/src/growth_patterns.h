// Inside the stylize module only: the growth patterns of Sec. 4.5.1-4.5.2, built inside the
// segment's volume from its distance field rather than clipped.
#pragma once
#include <array>
#include <string>

#include "formwerk/core/mesh.h"
#include "formwerk/stylize/analysis.h"
#include "formwerk/stylize/patterns.h"
#include "formwerk/core/vec.h"

namespace formwerk::stylize {

// The pattern's frame: unit axes (the PCA axes, the second and third turned by the orientation)
// and the solid's extent along each.
struct PatternFrame {
  std::array<Vec3, 3> axes{};
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
};

// spirals, random_splines, space_colonization or voronoi; parts named prefix + index. Throws
// formwerk::Error for a segment too thin for the strands or a pattern that finds no room.
Mesh growth_pattern(const Mesh& solid, const SegmentAnalysis& analysis, const PatternFrame& frame, PatternKind kind,
                    const PatternOptions& options, const std::string& prefix);

}  // namespace formwerk::stylize
