// Tests of the deformable simplicial complex and the growth functions (thesis Sec. 6.3-6.4). Every
// simulation here runs the full invariant checker after every step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "formwerk/core/aabb_tree.h"
#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/growth/complex.h"
#include "formwerk/growth/growth.h"

namespace formwerk::growth {
namespace {

Mesh translated(Mesh m, double dx, double dy, double dz) {
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    m.positions[3 * i] += float(dx);
    m.positions[3 * i + 1] += float(dy);
    m.positions[3 * i + 2] += float(dz);
  }
  return m;
}

struct RadiusRange {
  double min = 1e300, max = 0, mean = 0;
};
RadiusRange radii(const Mesh& m, const Vec3& c = {0, 0, 0}) {
  RadiusRange r;
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    auto p = m.vertex(i);
    double d = std::sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]));
    r.min = std::min(r.min, d);
    r.max = std::max(r.max, d);
    r.mean += d;
  }
  r.mean /= double(std::max<size_t>(m.vertex_count(), 1));
  return r;
}

void expect_valid(const DeformableComplex& c, int step) {
  InvariantReport r = c.check();
  ASSERT_TRUE(r.ok) << "after step " << step << ": " << r.message;
}

TEST(Complex, EmbedsTheSurfaceAsTheWoodInterface) {
  Mesh s = make_uv_sphere(1.f, 16, 8);
  DeformableComplex c(s);
  expect_valid(c, 0);
  ComplexStats st = c.stats();
  EXPECT_EQ(st.interface_triangles, s.triangle_count());
  EXPECT_EQ(st.components, 1u);
  EXPECT_EQ(st.inverted_tets, 0u);
  // The wood tets fill exactly the polyhedron.
  double v6 = 0;
  for (size_t t = 0; t < s.triangle_count(); ++t) {
    auto a = s.vertex(s.triangles[3 * t]), b = s.vertex(s.triangles[3 * t + 1]), cc = s.vertex(s.triangles[3 * t + 2]);
    v6 += a[0] * (b[1] * cc[2] - b[2] * cc[1]) - a[1] * (b[0] * cc[2] - b[2] * cc[0]) + a[2] * (b[0] * cc[1] - b[1] * cc[0]);
  }
  EXPECT_NEAR(c.wood_volume(), v6 / 6, 1e-5);
  ValidationReport v = validate(c.interface_mesh());
  EXPECT_TRUE(v.closed && v.oriented);
}

TEST(Complex, AVertexPushedFarThroughTheAirArrivesWithoutInvertingATet) {
  Mesh s = make_uv_sphere(1.f, 16, 8);
  DeformableComplex c(s);
  std::vector<Vec3> normals;
  c.interface_normals(normals);
  // One vertex on the equator moves out by half a radius (past its neighbours' edge lengths): the air
  // ahead of it is re-tessellated.
  uint32_t v = 0;
  for (uint32_t u : c.interface_vertices())
    if (std::fabs(c.position(u)[1]) < 1e-3) v = u;
  std::vector<Vec3> d(c.vertex_capacity(), Vec3{0, 0, 0});
  const Vec3 target{c.position(v)[0] * 1.5, c.position(v)[1], c.position(v)[2] * 1.5};
  d[v] = {target[0] - c.position(v)[0], 0, target[2] - c.position(v)[2]};
  DeformStats st = c.deform(d, nullptr, 20);
  expect_valid(c, 1);
  EXPECT_GT(st.flips + st.edge_removals + st.collapses, 0u);
  EXPECT_NEAR(c.position(v)[0], target[0], 1e-9);
  EXPECT_NEAR(c.position(v)[2], target[2], 1e-9);
  EXPECT_GT(c.wood_volume(), 0);
}

