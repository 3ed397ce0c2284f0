#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "formwerk/core/error.h"
#include "formwerk/core/normalize.h"
#include "formwerk/core/parallel.h"
#include "formwerk/core/pca.h"
#include "formwerk/core/random.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/sphere_sampling.h"
#include "formwerk/core/surface_sampling.h"
#include "test_util.h"

using namespace formwerk;
using namespace formwerk::test;

TEST(Normalize, LongestSideSpansTheUnitCubeAndInverts) {
  Mesh m = make_box({-4, 2, 10}, {4, 3, 12});
  Mesh original = m;
  UnitCubeTransform tr = normalize_to_unit_cube(m);
  Bounds b = bounds(m);
  EXPECT_NEAR(b.min[0], 0, 1e-6);
  EXPECT_NEAR(b.max[0], 1, 1e-6);
  EXPECT_NEAR((b.min[1] + b.max[1]) / 2, 0.5, 1e-6);  // centred in the cube
  EXPECT_NEAR(b.max[1] - b.min[1], 1.0 / 8, 1e-6);     // uniform scale
  apply_inverse(m, tr);
  EXPECT_TRUE(BoundsNear(bounds(m), bounds(original), 1e-5));
  Mesh empty;
  EXPECT_THROW(normalize_to_unit_cube(empty), Error);
}

TEST(Pca, AxesOfAnElongatedPointSet) {
  // Points along the direction (1, 1, 0)/sqrt2 with a little spread in z.
  std::vector<float> pts;
  Random rng(3);
  for (int i = 0; i < 2000; ++i) {
    double t = rng.uniform(-5, 5), z = rng.uniform(-0.5, 0.5);
    pts.insert(pts.end(), {float(1 + t), float(2 + t), float(z)});
  }
  PcaResult r = pca(pts);
  EXPECT_NEAR(r.mean[0], 1, 0.2);
  EXPECT_NEAR(r.mean[1], 2, 0.2);
  EXPECT_NEAR(std::fabs(r.axes[0][0]), std::sqrt(0.5), 1e-3);
  EXPECT_NEAR(std::fabs(r.axes[0][1]), std::sqrt(0.5), 1e-3);
  EXPECT_NEAR(std::fabs(r.axes[1][2]), 1.0, 1e-3);  // z spread is the second axis
  // Variance of uniform t in [-5,5] along the diagonal is 2 * 100/12 (in the rotated frame).
  EXPECT_NEAR(r.eigenvalues[0], 2 * 100.0 / 12, 0.6);
  EXPECT_GE(r.eigenvalues[0], r.eigenvalues[1]);
  EXPECT_GE(r.eigenvalues[1], r.eigenvalues[2]);
  EXPECT_THROW(pca({}), Error);
}

TEST(Pca, SurfacePcaOfABoxIsTessellationIndependent) {
  Mesh box = make_box({0, 0, 0}, {4, 2, 1});
  PcaResult r = surface_pca(box);
  EXPECT_NEAR(r.mean[0], 2, 1e-9);
  EXPECT_NEAR(r.mean[1], 1, 1e-9);
  EXPECT_NEAR(std::fabs(r.axes[0][0]), 1, 1e-9);
  EXPECT_NEAR(std::fabs(r.axes[1][1]), 1, 1e-9);
  EXPECT_NEAR(std::fabs(r.axes[2][2]), 1, 1e-9);
}

TEST(Random, SequenceIsDeterministicAndUniform) {
  Random a(42), b(42), c(43);
  EXPECT_EQ(a.next_u64(), b.next_u64());
  EXPECT_NE(a.next_u64(), c.next_u64());
  Random r(1);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.01);
  for (int i = 0; i < 1000; ++i) ASSERT_LT(r.below(7), 7u);
}

