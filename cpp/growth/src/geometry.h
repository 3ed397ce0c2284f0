// The exact orientation predicate, tet quality and small geometric queries for the growth module
// (vector helpers: formwerk/core/vec.h).
#pragma once
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "formwerk/core/vec.h"
#include "formwerk/growth/complex.h"

namespace formwerk::growth {

// Face f of a positively oriented tet (opposite vertex f), listed so that its normal points out.
inline constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

// Six times the signed volume (floating point; for magnitudes, never for signs).
inline double det6(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return dot(cross(sub(b, a), sub(c, a)), sub(d, a));
}

// Exact sign of det6: +1 when d lies on the side of the plane (a, b, c) its counter-clockwise normal
// points to (CGAL's filtered exact predicate).
inline int orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  using P = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;
  return int(CGAL::orientation(P(a[0], a[1], a[2]), P(b[0], b[1], b[2]), P(c[0], c[1], c[2]), P(d[0], d[1], d[2])));
}

// Tet quality 6 sqrt(2) V / l_rms^3: 1 for the regular tet, 0 when flat, negative when inverted.
inline double quality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double l2 = dist2(a, b) + dist2(a, c) + dist2(a, d) + dist2(b, c) + dist2(b, d) + dist2(c, d);
  if (!(l2 > 0)) return 0;
  const double lrms = std::sqrt(l2 / 6.0);
  return std::sqrt(2.0) * det6(a, b, c, d) / (lrms * lrms * lrms);
}

// Tet quality as above whose sign is exact: > 0 exactly when the tet is positively oriented (then at
// least the smallest positive double), <= 0 otherwise. The floating-point determinant decides when it
// exceeds a forward error bound (Shewchuk's orient3d bound is 7 eps times a permanent <= 6 l_max^3, and
// l_max^2 <= the sum of squared edge lengths; 1e-11 leaves a margin of 100); only near-flat tets go to
// the exact predicate.
inline double exact_quality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double l2 = dist2(a, b) + dist2(a, c) + dist2(a, d) + dist2(b, c) + dist2(b, d) + dist2(c, d);
  const double det = det6(a, b, c, d);
  if (l2 > 1e-200 && l2 < 1e200) {
    const double l3 = l2 * std::sqrt(l2);
    if (std::fabs(det) > 1e-11 * l3) return 20.784609690826528 * det / l3;  // sqrt(2) 6^1.5 = 12 sqrt(3)
  }
  const int o = orient(a, b, c, d);
  if (o <= 0) return o < 0 ? -std::numeric_limits<double>::min() : 0.0;
  if (!(l2 > 0)) return std::numeric_limits<double>::min();
  const double lrms = std::sqrt(l2 / 6.0);
  return std::max(std::numeric_limits<double>::min(), std::sqrt(2.0) * det / (lrms * lrms * lrms));
}

// Angle at a in the triangle (a, b, c), degrees.
inline double angle_deg(const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 u = sub(b, a), v = sub(c, a);
  double d = norm(u) * norm(v);
  if (!(d > 0)) return 0;
  return std::acos(std::clamp(dot(u, v) / d, -1.0, 1.0)) * 57.29577951308232;
}

// Distance from p to the triangle (a, b, c) (Ericson, Real-Time Collision Detection, 5.1.5).
inline double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return norm(ap);
  const Vec3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return norm(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return norm(sub(p, add(a, scale(ab, d1 / (d1 - d3)))));
  const Vec3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return norm(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return norm(sub(p, add(a, scale(ac, d2 / (d2 - d6)))));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return norm(sub(p, add(b, scale(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))))));
  const double denom = 1 / (va + vb + vc);
  return norm(sub(p, add(a, add(scale(ab, vb * denom), scale(ac, vc * denom)))));
}

// Mean edge length of a triangle mesh's triangles (each edge counted once per triangle); 0 if empty.
inline double mean_edge_length(const Mesh& m) {
  double sum = 0;
  size_t n = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (int i = 0; i < 3; ++i) {
      auto a = m.vertex(m.triangles[3 * t + size_t(i)]), b = m.vertex(m.triangles[3 * t + size_t((i + 1) % 3)]);
      sum += std::sqrt(double(a[0] - b[0]) * (a[0] - b[0]) + double(a[1] - b[1]) * (a[1] - b[1]) + double(a[2] - b[2]) * (a[2] - b[2]));
      ++n;
    }
  return n ? sum / double(n) : 0;
}

inline std::array<int32_t, 3> sorted_face(const DeformableComplex::Tet& t, int f) {
  std::array<int32_t, 3> k{t.v[kFace[f][0]], t.v[kFace[f][1]], t.v[kFace[f][2]]};
  if (k[0] > k[1]) std::swap(k[0], k[1]);
  if (k[1] > k[2]) std::swap(k[1], k[2]);
  if (k[0] > k[1]) std::swap(k[0], k[1]);
  return k;
}

}  // namespace formwerk::growth
