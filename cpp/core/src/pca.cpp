#include "formwerk/core/pca.h"

#include <Eigen/Dense>
#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/mesh.h"

namespace formwerk {

namespace {
PcaResult from_moments(const Eigen::Vector3d& mean, const Eigen::Matrix3d& cov) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  PcaResult r;
  for (int k = 0; k < 3; ++k) r.mean[k] = mean[k];
  // Eigen sorts ascending; we report descending.
  for (int i = 0; i < 3; ++i) {
    r.eigenvalues[i] = std::max(0.0, es.eigenvalues()[2 - i]);
    Eigen::Vector3d a = es.eigenvectors().col(2 - i);
    // Deterministic sign: the largest-magnitude component is positive.
    int m = 0;
    for (int k = 1; k < 3; ++k)
      if (std::fabs(a[k]) > std::fabs(a[m])) m = k;
    if (a[m] < 0) a = -a;
    for (int k = 0; k < 3; ++k) r.axes[i][k] = a[k];
  }
  Eigen::Vector3d a0(r.axes[0][0], r.axes[0][1], r.axes[0][2]);
  Eigen::Vector3d a1(r.axes[1][0], r.axes[1][1], r.axes[1][2]);
  Eigen::Vector3d a2 = a0.cross(a1);
  for (int k = 0; k < 3; ++k) r.axes[2][k] = a2[k];
  return r;
}
}  // namespace

PcaResult pca(const std::vector<float>& points, const std::vector<float>& weights) {
  const size_t n = points.size() / 3;
  if (n == 0) throw Error("PCA needs at least one point");
  if (!weights.empty() && weights.size() != n) throw Error("PCA weights must match the points");
  double wsum = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    double w = weights.empty() ? 1.0 : weights[i];
    if (!(w >= 0)) throw Error("PCA weights must be non-negative");
    mean += w * Eigen::Vector3d(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
    wsum += w;
  }
  if (!(wsum > 0)) throw Error("PCA weights sum to zero");
  mean /= wsum;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    double w = weights.empty() ? 1.0 : weights[i];
    Eigen::Vector3d d = Eigen::Vector3d(points[3 * i], points[3 * i + 1], points[3 * i + 2]) - mean;
    cov += w * d * d.transpose();
  }
  return from_moments(mean, cov / wsum);
}

namespace {
template <class Each>
PcaResult surface_moments(const Mesh& mesh, Each each_triangle) {
  // Exact second moments of uniformly distributed points on each triangle:
  // E[x x^T] over a triangle = (sum_i p_i p_i^T + (sum p)(sum p)^T) / 12.
  double area_sum = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  each_triangle([&](size_t t) {
    Eigen::Vector3d p[3];
    for (int i = 0; i < 3; ++i) {
      uint32_t v = mesh.triangles[3 * t + i];
      p[i] = Eigen::Vector3d(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]);
    }
    double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (area <= 0) return;
    Eigen::Vector3d s = p[0] + p[1] + p[2];
    first += area * s / 3.0;
    Eigen::Matrix3d m = s * s.transpose();
    for (int i = 0; i < 3; ++i) m += p[i] * p[i].transpose();
    second += area * m / 12.0;
    area_sum += area;
  });
  if (!(area_sum > 0)) throw Error("surface PCA needs triangles with non-zero area");
  Eigen::Vector3d mean = first / area_sum;
  Eigen::Matrix3d cov = second / area_sum - mean * mean.transpose();
  return from_moments(mean, cov);
}
}  // namespace

PcaResult surface_pca(const Mesh& mesh, int element) {
  return surface_moments(mesh, [&](auto&& visit) {
    for (size_t t = 0; t < mesh.triangle_count(); ++t)
      if (element < 0 || mesh.element_of(t) == uint32_t(element)) visit(t);
  });
}

PcaResult surface_pca(const Mesh& mesh, const std::vector<uint32_t>& triangles) {
  for (uint32_t t : triangles)
    if (t >= mesh.triangle_count()) throw Error("a triangle index is out of range");
  return surface_moments(mesh, [&](auto&& visit) {
    for (uint32_t t : triangles) visit(t);
  });
}

}  // namespace formwerk
