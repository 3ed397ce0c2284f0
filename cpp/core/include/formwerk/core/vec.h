// Small vector helpers on std::array<T, 3> (T = double or float), the one set the core and every
// module use, and pi. Larger linear algebra goes through Eigen.
#pragma once
#include <array>
#include <cmath>

namespace formwerk {

using Vec3 = std::array<double, 3>;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr float kPif = float(kPi);

namespace vec_detail {
template <class T>
struct Same {
  using type = T;
};
}  // namespace vec_detail

// The scalar of scale() and lerp() takes the vector's type, so scale(float_vector, 0.5) works.
template <class T>
using Scalar = typename vec_detail::Same<T>::type;

template <class T>
inline std::array<T, 3> add(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
template <class T>
inline std::array<T, 3> sub(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
template <class T>
inline std::array<T, 3> scale(const std::array<T, 3>& a, Scalar<T> s) {
  return {a[0] * s, a[1] * s, a[2] * s};
}
template <class T>
inline void add_to(std::array<T, 3>& a, const std::array<T, 3>& b) {
  a[0] += b[0];
  a[1] += b[1];
  a[2] += b[2];
}
template <class T>
inline T dot(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <class T>
inline std::array<T, 3> cross(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class T>
inline T norm(const std::array<T, 3>& a) {
  return std::sqrt(dot(a, a));
}
template <class T>
inline T dist2(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  const std::array<T, 3> d = sub(a, b);
  return dot(d, d);
}
template <class T>
inline T distance(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return std::sqrt(dist2(a, b));
}
template <class T>
inline std::array<T, 3> lerp(const std::array<T, 3>& a, const std::array<T, 3>& b, Scalar<T> t) {
  return {a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t};
}
// a / |a|; the zero vector for a zero (or non-finite length) input.
template <class T>
inline std::array<T, 3> normalized(const std::array<T, 3>& a) {
  const T l = norm(a);
  return l > 0 && std::isfinite(l) ? scale(a, T(1) / l) : std::array<T, 3>{0, 0, 0};
}

}  // namespace formwerk