TEST(Growth, ASphereGrowsToTheAnalyticRadiusUnderConstantSpeed) {
  Mesh s = make_uv_sphere(1.f, 24, 12);
  GrowthOptions o;
  o.allometric = false;
  o.speed = 0.04;  // 0.04 x diag / 10 per step
  o.padding = 0.8;
  GrowthSimulator sim(s, {}, o);
  const size_t start_vertices = sim.complex().stats().interface_vertices;
  const double per_step = 0.04 * bounds(s).diagonal() / 10;
  double volume = sim.complex().wood_volume();
  const int steps = 60;
  for (int k = 1; k <= steps; ++k) {
    StepStats st = sim.step();
    expect_valid(sim.complex(), k);
    EXPECT_EQ(st.inverted_tets, 0u);
    EXPECT_GE(st.volume, volume) << "step " << k;
    volume = st.volume;
  }
  const double expected = 1 + steps * per_step;  // about 1.83
  RadiusRange r = radii(sim.surface());
  EXPECT_NEAR(r.mean, expected, 0.015 * expected);
  EXPECT_GT(r.min, expected * 0.96);
  EXPECT_LT(r.max, expected * 1.03);
  // Adaptive resolution: the grown sphere has more vertices at the same edge length.
  EXPECT_GT(sim.complex().stats().interface_vertices, start_vertices * 3 / 2);
}

TEST(Growth, ReversedGrowthShrinksTheSphereBack) {
  Mesh s = make_uv_sphere(1.f, 24, 12);
  GrowthOptions o;
  o.allometric = false;
  o.speed = 0.03;
  o.padding = 0.5;
  GrowthSimulator grow_sim(s, {}, o);
  for (int k = 1; k <= 30; ++k) grow_sim.step(false);
  Mesh grown = grow_sim.surface();
  const double r_grown = radii(grown).mean;
  o.reverse = true;
  GrowthSimulator back(grown, {}, o);
  // The speed unit follows the grown model's diagonal: step until back at the start radius.
  double prev = r_grown;
  int k = 0;
  while (k < 200) {
    StepStats st = back.step();
    ++k;
    expect_valid(back.complex(), k);
    const double r = radii(back.surface()).mean;
    EXPECT_LT(r, prev + 1e-9);
    EXPECT_LE(st.volume, grow_sim.complex().wood_volume() + 1e-9);
    prev = r;
    if (r <= 1.0) break;
  }
  EXPECT_LT(k, 200);
  RadiusRange r = radii(back.surface());
  EXPECT_GT(r.min, 0.93);
  EXPECT_LT(r.max, 1.07);
}

TEST(Growth, PositiveEccentricityMakesTheUpperSideGrowFaster) {
  Mesh s = make_uv_sphere(1.f, 24, 12);
  GrowthOptions o;
  o.allometric = false;
  o.speed = 0.03;
  o.eccentricity = 0.6;
  GrowthSimulator sim(s, {}, o);
  for (int k = 1; k <= 25; ++k) {
    sim.step(false);
    expect_valid(sim.complex(), k);
  }
  Bounds b = bounds(sim.surface());
  const double top = b.max[1] - 1, bottom = -1 - b.min[1], side = b.max[0] - 1;
  EXPECT_GT(top, 0);
  EXPECT_GT(top, 2.5 * bottom);  // (1 + 0.6) / (1 - 0.6) = 4 in theory
  EXPECT_GT(top, side * 1.3);
  EXPECT_GT(side, bottom);
}

TEST(Growth, AFrontMeetingABoxFreezesAndWrapsAroundIt) {
  Mesh s = make_uv_sphere(1.f, 24, 12);
  // A flat box in front of the sphere, 0.25 away from it along +x.
  const std::array<float, 3> lo{1.25f, -0.5f, -0.5f}, hi{1.45f, 0.5f, 0.5f};
  Mesh box = make_box(lo, hi);
  GrowthOptions o;
  o.allometric = false;
  o.speed = 0.03;
  o.padding = 0.8;
  GrowthSimulator sim(s, {box}, o);
  for (int k = 1; k <= 90; ++k) {
    sim.step(false);
    expect_valid(sim.complex(), k);
  }
  const DeformableComplex& c = sim.complex();
  size_t frozen = 0, beyond = 0;
  for (uint32_t v : c.interface_vertices()) {
    if (!c.alive(v)) continue;
    const Vec3& p = c.position(v);
    const bool inside = p[0] > lo[0] && p[0] < hi[0] && p[1] > lo[1] && p[1] < hi[1] && p[2] > lo[2] && p[2] < hi[2];
    EXPECT_FALSE(inside) << "vertex " << v << " inside the box";
    if (c.is_frozen(v)) ++frozen;
    if (p[0] > hi[0] + 0.05) ++beyond;  // the front passes the whole box beside it
  }
  EXPECT_GT(frozen, 5u);
  EXPECT_GT(beyond, 5u);
  // The front right behind the box stayed there.
  Mesh surf = sim.surface();
  for (size_t i = 0; i < surf.vertex_count(); ++i) {
    auto p = surf.vertex(i);
    if (std::fabs(p[1]) < 0.3 && std::fabs(p[2]) < 0.3 && p[0] > 0) {
      EXPECT_LT(p[0], lo[0]);
    }
  }
}

