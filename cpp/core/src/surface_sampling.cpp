#include "formwerk/core/surface_sampling.h"

#include <algorithm>
#include <cmath>

#include "formwerk/core/error.h"

namespace formwerk {

std::vector<std::array<double, 3>> sample_surface(const Mesh& mesh, const std::vector<uint32_t>& triangles, size_t count,
                                                  Random& rng, std::vector<uint32_t>* sampled_triangles) {
  std::vector<uint32_t> all;
  const std::vector<uint32_t>* tris = &triangles;
  if (triangles.empty()) {
    all.resize(mesh.triangle_count());
    for (size_t t = 0; t < all.size(); ++t) all[t] = uint32_t(t);
    tris = &all;
  }
  std::vector<double> cumulative;
  cumulative.reserve(tris->size());
  double total = 0;
  for (uint32_t t : *tris) {
    if (t >= mesh.triangle_count()) throw Error("a triangle index is out of range");
    total += triangle_area(mesh, t);
    cumulative.push_back(total);
  }
  if (!(total > 0)) throw Error("cannot sample a surface without area");
  std::vector<std::array<double, 3>> out;
  out.reserve(count);
  if (sampled_triangles) sampled_triangles->clear();
  for (size_t i = 0; i < count; ++i) {
    const double r = rng.uniform() * total;
    const size_t k = std::min(size_t(std::upper_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin()), tris->size() - 1);
    const uint32_t t = (*tris)[k];
    if (sampled_triangles) sampled_triangles->push_back(t);
    // Uniform barycentric coordinates (square-root warp).
    const double s = std::sqrt(rng.uniform()), u = rng.uniform();
    const double w0 = 1 - s, w1 = s * (1 - u), w2 = s * u;
    std::array<double, 3> p{};
    for (int c = 0; c < 3; ++c)
      p[c] = w0 * mesh.positions[3 * mesh.triangles[3 * size_t(t)] + c] + w1 * mesh.positions[3 * mesh.triangles[3 * size_t(t) + 1] + c] +
             w2 * mesh.positions[3 * mesh.triangles[3 * size_t(t) + 2] + c];
    out.push_back(p);
  }
  return out;
}

}  // namespace formwerk
