// Uniform random points on a surface (area-weighted), seeded.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/core/random.h"

namespace formwerk {

// `count` points distributed uniformly by area over the given triangles (all triangles when the
// list is empty). Deterministic for a given generator state. `sampled_triangles`, when given,
// receives the triangle of each point (for its normal). Throws formwerk::Error when the
// triangles have no area or an index is out of range.
std::vector<std::array<double, 3>> sample_surface(const Mesh& mesh, const std::vector<uint32_t>& triangles, size_t count,
                                                  Random& rng, std::vector<uint32_t>* sampled_triangles = nullptr);

}  // namespace formwerk