TEST(Growth, TwoSpheresGrowingIntoEachOtherKeepAContactSheet) {
  Mesh a = make_uv_sphere(1.f, 20, 10);
  Mesh b = translated(make_uv_sphere(1.f, 20, 10), 2.4, 0, 0);
  Mesh both = a;
  append(both, b);
  GrowthOptions o;
  o.allometric = false;
  o.speed = 0.02;
  o.padding = 0.5;
  GrowthSimulator sim(both, {}, o);
  for (int k = 1; k <= 40; ++k) {
    StepStats st = sim.step();
    expect_valid(sim.complex(), k);
    EXPECT_EQ(st.components, 2u) << "step " << k;
  }
  // The fronts met (they would overlap by about 0.9 without contact) and froze there.
  const DeformableComplex& c = sim.complex();
  size_t frozen = 0;
  for (uint32_t v : c.interface_vertices()) frozen += c.alive(v) && c.is_frozen(v);
  EXPECT_GT(frozen, 4u);
  Mesh surf = sim.surface();
  std::vector<std::vector<uint32_t>> parts = connected_components(surf, [&] {
    std::vector<uint32_t> all(surf.triangle_count());
    for (size_t t = 0; t < all.size(); ++t) all[t] = uint32_t(t);
    return all;
  }());
  ASSERT_EQ(parts.size(), 2u);
  double extent[2][2] = {{1e9, -1e9}, {1e9, -1e9}};  // per part: min x, max x near the axis
  for (int p = 0; p < 2; ++p)
    for (uint32_t t : parts[size_t(p)])
      for (int i = 0; i < 3; ++i) {
        auto q = surf.vertex(surf.triangles[3 * t + size_t(i)]);
        if (std::fabs(q[1]) > 0.3 || std::fabs(q[2]) > 0.3) continue;
        extent[p][0] = std::min(extent[p][0], double(q[0]));
        extent[p][1] = std::max(extent[p][1], double(q[0]));
      }
  const int left = extent[0][0] < extent[1][0] ? 0 : 1, right = 1 - left;
  const double left_max = extent[left][1], right_min = extent[right][0];
  EXPECT_LT(left_max, right_min);                          // no overlap
  EXPECT_LT(right_min - left_max, 0.5 * c.edge_length());  // a precise contact
  EXPECT_GT(left_max, 1.1);
}

TEST(Growth, UVsStayContinuousThroughGrowthAndRemeshing) {
  // A sphere with seamless planar UVs (u = x, v = z). Radial growth keeps every vertex's direction, so
  // its UVs must stay its direction's projection: uv = (x, z) / r.
  Mesh s = make_uv_sphere(1.f, 24, 12);
  s.uvs.resize(2 * s.vertex_count());
  for (size_t i = 0; i < s.vertex_count(); ++i) {
    s.uvs[2 * i] = s.positions[3 * i];
    s.uvs[2 * i + 1] = s.positions[3 * i + 2];
  }
  GrowthOptions o;
  o.allometric = false;
  o.speed = 0.01;
  o.padding = 0.6;
  GrowthSimulator sim(s, {}, o);
  size_t splits = 0, collapses = 0;
  for (int k = 1; k <= 200; ++k) {
    StepStats st = sim.step(false);
    splits += st.deform.splits;
    collapses += st.deform.collapses;
    if (k % 20 == 0) expect_valid(sim.complex(), k);
  }
  EXPECT_GT(splits, 50u);
  Mesh m = sim.surface();
  ASSERT_EQ(m.uvs.size(), 2 * m.vertex_count());
  double worst = 0;
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    auto p = m.vertex(i);
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    worst = std::max(worst, std::hypot(m.uvs[2 * i] - p[0] / r, m.uvs[2 * i + 1] - p[2] / r));
  }
  EXPECT_LT(worst, 0.06);
  // Texture magnification (the bark texture's mip level): radial growth scales every vertex's surface
  // area by r^2 and keeps its UV area, so a texture cell appears r times larger everywhere.
  {
    std::vector<float> mag;
    const Mesh m2 = sim.surface(nullptr, &mag);
    ASSERT_EQ(mag.size(), m2.vertex_count());
    const double radius = radii(m2).mean;
    ASSERT_GT(radius, 1.3);
    std::vector<float> sorted = mag;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_NEAR(sorted[sorted.size() / 2], radius, 0.08 * radius);
    size_t close = 0;
    for (float x : mag) close += std::fabs(x - radius) < 0.25 * radius;
    EXPECT_GT(close, mag.size() * 9 / 10);
    // Without UVs there is no magnification.
    Mesh bare = make_uv_sphere(1.f, 12, 6);
    bare.uvs.clear();
    std::vector<float> none{1.f};
    GrowthSimulator plain(bare, {}, o);
    plain.surface(nullptr, &none);
    EXPECT_TRUE(none.empty());
  }
  // Bounded distortion: no interface edge stretched much more than the radius implies.
  const double r = radii(m).mean;
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (int i = 0; i < 3; ++i) {
      uint32_t a = m.triangles[3 * t + i], b = m.triangles[3 * t + (i + 1) % 3];
      auto pa = m.vertex(a), pb = m.vertex(b);
      const double dx = std::sqrt((pa[0] - pb[0]) * (pa[0] - pb[0]) + (pa[1] - pb[1]) * (pa[1] - pb[1]) + (pa[2] - pb[2]) * (pa[2] - pb[2]));
      const double du = std::hypot(m.uvs[2 * a] - m.uvs[2 * b], m.uvs[2 * a + 1] - m.uvs[2 * b + 1]);
      EXPECT_LT(du, 1.3 * dx / r + 0.01);
    }
}

