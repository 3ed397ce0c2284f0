#include <array>
#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/rasterizer.h"
#include "formwerk/core/samples.h"
#include "test_util.h"

using namespace formwerk;
using namespace formwerk::test;

namespace {
// Orthographic camera looking down -z at the square [0,10] x [0,10] of the z = 0 plane: with a
// 100 x 100 raster, one world unit is exactly 10 pixels.
Camera top_camera() {
  Camera c = Camera::look_at({5, 5, 5}, {5, 5, 0}, {0, 1, 0});
  c.set_orthographic(-5, 5, -5, 5, 0.1, 10);
  return c;
}
RasterOptions size100(int samples = 1) {
  RasterOptions o;
  o.width = o.height = 100;
  o.samples_per_axis = samples;
  return o;
}
}  // namespace

TEST(Rasterizer, UnitSquareCoversExactlyTheExpectedPixels) {
  RasterResult r = rasterize(unit_square(1.f, 2.f, 3.f), top_camera(), size100());
  EXPECT_EQ(r.covered_pixels(), 100u);  // 10 x 10 pixels
  // World y = 3..4 maps to rows 60..69 (row 0 is the top), x = 2..3 to columns 20..29.
  EXPECT_EQ(r.element_id[65 * 100 + 25], 0);
  EXPECT_EQ(r.element_id[55 * 100 + 25], -1);
  EXPECT_EQ(r.element_id[65 * 100 + 19], -1);
  EXPECT_EQ(r.element_id[60 * 100 + 20], 0);
  EXPECT_EQ(r.element_id[69 * 100 + 29], 0);
  EXPECT_EQ(r.element_id[70 * 100 + 29], -1);
}

TEST(Rasterizer, FractionalCoverageMatchesArea) {
  // 0.55 x 0.55 units = 5.5 x 5.5 pixels = 30.25 pixel areas, placed off the pixel grid.
  RasterResult r = rasterize(unit_square(0.55f, 2.02f, 3.02f), top_camera(), size100(16));
  EXPECT_NEAR(r.covered_area(), 30.25, 0.3);
  EXPECT_EQ(r.covered_pixels(), 36u);  // a 6 x 6 block of pixels is touched
}

TEST(Rasterizer, SharedEdgeThroughPixelCentresIsCoveredOnce) {
  // 8 pixels per unit with power-of-two arithmetic, so that the square's edges and its diagonal
  // pass exactly through pixel centres (x, y = k + 0.5): every tie is a real tie.
  Camera c = Camera::look_at({8, 8, 5}, {8, 8, 0}, {0, 1, 0});
  c.set_orthographic(-8, 8, -8, 8, 0.1, 10);
  RasterOptions o;
  o.width = o.height = 128;
  Mesh sq = unit_square(1.f, 2.0625f, 3.0625f);
  Mesh a = sq, b = sq;
  a.triangles = {0, 1, 2};
  b.triangles = {0, 2, 3};
  size_t both = rasterize(sq, c, o).covered_pixels();
  size_t only_a = rasterize(a, c, o).covered_pixels();
  size_t only_b = rasterize(b, c, o).covered_pixels();
  EXPECT_EQ(only_a + only_b, both);  // no centre on the diagonal is covered twice or lost
  EXPECT_EQ(both, 64u);  // 9 x 9 centres on the closed square; each edge pair owns one side
  EXPECT_EQ(only_a, 36u);  // 8 per row along the diagonal split: 8 + 7 + ... + 1
}

