// Shared helpers for the core tests: tiny meshes and mesh assertions.
#pragma once
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "formwerk/core/error.h"
#include "formwerk/core/io.h"
#include "formwerk/core/mesh.h"
#include "formwerk/core/repair.h"

namespace formwerk::test {

inline std::vector<uint8_t> bytes(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

// Unit square in the z = 0 plane, two triangles, counter-clockwise seen from +z:
//   3---2
//   | / |
//   0---1
inline Mesh unit_square(float size = 1.f, float x0 = 0.f, float y0 = 0.f) {
  Mesh m;
  m.positions = {x0, y0, 0, x0 + size, y0, 0, x0 + size, y0 + size, 0, x0, y0 + size, 0};
  m.triangles = {0, 1, 2, 0, 2, 3};
  return m;
}

// A size x size square (as unit_square) whose 8 x 8 alpha-masked texture is transparent on its
// left half.
inline Mesh half_transparent_quad(float size = 4.f, float x0 = 0.f, float y0 = 0.f) {
  Mesh m = unit_square(size, x0, y0);
  m.uvs = {0, 1, 1, 1, 1, 0, 0, 0};
  Texture t;
  t.width = t.height = 8;
  t.rgba.assign(8 * 8 * 4, 255);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 4; ++x) t.rgba[(y * 8 + x) * 4 + 3] = 0;
  m.textures = {t};
  Material mat;
  mat.base_color_texture = 0;
  mat.alpha_mask = true;
  m.materials = {mat};
  return m;
}

// The indices of all of a mesh's triangles (0, 1, ..., n - 1).
inline std::vector<uint32_t> all_triangles(const Mesh& m) {
  std::vector<uint32_t> t(m.triangle_count());
  for (size_t i = 0; i < t.size(); ++i) t[i] = uint32_t(i);
  return t;
}

// Closed, consistently oriented tetrahedron with 4 shared vertices.
inline Mesh tetrahedron() {
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.triangles = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return m;
}

inline ::testing::AssertionResult IsClosedManifold(const Mesh& m) {
  ValidationReport r = validate(m);
  if (r.closed && r.manifold) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "boundary edges " << r.boundary_edges << ", non-manifold edges "
                                       << r.non_manifold_edges << ", non-manifold vertices " << r.non_manifold_vertices;
}

inline ::testing::AssertionResult HasNoDegenerateTriangles(const Mesh& m) {
  ValidationReport r = validate(m);
  if (r.degenerate_triangles == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << r.degenerate_triangles << " degenerate triangles";
}

inline ::testing::AssertionResult BoundsNear(const Bounds& a, const Bounds& b, double tol) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(a.min[k] - b.min[k]) > tol || std::abs(a.max[k] - b.max[k]) > tol)
      return ::testing::AssertionFailure() << "bounds differ on axis " << k << ": [" << a.min[k] << ", " << a.max[k]
                                           << "] vs [" << b.min[k] << ", " << b.max[k] << "]";
  return ::testing::AssertionSuccess();
}

// Reads `text` as a file called `name`, expecting formwerk::Error (not a crash, not another type).
inline ::testing::AssertionResult RejectsWithError(const std::string& text, const std::string& name) {
  try {
    auto b = bytes(text);
    read_mesh(b, name);
  } catch (const Error& e) {
    if (std::string(e.what()).empty()) return ::testing::AssertionFailure() << "empty error message";
    return ::testing::AssertionSuccess();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "wrong exception type: " << e.what();
  }
  return ::testing::AssertionFailure() << "accepted malformed input";
}

}  // namespace formwerk::test