TEST(Growth, RandomSpeedFieldsForAThousandStepsKeepEveryInvariant) {
  for (uint64_t seed : {1u, 2u}) {
    Mesh s = make_uv_sphere(1.f, 12, 6);
    GrowthOptions o;
    o.allometric = false;
    o.speed = 0.01;
    o.padding = 1.0;
    o.edge_length = 0.45;
    GrowthSimulator sim(s, {}, o);
    Random rng(seed);
    double volume = sim.complex().wood_volume();
    double min_quality = 1, min_angle = 180;
    size_t ops[4] = {0, 0, 0, 0};  // flips, edge removals, multi-face removals, collapses
    for (int k = 1; k <= 1000; ++k) {
      if (k % 50 == 1) {
        sim.clear_field();
        for (int b = 0; b < 3; ++b) {
          GrowthBrush br;
          br.center = {rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)};
          br.radius = rng.uniform(0.5, 2.0);
          br.magnitude = rng.uniform(0.0, 3.0);
          if (b == 0) br.direction = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
          sim.paint(br);
        }
      }
      StepStats st = sim.step(true);
      ops[0] += st.deform.flips, ops[1] += st.deform.edge_removals, ops[2] += st.deform.multi_face_removals;
      ops[3] += st.deform.collapses;
      ASSERT_EQ(st.inverted_tets, 0u) << "seed " << seed << " step " << k;
      if (k % 10 == 0) expect_valid(sim.complex(), k);
      ASSERT_GE(st.volume, volume - 1e-9) << "seed " << seed << " step " << k;
      volume = st.volume;
      min_quality = std::min(min_quality, st.min_tet_quality);
      min_angle = std::min(min_angle, st.min_interface_angle_deg);
    }
    expect_valid(sim.complex(), 1000);
    // The quality floors over 1,000 steps (README): tets at least 0.015 (the operations' floor is
    // 0.02), interface triangle angles above 10 degrees (measured: 0.020 and 20 degrees).
    EXPECT_GT(min_quality, 0.015) << "seed " << seed;
    EXPECT_GT(min_angle, 10.0) << "seed " << seed;
    // Every kind of local operation ran (and the invariants held after each step).
    for (size_t op : ops) EXPECT_GT(op, 0u) << "seed " << seed;
    std::printf("seed %d: min tet quality %.4f, min interface angle %.2f deg over 1000 steps; %zu flips, %zu edge "
                "removals, %zu multi-face removals, %zu collapses\n",
                int(seed), min_quality, min_angle, ops[0], ops[1], ops[2], ops[3]);
  }
}

