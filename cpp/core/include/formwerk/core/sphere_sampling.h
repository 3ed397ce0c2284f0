// Poisson-disk sampling of view directions on the unit sphere (thesis Sec. 3.4 and 5.4 use a
// minimum geodesic distance of 0.1).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace formwerk {

struct SphereSamplingOptions {
  double min_geodesic_distance = 0.1;  // radians on the unit sphere (thesis: 0.1)
  uint64_t seed = 1;                   // same seed, same directions
  bool upper_hemisphere_only = false;  // keep only directions with y >= 0 (y is up)
  int max_failed_attempts = 5000;      // dart throwing stops after this many rejections in a row
  size_t max_samples = 100000;         // hard cap against absurd distances
};

// Unit vectors, pairwise geodesic distance >= min_geodesic_distance, maximal up to the dart-throwing
// termination rule. Throws formwerk::Error if min_geodesic_distance is not in (0, pi].
std::vector<std::array<double, 3>> poisson_disk_sphere(const SphereSamplingOptions& options = {});

}  // namespace formwerk