TEST(Rasterizer, SliverFanCoversEverySampleOfItsPolygonOnce) {
  // A convex polygon split into a fan of slivers, including long nearly horizontal and nearly
  // vertical edges: the per-row spans must not drop samples that the exact edge test accepts.
  // Reference: each sample position tested against the polygon directly (vertices are off the
  // sample grid, so no sample lies on the boundary up to rounding).
  const int n = 4;  // samples per axis
  const double cx = 4.93, cy = 5.17;
  std::vector<std::array<double, 2>> ring;
  for (int k = 0; k < 97; ++k) {
    const double a = 2 * M_PI * (k + 0.37 * std::sin(k * 1.7)) / 97.0;
    ring.push_back({cx + 3.9 * std::cos(a), cy + 1.3 * std::sin(a) + 0.0003 * k});  // flat ellipse
  }
  Mesh m;
  m.positions = {float(cx), float(cy), 0.f};
  for (const auto& p : ring) m.positions.insert(m.positions.end(), {float(p[0]), float(p[1]), 0.f});
  for (uint32_t k = 0; k < ring.size(); ++k) m.triangles.insert(m.triangles.end(), {0u, 1 + k, 1 + (k + 1) % uint32_t(ring.size())});
  RasterResult r = rasterize(m, top_camera(), size100(n));
  // The polygon as the rasteriser sees it (float vertices), in window coordinates (10 px per unit,
  // y down from the top).
  std::vector<std::array<double, 2>> poly;
  for (size_t v = 1; v < m.vertex_count(); ++v) poly.push_back({m.positions[3 * v] * 10.0, 100.0 - m.positions[3 * v + 1] * 10.0});
  auto inside = [&](double x, double y) {
    for (size_t i = 0; i < poly.size(); ++i) {
      const auto& a = poly[i];
      const auto& b = poly[(i + 1) % poly.size()];
      if ((b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) > 0) return false;  // clockwise in y-down
    }
    return true;
  };
  size_t mismatched = 0, expected_total = 0;
  for (int py = 0; py < 100; ++py)
    for (int px = 0; px < 100; ++px) {
      int expected = 0;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) expected += inside(px + (i + 0.5) / n, py + (j + 0.5) / n);
      expected_total += size_t(expected);
      if (std::lround(r.coverage[size_t(py) * 100 + px] * n * n) != expected) ++mismatched;
    }
  EXPECT_GT(expected_total, 10000u);
  EXPECT_EQ(mismatched, 0u);
}

TEST(Rasterizer, PerspectiveSquareSize) {
  // fov 90 degrees: at distance 1 the view spans [-1, 1]; a unit square centred on the axis
  // spans half the image: 64 x 64 of 128 x 128 pixels.
  Camera c = Camera::look_at({0.5, 0.5, 1}, {0.5, 0.5, 0}, {0, 1, 0});
  c.set_perspective(90, 1, 0.1, 10);
  RasterOptions o;
  o.width = o.height = 128;
  RasterResult r = rasterize(unit_square(), c, o);
  EXPECT_EQ(r.covered_pixels(), 64u * 64u);
  // Moving the camera twice as far halves the side: 32 x 32.
  Camera far = Camera::look_at({0.5, 0.5, 2}, {0.5, 0.5, 0}, {0, 1, 0});
  far.set_perspective(90, 1, 0.1, 10);
  EXPECT_EQ(rasterize(unit_square(), far, o).covered_pixels(), 32u * 32u);
}

TEST(Rasterizer, NearestSurfaceWinsTheDepthTest) {
  Mesh m = unit_square(4.f, 1.f, 1.f);
  m.element_names = {"back"};
  m.element_ids = {0, 0};
  Mesh front = unit_square(2.f, 2.f, 2.f);
  for (size_t v = 0; v < 4; ++v) front.positions[3 * v + 2] = 1.f;  // closer to the eye at z = 5
  front.element_names = {"front"};
  front.element_ids = {0, 0};
  append(m, front);
  RasterResult r = rasterize(m, top_camera(), size100());
  EXPECT_EQ(r.element_id[(100 - 30) * 100 + 30], 1);  // world (3, 3) is under the front square
  EXPECT_EQ(r.element_id[(100 - 15) * 100 + 15], 0);
  EXPECT_EQ(r.covered_pixels(), 1600u);
  EXPECT_LT(r.depth[(100 - 30) * 100 + 30], r.depth[(100 - 15) * 100 + 15]);
}

TEST(Rasterizer, AlphaMaskedTextureDiscardsTransparentTexels) {
  const Mesh m = half_transparent_quad(4.f, 3.f, 3.f);
  RasterResult masked = rasterize(m, top_camera(), size100());
  EXPECT_NEAR(double(masked.covered_pixels()), 800.0, 40.0);  // half of 40 x 40
  RasterOptions opaque = size100();
  opaque.alpha_test = false;
  EXPECT_EQ(rasterize(m, top_camera(), opaque).covered_pixels(), 1600u);
  RasterOptions colour = size100();
  colour.shade_color = true;
  RasterResult c = rasterize(m, top_camera(), colour);
  const size_t p = size_t((100 - 50) * 100 + 60);  // right half: white, opaque
  EXPECT_EQ(c.color[p * 4 + 0], 255);
  EXPECT_EQ(c.color[p * 4 + 3], 255);
}