TEST(SphereSampling, MinimumGeodesicDistanceHolds) {
  SphereSamplingOptions o;
  o.min_geodesic_distance = 0.1;
  auto dirs = poisson_disk_sphere(o);
  // Area per sample of a maximal Poisson-disk set lies between the disc of radius r/2 and r:
  // count between 4 pi / (pi r^2) = 400 and 4 pi / (pi (r/2)^2) = 1600.
  EXPECT_GT(dirs.size(), 400u);
  EXPECT_LT(dirs.size(), 1600u);
  double min_angle = 10;
  for (size_t i = 0; i < dirs.size(); ++i) {
    const auto& a = dirs[i];
    EXPECT_NEAR(a[0] * a[0] + a[1] * a[1] + a[2] * a[2], 1.0, 1e-12);
    for (size_t j = i + 1; j < dirs.size(); ++j) {
      const auto& b = dirs[j];
      double d = std::acos(std::min(1.0, a[0] * b[0] + a[1] * b[1] + a[2] * b[2]));
      min_angle = std::min(min_angle, d);
    }
  }
  EXPECT_GE(min_angle, 0.1 - 1e-12);
}

TEST(SphereSampling, SeededAndHemisphere) {
  SphereSamplingOptions o;
  o.min_geodesic_distance = 0.3;
  EXPECT_EQ(poisson_disk_sphere(o), poisson_disk_sphere(o));
  o.seed = 2;
  auto other = poisson_disk_sphere(o);
  o.seed = 1;
  EXPECT_NE(poisson_disk_sphere(o), other);
  o.upper_hemisphere_only = true;
  auto upper = poisson_disk_sphere(o);
  for (const auto& d : upper) EXPECT_GE(d[1], 0.0);
  EXPECT_GT(upper.size(), 10u);
  o.min_geodesic_distance = 0;
  EXPECT_THROW(poisson_disk_sphere(o), Error);
  o.min_geodesic_distance = 4;
  EXPECT_THROW(poisson_disk_sphere(o), Error);
}

TEST(Mesh, AppendAndExtractElement) {
  Mesh a = tetrahedron();
  a.element_names = {"first"};
  a.element_ids.assign(4, 0);
  Mesh b = make_box({2, 0, 0}, {3, 1, 1});
  append(a, b);
  EXPECT_EQ(a.element_names, (std::vector<std::string>{"first", "box"}));
  EXPECT_EQ(a.triangle_count(), 16u);
  EXPECT_EQ(a.normals.size(), a.positions.size());  // filled with zeros for the tetrahedron
  Mesh box = extract_element(a, 1);
  EXPECT_EQ(box.triangle_count(), 12u);
  EXPECT_EQ(box.vertex_count(), 24u);
  EXPECT_TRUE(IsClosedManifold(box));
  Mesh bad = a;
  bad.triangles.back() = 999;
  EXPECT_THROW(check_consistent(bad), Error);
}

TEST(Mesh, WithTrianglesKeepsAttributesOfTheFirstVertex) {
  Mesh a = tetrahedron();
  a.element_names = {"first"};
  a.element_ids.assign(4, 0);
  Mesh b = make_box({2, 0, 0}, {3, 1, 1});
  b.materials = {Material{"red"}};
  append(a, b);
  ASSERT_EQ(a.material_ids.size(), a.triangle_count());
  // Two triangles of the box (vertices 4.. belong to it) and one of the tetrahedron, reversed.
  const std::vector<uint32_t> idx = {a.triangles[12], a.triangles[13], a.triangles[14], a.triangles[2], a.triangles[1],
                                     a.triangles[0], a.triangles[15], a.triangles[16], a.triangles[17]};
  Mesh s = with_triangles(a, idx);
  ASSERT_EQ(s.triangle_count(), 3u);
  EXPECT_EQ(s.element_ids, (std::vector<uint32_t>{1, 0, 1}));
  EXPECT_EQ(s.material_ids, (std::vector<uint32_t>{a.material_ids[4], a.material_ids[0], a.material_ids[5]}));
  EXPECT_NE(a.material_ids[4], a.material_ids[0]);
  EXPECT_EQ(s.element_names, a.element_names);
  EXPECT_LE(s.vertex_count(), 9u);  // unused vertices dropped
  check_consistent(s);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(s.positions[3 * s.triangles[3 + i] + k], a.positions[3 * idx[3 + i] + k]);
  EXPECT_THROW(with_triangles(a, {0, 1}), Error);
  EXPECT_THROW(with_triangles(a, {0, 1, 9999}), Error);
}