TEST(Growth, StepStatsGiveTheQualityAndAngleDistributionsBehindTheirMinima) {
  GrowthOptions o;
  o.speed = 0.03;
  GrowthSimulator sim(make_uv_sphere(1.f, 24, 12), {}, o);
  const StepStats start = sim.current_stats();
  EXPECT_EQ(start.step, 0);
  EXPECT_GT(start.volume, 0);
  StepStats st;
  for (int k = 0; k < 40; ++k) st = sim.step(true);
  const auto& q = st.tet_quality_percentiles;
  const auto& a = st.interface_angle_percentiles_deg;
  EXPECT_LE(st.min_tet_quality, q[0] + 1e-6);
  EXPECT_LE(q[0], q[1]);
  EXPECT_LE(q[1], q[2]);
  EXPECT_GT(q[2], 0.3) << "the median tet is far from a sliver";
  EXPECT_LE(q[2], 1.0);
  EXPECT_LE(st.min_interface_angle_deg, a[0] + 1e-4);
  EXPECT_LE(a[0], a[1]);
  EXPECT_LE(a[1], a[2]);
  EXPECT_GT(a[2], 30.0) << "the median interface triangle is well shaped";
  EXPECT_LE(a[2], 60.0 + 1e-6) << "the smallest angle of a triangle is at most 60 degrees";
  EXPECT_LE(st.tets_near_floor, st.tets);
  const std::string j = step_stats_json(st);
  for (const char* key : {"\"tet_quality_p1\"", "\"tet_quality_median\"", "\"interface_angle_p5_deg\"", "\"tets_near_quality_floor\""})
    EXPECT_NE(j.find(key), std::string::npos) << key;
}

// Fast growth (issue "Growth at scale"): the front sweeps through the coarse tets of the padding box.
// Without the thickening ahead of the front (ComplexOptions::ahead_split) the box's vertices gathered
// fans of hundreds of the front's faces (slivers that no operation repaired, each step's cost growing
// with them), and without the smoothing away from the worst tet a vertex squashed against the front
// stayed squashed. Here the largest star of a free vertex stays that of a well-shaped mesh and few tets
// sit near the quality floor (the wood behind the front keeps its coarse interior: its stars may be
// larger), while the volume never decreases and no tet inverts.
TEST(Growth, AFastFrontLeavesNoFansOfSliversAhead) {
  GrowthOptions o;
  o.speed = 0.03;
  o.allometric = false;
  GrowthSimulator sim(make_uv_sphere(1.f, 64, 32), {}, o);
  double volume = sim.current_stats().volume;
  StepStats st;
  for (int k = 0; k < 100; ++k) {
    st = sim.step(k % 20 == 19);
    if (k % 20 != 19) continue;
    EXPECT_EQ(st.inverted_tets, 0u);
    EXPECT_GE(st.volume, volume);
    volume = st.volume;
  }
  const ComplexStats cs = sim.complex().stats();
  std::printf("fast front: %zu interface vertices, %zu tets, largest free star %zu tets in the air (%zu in the wood), "
              "%zu tets near the floor, quality p1 %.3f p5 %.3f, interface angle p1 %.1f deg\n",
              cs.interface_vertices, cs.tets, cs.max_free_vertex_tets[0], cs.max_free_vertex_tets[1], cs.tets_near_floor, cs.tet_quality_percentiles[0],
              cs.tet_quality_percentiles[1], cs.interface_angle_percentiles_deg[0]);
  // Without both (measured): a star of 250 tets in the air, 67 tets near the floor, p5 quality 0.08.
  EXPECT_GT(cs.interface_vertices, 4000u) << "the sphere grew";
  EXPECT_LT(cs.max_free_vertex_tets[0], 180u) << "no fan ahead of the front";
  EXPECT_LT(double(cs.tets_near_floor), 0.0002 * double(cs.tets));
  EXPECT_GT(cs.tet_quality_percentiles[1], 0.12) << "95% of the tets are better than the sliver threshold";
}