TEST(Rasterizer, CoverageOnlyCoversTheSameSamples) {
  // Overlapping closed shapes seen from an oblique view, one to four samples per pixel, with and
  // without an alpha-masked texture: coverage alone equals the full render's coverage.
  Mesh m = make_sample("temple");
  Camera cam = Camera::orthographic_fit(bounds(m), {0.4, 0.7, 0.6});
  for (int samples : {1, 2}) {
    RasterOptions full;
    full.width = 97;
    full.height = 61;
    full.samples_per_axis = samples;
    RasterOptions only = full;
    only.coverage_only = true;
    const RasterResult a = rasterize(m, cam, full), b = rasterize(m, cam, only);
    EXPECT_GT(a.covered_pixels(), 1000u);
    EXPECT_EQ(a.coverage, b.coverage) << samples;
    EXPECT_TRUE(b.depth.empty() && b.triangle_id.empty() && b.element_id.empty());
  }
  const Mesh q = half_transparent_quad(4.f, 3.f, 3.f);
  RasterOptions only = size100();
  only.coverage_only = true;
  EXPECT_EQ(rasterize(q, top_camera(), only).coverage, rasterize(q, top_camera(), size100()).coverage);
  EXPECT_LT(rasterize(q, top_camera(), only).covered_pixels(), 1000u);  // the alpha test still holds
}

TEST(Rasterizer, BackFacesCanBeCulled) {
  Camera below = Camera::look_at({5, 5, -5}, {5, 5, 0}, {0, 1, 0});
  below.set_orthographic(-5, 5, -5, 5, 0.1, 10);
  RasterOptions o = size100();
  EXPECT_EQ(rasterize(unit_square(1.f, 2.f, 3.f), below, o).covered_pixels(), 100u);
  o.cull_back_faces = true;
  EXPECT_EQ(rasterize(unit_square(1.f, 2.f, 3.f), below, o).covered_pixels(), 0u);
  EXPECT_EQ(rasterize(unit_square(1.f, 2.f, 3.f), top_camera(), o).covered_pixels(), 100u);
}

TEST(Rasterizer, TriangleThroughTheNearPlaneIsClipped) {
  Mesh m;
  m.positions = {-1, -1, -5, 1, -1, -5, 0, 1, 5};  // one corner behind the eye
  m.triangles = {0, 1, 2};
  Camera c = Camera::look_at({0, 0, 2}, {0, 0, 0}, {0, 1, 0});
  c.set_perspective(60, 1, 0.5, 20);
  RasterResult r = rasterize(m, c, size100());
  EXPECT_GT(r.covered_pixels(), 0u);
  for (float d : r.depth)
    if (std::isfinite(d)) {
      EXPECT_GE(d, -1.0f - 1e-6f);
    }
}

TEST(Rasterizer, OrthographicFitFramesASphere) {
  Mesh s = make_uv_sphere(1.f, 64, 32);
  Camera c = Camera::orthographic_fit(bounds(s), {0.3, 0.8, 0.5});
  RasterOptions o;
  o.width = o.height = 200;
  RasterResult r = rasterize(s, c, o);
  // The image spans the bounding box's circumsphere (radius sqrt 3); the sphere covers
  // pi / (4 * 3) of the image.
  const double expected = 3.14159265 / 12 * 200 * 200;
  EXPECT_NEAR(double(r.covered_pixels()), expected, expected * 0.02);
}

TEST(Rasterizer, RejectsAbsurdSizes) {
  RasterOptions o;
  o.width = 0;
  EXPECT_THROW(rasterize(unit_square(), top_camera(), o), Error);
  o.width = 100000;
  EXPECT_THROW(rasterize(unit_square(), top_camera(), o), Error);
  o.width = 16000;
  o.height = 16000;
  o.samples_per_axis = 8;
  EXPECT_THROW(rasterize(unit_square(), top_camera(), o), Error);
  EXPECT_THROW(Camera::look_at({0, 0, 0}, {0, 1, 0}, {0, 1, 0}), Error);
}
