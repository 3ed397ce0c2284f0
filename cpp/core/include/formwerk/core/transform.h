// Small fixed-size linear algebra shared by the rasteriser, the glTF reader and later modules.
#pragma once
#include <array>

#include "formwerk/core/vec.h"

namespace formwerk {

using Mat4 = std::array<double, 16>;  // column-major (OpenGL/glTF/three.js layout)

Mat4 identity_matrix();
Mat4 multiply(const Mat4& a, const Mat4& b);
std::array<double, 4> transform(const Mat4& m, const std::array<double, 4>& v);

// A world point through a clip matrix (projection x view) onto a width x height window in pixels,
// y = 0 at the top row (the rasteriser's and a canvas's convention). False, and `pixel` untouched,
// for a point at or behind the eye or a result that is not finite.
bool project_to_window(const Mat4& clip, const Vec3& point, double width, double height, std::array<double, 2>& pixel);

}  // namespace formwerk