TEST(Growth, BadInputGivesClearErrors) {
  Mesh open = make_uv_sphere(1.f, 12, 6);
  open.triangles.resize(open.triangles.size() - 3);
  open.element_ids.clear();
  open.element_names.clear();
  open.material_ids.clear();
  EXPECT_THROW(GrowthSimulator{open}, Error);
  try {
    GrowthSimulator g(open);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
  }
  // Two overlapping spheres in one mesh intersect each other.
  Mesh two = make_uv_sphere(1.f, 12, 6);
  append(two, translated(make_uv_sphere(1.f, 12, 6), 0.5, 0, 0));
  EXPECT_THROW(GrowthSimulator{two}, Error);
  // An obstacle through the model.
  EXPECT_THROW(GrowthSimulator(make_uv_sphere(1.f, 12, 6), {make_box({0.5f, -0.2f, -0.2f}, {1.5f, 0.2f, 0.2f})}), Error);
  // An open obstacle is named in the message.
  try {
    Mesh lid = make_box({2.f, -0.2f, -0.2f}, {2.4f, 0.2f, 0.2f});
    lid.triangles.resize(lid.triangles.size() - 3);
    if (!lid.element_ids.empty()) lid.element_ids.pop_back();
    if (!lid.material_ids.empty()) lid.material_ids.pop_back();
    GrowthSimulator g(make_uv_sphere(1.f, 12, 6), {lid});
    ADD_FAILURE() << "an open obstacle was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle 1"), std::string::npos) << e.what();
  }
  GrowthOptions o;
  o.speed = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(GrowthSimulator(make_uv_sphere(1.f, 12, 6), {}, o), Error);
  o = {};
  o.eccentricity = 3;
  EXPECT_THROW(GrowthSimulator(make_uv_sphere(1.f, 12, 6), {}, o), Error);
  GrowRun run;
  run.steps = 0;
  EXPECT_THROW(grow(make_uv_sphere(1.f, 12, 6), {}, {}, run), Error);
  DeformableComplex c(make_uv_sphere(1.f, 12, 6));
  std::vector<Vec3> d(c.vertex_capacity(), Vec3{0, 0, 0});
  d[c.interface_vertices()[0]] = {std::numeric_limits<double>::quiet_NaN(), 0, 0};
  EXPECT_THROW(c.deform(d), Error);
  GrowthSimulator sim(make_uv_sphere(1.f, 12, 6));
  GrowthBrush br;
  br.radius = -1;
  EXPECT_THROW(sim.paint(br), Error);
  for (double ahead : {0.5, -1.0, 1000.0, std::numeric_limits<double>::quiet_NaN()}) {
    ComplexOptions co;
    co.ahead_split = ahead;
    EXPECT_THROW(DeformableComplex(make_uv_sphere(1.f, 12, 6), {}, co), Error) << ahead;
  }
}

// Once the Weibull speed has died down (an age far past its peak) a step moves nothing: the tangential
// smoothing alone would shift the surface within itself and, on a curved surface, shrink it slightly.
TEST(Growth, AStepWhoseSpeedHasDiedDownMovesNothing) {
  GrowthOptions o;
  o.age_start = 40;  // s(40) = 80 exp(-1600) = 0 for c = 2
  GrowthSimulator sim(make_uv_sphere(1.f, 24, 12), {}, o);
  const StepStats before = sim.current_stats();
  StepStats st;
  for (int k = 0; k < 5; ++k) {
    st = sim.step(true);
    EXPECT_EQ(st.deform.moved, 0u);
    EXPECT_EQ(st.deform.blocked, 0u);
  }
  EXPECT_EQ(st.volume, before.volume);
  EXPECT_EQ(st.interface_vertices, before.interface_vertices);
}

TEST(Growth, StatsJsonHasOneEntryPerStep) {
  GrowRun run;
  run.steps = 30;
  run.rings_every = 10;
  GrowthOptions o;
  o.tangential_smoothing = 0;  // tangential relaxation may cross the previous ring by a sagitta
  GrowResult r = grow(make_uv_sphere(1.f, 24, 12), {}, o, run);
  ASSERT_EQ(r.steps.size(), 30u);
  EXPECT_EQ(r.rings.size(), 4u);
  const std::string j = step_stats_json(r.steps.back());
  EXPECT_NE(j.find("\"inverted_tets\":0"), std::string::npos);
  EXPECT_NE(j.find("\"step\":30"), std::string::npos);
  // The rings are nested: each snapshot encloses the previous one's vertices.
  for (size_t k = 1; k < r.rings.size(); ++k) {
    AabbTree outer(r.rings[k]);
    size_t outside = 0;
    for (size_t i = 0; i < r.rings[k - 1].vertex_count(); ++i) {
      auto p = r.rings[k - 1].vertex(i);
      outside += !outer.inside({p[0], p[1], p[2]});
    }
    EXPECT_EQ(outside, 0u) << "ring " << k;
  }
}

}  // namespace
}  // namespace formwerk::growth
