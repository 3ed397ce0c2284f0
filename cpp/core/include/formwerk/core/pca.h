// Principal component analysis of a (weighted) point set.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace formwerk {

struct PcaResult {
  std::array<double, 3> mean{0, 0, 0};
  std::array<std::array<double, 3>, 3> axes{};  // unit eigenvectors, by descending eigenvalue;
                                                // right-handed (axes[2] = axes[0] x axes[1])
  std::array<double, 3> eigenvalues{0, 0, 0};   // variances along axes, descending, >= 0
};

// points: 3 floats per point; weights: empty (all 1) or one non-negative weight per point.
// Throws formwerk::Error for an empty set or weights that sum to zero.
PcaResult pca(const std::vector<float>& points, const std::vector<float>& weights = {});

struct Mesh;
// Area-weighted PCA of a surface: triangle centroids weighted by triangle area, plus the
// within-triangle covariance, so the result does not depend on tessellation density.
// element: -1 for the whole mesh, else only that element's triangles.
PcaResult surface_pca(const Mesh& mesh, int element = -1);
// The same over the given triangles.
PcaResult surface_pca(const Mesh& mesh, const std::vector<uint32_t>& triangles);

}  // namespace formwerk
