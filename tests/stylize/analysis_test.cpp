#include "formwerk/stylize/analysis.h"

#include <gtest/gtest.h>

#include <cmath>

#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/transform.h"
#include "formwerk/stylize/segments.h"
#include "core/test_util.h"

using namespace formwerk;
using namespace formwerk::stylize;
using formwerk::test::all_triangles;

namespace {

// Rotates and moves a mesh, then pushes every vertex along a seeded random direction by up to
// `noise` (mesh units).
Mesh posed(Mesh m, double angle, const std::array<double, 3>& move, double noise = 0, uint64_t seed = 3) {
  Random rng(seed);
  const double c = std::cos(angle), s = std::sin(angle);
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const double x = m.positions[3 * v], y = m.positions[3 * v + 1], z = m.positions[3 * v + 2];
    // About the axis (1, 1, 0) / sqrt 2 would mix all three; two turns keep it simple.
    const double x1 = c * x - s * y, y1 = s * x + c * y;
    const double y2 = c * y1 - s * z, z2 = s * y1 + c * z;
    const double nx = rng.uniform(-noise, noise), ny = rng.uniform(-noise, noise), nz = rng.uniform(-noise, noise);
    m.positions[3 * v] = float(x1 + move[0] + nx);
    m.positions[3 * v + 1] = float(y2 + move[1] + ny);
    m.positions[3 * v + 2] = float(z2 + move[2] + nz);
  }
  return m;
}

// A box subdivided so that noise moves points off its faces (a plain box has only 8 vertices).
Mesh fine_box(float x, float y, float z) {
  Mesh m;
  const int n = 8;
  auto face = [&](int axis, float sign) {
    const uint32_t base = uint32_t(m.vertex_count());
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        std::array<float, 3> p{};
        const int u = (axis + 1) % 3, w = (axis + 2) % 3;
        const std::array<float, 3> h{x / 2, y / 2, z / 2};
        p[size_t(axis)] = sign * h[size_t(axis)];
        p[size_t(u)] = (-1 + 2.f * i / n) * h[size_t(u)];
        p[size_t(w)] = (-1 + 2.f * j / n) * h[size_t(w)];
        m.positions.insert(m.positions.end(), p.begin(), p.end());
      }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const uint32_t a = base + uint32_t(i * (n + 1) + j), b = a + uint32_t(n + 1);
        if (sign > 0) m.triangles.insert(m.triangles.end(), {a, b, b + 1, a, b + 1, a + 1});
        else m.triangles.insert(m.triangles.end(), {a, b + 1, b, a, a + 1, b + 1});
      }
  };
  for (int axis = 0; axis < 3; ++axis) face(axis, 1), face(axis, -1);
  return m;
}

Mesh ellipsoid(float a, float b, float c) {
  Mesh m = make_uv_sphere(1, 48, 24);
  for (size_t v = 0; v < m.vertex_count(); ++v) m.positions[3 * v] *= a, m.positions[3 * v + 1] *= b, m.positions[3 * v + 2] *= c;
  return m;
}


// A closed cone: apex (0, height, 0), base disc of the radius at y = 0, sides in `rings` bands.
Mesh cone(float radius, float height, int segments = 64, int rings = 12) {
  Mesh m;
  m.positions = {0, height, 0};
  for (int j = 1; j <= rings; ++j)
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * M_PI * i / segments, f = double(j) / rings;
      m.positions.insert(m.positions.end(), {float(radius * f * std::cos(a)), float(height * (1 - f)), float(-radius * f * std::sin(a))});
    }
  const uint32_t centre = uint32_t(m.vertex_count());
  m.positions.insert(m.positions.end(), {0, 0, 0});
  auto at = [&](int j, int i) { return uint32_t(1 + (j - 1) * segments + (i % segments)); };
  for (int i = 0; i < segments; ++i) m.triangles.insert(m.triangles.end(), {0, at(1, i), at(1, i + 1)});
  for (int j = 1; j < rings; ++j)
    for (int i = 0; i < segments; ++i)
      m.triangles.insert(m.triangles.end(), {at(j, i), at(j + 1, i), at(j + 1, i + 1), at(j, i), at(j + 1, i + 1), at(j, i + 1)});
  for (int i = 0; i < segments; ++i) m.triangles.insert(m.triangles.end(), {centre, at(rings, i + 1), at(rings, i)});
  return m;
}

SegmentAnalysis analyse(const Mesh& m) { return analyze_segment(make_segment(m, all_triangles(m), "s").solid); }

}  // namespace

TEST(StylizeAnalysis, RansacRecoversABoxUnderNoise) {
  const Mesh m = posed(fine_box(4, 2, 1), 0.5, {3, -1, 2}, 0.01);
  const SegmentAnalysis a = analyse(m);
  ASSERT_EQ(a.best, PrimitiveType::box);
  EXPECT_GT(a.box.inliers, 0.9);
  std::array<double, 3> h = a.box.size;
  std::sort(h.begin(), h.end());
  EXPECT_NEAR(h[0], 0.5, 0.05);
  EXPECT_NEAR(h[1], 1.0, 0.05);
  EXPECT_NEAR(h[2], 2.0, 0.05);
  EXPECT_NEAR(a.box.center[0], 3, 0.05);
  EXPECT_NEAR(a.box.center[1], -1, 0.05);
  EXPECT_NEAR(a.box.center[2], 2, 0.05);
  EXPECT_LT(a.box.rms, a.ellipsoid.rms);
}

