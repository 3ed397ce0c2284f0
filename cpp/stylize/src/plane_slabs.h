// Inside the stylize module only: the frame every pattern is placed in, and the slabs of the plane
// patterns, shared by apply_pattern (which cuts them with rounded arithmetic for display) and the
// printable assembly (which cuts them exactly).
#pragma once
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/stylize/analysis.h"
#include "formwerk/stylize/patterns.h"
#include "growth_patterns.h"
#include "formwerk/core/vec.h"

namespace formwerk::stylize {

// Checks the options as apply_pattern does (throws formwerk::Error) and returns the pattern's
// frame: the PCA axes (the second and third turned by the orientation; plane patterns: aligned
// families first) and the solid's extent along each.
PatternFrame pattern_frame(const Mesh& solid, const SegmentAnalysis& analysis, PatternKind kind, const PatternOptions& options);

bool is_plane_pattern(PatternKind kind);

// The region lo <= normal . x <= hi (normal unit).
struct Slab {
  Vec3 normal{0, 0, 1};
  double lo = 0, hi = 0;
};

// The slabs of a parallel, crossed or orthogonal planes pattern, family by family; `frame`, if
// given, receives the pattern's frame.
std::vector<Slab> plane_slabs(const Mesh& solid, const SegmentAnalysis& analysis, PatternKind kind, const PatternOptions& options,
                              PatternFrame* frame = nullptr);

}  // namespace formwerk::stylize
