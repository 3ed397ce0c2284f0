// Poisson-disk sampling on the unit sphere by dart throwing (Cook 1986) with a cell grid over
// (z, phi) so that each candidate is tested only against nearby accepted samples.
#include "formwerk/core/sphere_sampling.h"

#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/vec.h"

namespace formwerk {

std::vector<std::array<double, 3>> poisson_disk_sphere(const SphereSamplingOptions& o) {
  const double r = o.min_geodesic_distance;
  if (!(r > 0) || !(r <= kPi)) throw Error("minimum geodesic distance must be in (0, kPi] radians");
  if (o.max_failed_attempts < 1) throw Error("max_failed_attempts must be at least 1");
  // Chord length equivalent of the geodesic distance: |a - b| = 2 sin(r / 2).
  const double min_dot = std::cos(r);
  Random rng(o.seed);
  std::vector<std::array<double, 3>> out;
  // Grid over the sphere: cubes of side r in 3-D, hashed; a neighbour within geodesic distance r
  // is within chord distance < r, so it lies in one of the 27 surrounding cells.
  const double cell = std::max(r, 2.0 / 64);  // at most 66^3 cells
  const int n = int(std::ceil(2.0 / cell)) + 2;
  std::vector<std::vector<uint32_t>> grid(size_t(n) * n * n);
  auto index = [&](double x) { return std::min(n - 1, std::max(0, int((x + 1.0) / cell))); };
  int failures = 0;
  while (failures < o.max_failed_attempts && out.size() < o.max_samples) {
    const double u = rng.uniform();
    const double v = rng.uniform();
    const double z = 2.0 * u - 1.0;
    const double phi = 2.0 * kPi * v;
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    // y is up in Formwerk, so the hemisphere test is on the second coordinate.
    std::array<double, 3> d{s * std::cos(phi), z, s * std::sin(phi)};
    if (o.upper_hemisphere_only && d[1] < 0) d[1] = -d[1];
    int ix = index(d[0]), iy = index(d[1]), iz = index(d[2]);
    bool ok = true;
    for (int dx = -1; dx <= 1 && ok; ++dx)
      for (int dy = -1; dy <= 1 && ok; ++dy)
        for (int dz = -1; dz <= 1 && ok; ++dz) {
          int x = ix + dx, y = iy + dy, w = iz + dz;
          if (x < 0 || y < 0 || w < 0 || x >= n || y >= n || w >= n) continue;
          for (uint32_t j : grid[(size_t(x) * n + y) * n + w]) {
            const auto& q = out[j];
            if (d[0] * q[0] + d[1] * q[1] + d[2] * q[2] > min_dot) {
              ok = false;
              break;
            }
          }
        }
    if (!ok) {
      ++failures;
      continue;
    }
    failures = 0;
    grid[(size_t(ix) * n + iy) * n + iz].push_back(uint32_t(out.size()));
    out.push_back(d);
  }
  return out;
}

}  // namespace formwerk