TEST(StylizeAnalysis, RansacRecoversAnEllipsoidUnderNoise) {
  const Mesh m = posed(ellipsoid(3, 2, 1), 0.3, {1, 1, 1}, 0.01);
  const SegmentAnalysis a = analyse(m);
  ASSERT_EQ(a.best, PrimitiveType::ellipsoid);
  std::array<double, 3> r = a.ellipsoid.size;
  std::sort(r.begin(), r.end());
  EXPECT_NEAR(r[0], 1, 0.05);
  EXPECT_NEAR(r[1], 2, 0.08);
  EXPECT_NEAR(r[2], 3, 0.1);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.ellipsoid.center[size_t(k)], 1, 0.05);
  EXPECT_GT(a.ellipsoid.inliers, 0.9);
}

TEST(StylizeAnalysis, RansacRecoversAConeUnderNoise) {
  // Apex at (0, 4, 0), base radius 1.5 at y = 0: half-angle atan(1.5 / 4).
  const Mesh m = posed(cone(1.5f, 4), 0.0, {0, 0, 0}, 0.005);
  const SegmentAnalysis a = analyse(m);
  ASSERT_TRUE(a.cone.found);
  EXPECT_EQ(a.best, PrimitiveType::cone);
  EXPECT_NEAR(a.cone.size[0], std::atan(1.5 / 4), 0.03);
  EXPECT_NEAR(a.cone.center[1], 4, 0.1);
  EXPECT_NEAR(std::fabs(a.cone.axes[0][1]), 1, 0.01);
  EXPECT_LT(a.cone.axes[0][1], 0);  // from the apex into the cone
}

TEST(StylizeAnalysis, PcaAxesComeByDescendingSpread) {
  const SegmentAnalysis a = analyse(posed(fine_box(1, 6, 2), 0.2, {0, 0, 0}));
  EXPECT_GE(a.pca.eigenvalues[0], a.pca.eigenvalues[1]);
  EXPECT_GE(a.pca.eigenvalues[1], a.pca.eigenvalues[2]);
  EXPECT_NEAR(a.extent[0], 6, 0.05);
  EXPECT_NEAR(a.extent[1], 2, 0.05);
  EXPECT_NEAR(a.extent[2], 1, 0.05);
  EXPECT_GT(a.counts[0], a.counts[1]);  // more primitives along the longer axis
  EXPECT_GE(a.counts[1], a.counts[2]);
}

TEST(StylizeAnalysis, RankingFollowsTheThesisRules) {
  // Box-like: a cube gets crossed planes; an elongated box parallel planes along its main axis.
  EXPECT_EQ(analyse(fine_box(2, 2, 2)).suggestions[0], PatternKind::crossed_planes);
  EXPECT_EQ(analyse(posed(fine_box(6, 1, 1), 0.4, {0, 0, 0})).suggestions[0], PatternKind::parallel_planes);
  EXPECT_EQ(analyse(fine_box(4, 3, 1)).suggestions[0], PatternKind::parallel_planes);
  // Ellipsoids and spheres: rings first; cones: spirals first.
  EXPECT_EQ(analyse(make_uv_sphere(1, 48, 24)).suggestions[0], PatternKind::rings);
  EXPECT_EQ(analyse(ellipsoid(3, 1, 1)).suggestions[0], PatternKind::rings);
  EXPECT_EQ(analyse(posed(cone(1.2f, 3), 0.7, {1, 2, 3})).suggestions[0], PatternKind::spirals);
  // An irregular blob (a sphere with large seeded bumps): no implicit fit, organic growth.
  Mesh blob = make_uv_sphere(1, 48, 24);
  Random rng(7);
  std::vector<double> bump(blob.vertex_count());
  for (size_t v = 0; v < blob.vertex_count(); ++v) {
    const double x = blob.positions[3 * v], y = blob.positions[3 * v + 1], z = blob.positions[3 * v + 2];
    const double f = 1 + 0.35 * std::sin(3 * x + 1) * std::cos(4 * y) + 0.25 * std::sin(5 * z + 2 * x);
    for (int k = 0; k < 3; ++k) blob.positions[3 * v + size_t(k)] = float(blob.positions[3 * v + size_t(k)] * f);
  }
  const SegmentAnalysis b = analyse(blob);
  EXPECT_EQ(b.best, PrimitiveType::none);
  EXPECT_EQ(b.suggestions[0], PatternKind::random_splines);
  // Congruent segments (a moved, turned copy) get the same suggestions.
  EXPECT_EQ(analyse(posed(fine_box(6, 1, 1), 1.1, {5, 5, 5})).suggestions, analyse(posed(fine_box(6, 1, 1), 0.4, {0, 0, 0})).suggestions);
}

TEST(StylizeAnalysis, DeterministicAndBadInputIsRejected) {
  const Mesh m = posed(ellipsoid(2, 1, 1), 0.3, {0, 0, 0}, 0.01);
  const Segment s = make_segment(m, all_triangles(m), "s");
  EXPECT_EQ(analysis_json(analyze_segment(s.solid)), analysis_json(analyze_segment(s.solid)));
  AnalysisOptions bad;
  bad.threshold = 0;
  EXPECT_THROW(analyze_segment(s.solid, bad), Error);
  bad = {};
  bad.iterations = 0;
  EXPECT_THROW(analyze_segment(s.solid, bad), Error);
  EXPECT_THROW(analyze_segment(Mesh{}), Error);
  // A flat segment has no volume to fill.
  Mesh flat = fine_box(2, 2, 0);
  EXPECT_THROW(analyze_segment(flat), Error);
}
