// Small fixed-size linear algebra shared by the rasteriser, the glTF reader and later modules.
#pragma once
#include <array>

namespace formwerk {

using Vec3 = std::array<double, 3>;
using Mat4 = std::array<double, 16>;  // column-major (OpenGL/glTF/three.js layout)

Mat4 identity_matrix();
Mat4 multiply(const Mat4& a, const Mat4& b);
std::array<double, 4> transform(const Mat4& m, const std::array<double, 4>& v);

}  // namespace formwerk
