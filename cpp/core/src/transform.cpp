#include "formwerk/core/transform.h"

#include <cmath>

namespace formwerk {

Mat4 identity_matrix() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int rr = 0; rr < 4; ++rr) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + rr] * b[c * 4 + k];
      r[c * 4 + rr] = s;
    }
  return r;
}

std::array<double, 4> transform(const Mat4& m, const std::array<double, 4>& v) {
  std::array<double, 4> r{};
  for (int rr = 0; rr < 4; ++rr) r[rr] = m[rr] * v[0] + m[4 + rr] * v[1] + m[8 + rr] * v[2] + m[12 + rr] * v[3];
  return r;
}

bool project_to_window(const Mat4& clip, const Vec3& p, double width, double height, std::array<double, 2>& pixel) {
  const std::array<double, 4> c = transform(clip, {p[0], p[1], p[2], 1.0});
  if (!(c[3] > 1e-12)) return false;
  const std::array<double, 2> out{(c[0] / c[3] + 1) / 2 * width, (1 - c[1] / c[3]) / 2 * height};
  if (!std::isfinite(out[0]) || !std::isfinite(out[1])) return false;
  pixel = out;
  return true;
}

}  // namespace formwerk