TEST(Parallel, EveryItemRunsOnceAndErrorsReachTheCaller) {
  std::vector<int> hits(1000, 0);
  parallel_for(hits.size(), [&](size_t i) { hits[i] += int(i % 7) + 1; });
  for (size_t i = 0; i < hits.size(); ++i) EXPECT_EQ(hits[i], int(i % 7) + 1) << i;
  parallel_for(0, [&](size_t) { FAIL() << "no items"; });
  EXPECT_THROW(parallel_for(50, [](size_t i) { if (i == 17) throw Error("item 17"); }, 2), Error);
  size_t serial = 0;
  parallel_for(10, [&](size_t i) { serial += i; }, 1);  // one thread: plain loop
  EXPECT_EQ(serial, 45u);
}

TEST(Parallel, FormwerkThreadsSetsTheDefaultThreadCount) {
  const char* saved = std::getenv("FORMWERK_THREADS");
  const std::string before = saved ? saved : "";
  auto threads_seen = [] {
    std::mutex m;
    std::set<std::thread::id> ids;
    parallel_for(64, [&](size_t) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      std::lock_guard<std::mutex> lock(m);
      ids.insert(std::this_thread::get_id());
    });
    return ids;
  };
  setenv("FORMWERK_THREADS", "1", 1);
  EXPECT_EQ(default_threads(), 1u);
  const std::set<std::thread::id> one = threads_seen();
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(*one.begin(), std::this_thread::get_id());  // the caller's own thread, no pool
  setenv("FORMWERK_THREADS", "3", 1);
  EXPECT_EQ(default_threads(), 3u);
  EXPECT_LE(threads_seen().size(), 3u);
  for (const char* bad : {"0", "abc", "-2", "2x", "99999"}) {
    setenv("FORMWERK_THREADS", bad, 1);
    EXPECT_THROW(default_threads(), Error) << bad;
    EXPECT_THROW(parallel_for(4, [](size_t) {}), Error) << bad;
  }
  unsetenv("FORMWERK_THREADS");
  EXPECT_GE(default_threads(), 1u);
  if (saved) setenv("FORMWERK_THREADS", before.c_str(), 1);
}

TEST(SurfaceSampling, PointsLieOnTheirTrianglesAndTheStreamIsUnchanged) {
  const Mesh box = make_box({0, 0, 0}, {2, 1, 3});
  Random a(5), b(5);
  std::vector<uint32_t> tri;
  const auto with = sample_surface(box, {}, 200, a, &tri);
  const auto without = sample_surface(box, {}, 200, b);
  EXPECT_EQ(with, without);  // asking for the triangles does not change the samples
  ASSERT_EQ(tri.size(), 200u);
  for (size_t i = 0; i < with.size(); ++i) {
    // On the triangle's plane and inside its bounds.
    const uint32_t t = tri[i];
    std::array<double, 3> p[3];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) p[k][size_t(c)] = box.positions[3 * size_t(box.triangles[3 * size_t(t) + size_t(k)]) + size_t(c)];
    const std::array<double, 3> u{p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]}, v{p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const std::array<double, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    double d = 0;
    for (int c = 0; c < 3; ++c) d += n[size_t(c)] * (with[i][size_t(c)] - p[0][size_t(c)]);
    EXPECT_NEAR(d, 0, 1e-9);
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(with[i][size_t(c)], std::min({p[0][size_t(c)], p[1][size_t(c)], p[2][size_t(c)]}) - 1e-9);
      EXPECT_LE(with[i][size_t(c)], std::max({p[0][size_t(c)], p[1][size_t(c)], p[2][size_t(c)]}) + 1e-9);
    }
  }
}
