#include <cmath>

#include "core/test_util.h"
#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/lod/billboard.h"

using namespace formwerk;
using namespace formwerk::lod;
using namespace formwerk::test;

namespace {
// Small quads ("leaves") at random positions and in-plane rotations in the plane through the
// origin with unit normal n.
Mesh planar_cluster(const Point3& n, int count, Random& rng) {
  Point3 a = std::fabs(n[1]) < 0.9 ? Point3{0, 1, 0} : Point3{1, 0, 0};
  Point3 u{n[1] * a[2] - n[2] * a[1], n[2] * a[0] - n[0] * a[2], n[0] * a[1] - n[1] * a[0]};
  double l = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (double& x : u) x /= l;
  Point3 v{n[1] * u[2] - n[2] * u[1], n[2] * u[0] - n[0] * u[2], n[0] * u[1] - n[1] * u[0]};
  Mesh m;
  for (int i = 0; i < count; ++i) {
    double cx = rng.uniform(-1, 1), cy = rng.uniform(-0.5, 0.5), ang = rng.uniform(0, 6.28);
    uint32_t base = uint32_t(m.vertex_count());
    for (int k = 0; k < 4; ++k) {
      double s = 0.05 * std::cos(ang + k * 1.5708), t = 0.05 * std::sin(ang + k * 1.5708);
      for (int d = 0; d < 3; ++d) m.positions.push_back(float((cx + s) * u[d] + (cy + t) * v[d]));
    }
    m.triangles.insert(m.triangles.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return m;
}
double dot(const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
}  // namespace

TEST(LodBillboard, PlanarLeafClusterGivesAPlaneFitWithFullCoverage) {
  Random rng(4);
  const double s = 1 / std::sqrt(3.0);
  Mesh m = planar_cluster({s, s, s}, 60, rng);
  BillboardSet b = plane_fit(m, all_triangles(m));
  ASSERT_EQ(b.quads.size(), 1u);
  EXPECT_NEAR(std::fabs(dot(b.quads[0].normal(), {s, s, s})), 1.0, 1e-5);
  EXPECT_NEAR(coverage(m, all_triangles(m), b, 1e-4), 1.0, 1e-9);
  // The quad is the tight rectangle around the cluster (about 2.1 x 1.1 in its own axes).
  EXPECT_NEAR(b.quads[0].area(), 2.1 * 1.1, 0.25);
}

TEST(LodBillboard, CoverageCountsInvalidFacesWithTheirProjectedArea) {
  // Two unit right triangles of equal projected area: one in the quad's plane, one 0.5 above it.
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0.5f, 1, 0, 0.5f, 0, 1, 0.5f};
  m.triangles = {0, 1, 2, 3, 4, 5};
  BillboardSet b;
  b.quads = {Billboard{{-1, -1, 0}, {3, 0, 0}, {0, 3, 0}}};
  EXPECT_DOUBLE_EQ(coverage(m, {0, 1}, b, 0.1), 0.5);
  EXPECT_DOUBLE_EQ(coverage(m, {0, 1}, b, 0.6), 1.0);
  // A face standing perpendicular to the quad projects to zero area: it neither helps nor hurts.
  Mesh wall;
  wall.positions = {0, 0, 0, 1, 0, 0, 0, 0, 1};
  wall.triangles = {0, 1, 2};
  append(wall, m);
  EXPECT_DOUBLE_EQ(coverage(wall, {0, 1, 2}, b, 0.1), 0.5);
  EXPECT_THROW(coverage(m, {0}, b, -1), Error);
}

TEST(LodBillboard, BasicCrossSharesTheMainAxisFromTheConnector) {
  // A bushy cluster around the +y axis above the connector at the origin.
  Random rng(2);
  Mesh m;
  for (int i = 0; i < 80; ++i) {
    float x = float(rng.uniform(-0.3, 0.3)), y = float(rng.uniform(0.2, 1.2)), z = float(rng.uniform(-0.15, 0.15));
    uint32_t b0 = uint32_t(m.vertex_count());
    m.positions.insert(m.positions.end(), {x, y, z, x + 0.03f, y, z, x, y + 0.03f, z + 0.01f});
    m.triangles.insert(m.triangles.end(), {b0, b0 + 1, b0 + 2});
  }
  BillboardSet b = basic_cross(m, all_triangles(m), {0, 0, 0});
  ASSERT_EQ(b.quads.size(), 2u);
  const Point3 n0 = b.quads[0].normal(), n1 = b.quads[1].normal();
  EXPECT_NEAR(dot(n0, n1), 0.0, 1e-9);           // orthogonal planes
  EXPECT_NEAR(n0[1], 0.0, 0.05);                 // both contain the (nearly vertical) main axis
  EXPECT_NEAR(n1[1], 0.0, 0.05);
  EXPECT_NEAR(std::fabs(n0[2]), 1.0, 0.05);      // the first plane spans the wider x spread
  EXPECT_GT(coverage(m, all_triangles(m), b, 0.2), 0.95);
}

TEST(LodBillboard, StripFollowsACurvedClusterBetterThanOnePlane) {
  // Leaves along a quarter circle in the x-y plane, extruded a little in z: a curved "frond".
  Mesh m;
  for (int i = 0; i < 120; ++i) {
    double a = 1.5707963 * (i + 0.5) / 120, r = 1.0;
    float x = float(r * std::sin(a)), y = float(r * (1 - std::cos(a)));
    uint32_t b0 = uint32_t(m.vertex_count());
    m.positions.insert(m.positions.end(), {x, y, -0.1f, x, y, 0.1f, x + float(0.02 * std::cos(a)), y + float(0.02 * std::sin(a)), 0});
    m.triangles.insert(m.triangles.end(), {b0, b0 + 1, b0 + 2});
  }
  const auto tris = all_triangles(m);
  BillboardSet strip = plane_fit_strip(m, tris, {0, 0, 0}, 4);
  BillboardSet flat = plane_fit(m, tris);
  ASSERT_EQ(strip.quads.size(), 4u);
  const double eps = 0.06;
  EXPECT_GT(coverage(m, tris, strip, eps), coverage(m, tris, flat, eps) + 0.2);
  EXPECT_GT(coverage(m, tris, strip, eps), 0.9);
  // Consecutive sections connect: each quad starts at the previous quad's far edge.
  for (size_t k = 1; k < strip.quads.size(); ++k) {
    const Billboard& p = strip.quads[k - 1];
    const Point3 end{p.corner[0] + p.v[0], p.corner[1] + p.v[1], p.corner[2] + p.v[2]};
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(strip.quads[k].corner[d], end[d], 1e-9);
  }
  EXPECT_THROW(plane_fit_strip(m, tris, {0, 0, 0}, 0), Error);
}

TEST(LodBillboard, MetaballDensityAndOcclusionFollowEquations3_2And3_3) {
  const double r = 0.01;
  OcclusionField one({{0, 0, 0}}, r);
  EXPECT_DOUBLE_EQ(one.density({0, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(one.density({r / 2, 0, 0}), (1 - 0.25) * (1 - 0.25));
  EXPECT_DOUBLE_EQ(one.density({r, 0, 0}), 0.0);
  EXPECT_DOUBLE_EQ(one.density({0, 0, 2 * r}), 0.0);
  // Three generators close together: the middle one is the most occluded point.
  OcclusionField three({{0, 0, 0}, {0.004, 0, 0}, {-0.004, 0, 0}}, r);
  const double d_mid = 1 + 2 * std::pow(1 - 0.16, 2);
  EXPECT_NEAR(three.max_density(), d_mid, 1e-12);
  EXPECT_DOUBLE_EQ(three.occlusion({0, 0, 0}), 1.0);
  EXPECT_NEAR(three.occlusion({0.004, 0, 0}), (1 + std::pow(1 - 0.16, 2) + std::pow(1 - 0.64, 2)) / d_mid, 1e-12);
  EXPECT_DOUBLE_EQ(three.occlusion({1, 1, 1}), 0.0);
  // Many generators over a wide area (the grid caps its resolution) still find every neighbour.
  std::vector<Point3> many;
  Random rng(8);
  for (int i = 0; i < 3000; ++i) many.push_back({rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 10)});
  OcclusionField wide(many, 0.5);
  double brute = 0;
  const Point3 q{5, 5, 5};
  for (const Point3& p : many) {
    double d2 = (p[0] - 5) * (p[0] - 5) + (p[1] - 5) * (p[1] - 5) + (p[2] - 5) * (p[2] - 5);
    if (d2 < 0.25) brute += std::pow(1 - d2 / 0.25, 2);
  }
  EXPECT_NEAR(wide.density(q), brute, 1e-12);
  // Above kExactGenerators the occlusion comes from the splatted grid: within 5% of the exact
  // sigma at the generators and in between.
  ASSERT_GT(many.size(), OcclusionField::kExactGenerators);
  double exact_max = 0;
  for (const Point3& p : many) exact_max = std::max(exact_max, wide.density(p));
  EXPECT_NEAR(wide.max_density(), exact_max, 0.05 * exact_max);
  for (int i = 0; i < 50; ++i) {
    const Point3 p = i % 2 ? many[size_t(i) * 37] : Point3{rng.uniform(1, 9), rng.uniform(1, 9), rng.uniform(1, 9)};
    EXPECT_NEAR(wide.occlusion(p), std::min(1.0, wide.density(p) / exact_max), 0.05) << i;
  }
  EXPECT_DOUBLE_EQ(wide.occlusion({-5, 5, 5}), 0.0);
  EXPECT_THROW(OcclusionField({{0, 0, 0}}, 0), Error);
}

TEST(LodBillboard, QualityIsMeanOcclusionTimesCoverage) {
  Random rng(4);
  Mesh m = planar_cluster({0, 0, 1}, 20, rng);
  const auto tris = all_triangles(m);
  BillboardSet b = plane_fit(m, tris);
  OcclusionField field({{0, 0, 0}}, 100.0);  // one wide generator: occlusion falls off with distance
  const double sigma = field.mean_occlusion(m, tris);
  EXPECT_GT(sigma, 0.9);
  EXPECT_LT(sigma, 1.0);
  EXPECT_NEAR(quality(m, tris, b, 1e-4, &field), sigma * coverage(m, tris, b, 1e-4), 1e-12);
  EXPECT_DOUBLE_EQ(quality(m, tris, b, 1e-4, static_cast<const OcclusionField*>(nullptr)), coverage(m, tris, b, 1e-4));
}
