// Tests of the bark crack model (thesis Sec. 6.5): stress, relaxation, separation, crack insertion,
// crack geometry and the coupling to growth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "formwerk/core/vec.h"
#include "formwerk/core/error.h"
#include "formwerk/core/random.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/growth/cracks.h"
#include "formwerk/growth/growth.h"

namespace formwerk::growth {
namespace {


// An open tube of radius r along y, from y = 0 to `height`, with jittered vertices (so that no mesh
// direction is preferred) and alternating diagonals.
Mesh jittered_tube(double r, double height, int segments, uint64_t seed = 7) {
  const double h = 2 * kPi * r / segments;
  const int rows = std::max(2, int(std::round(height / (h * 0.866))));
  Random rng(seed);
  Mesh m;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i < segments; ++i) {
      const bool edge_row = j == 0 || j == rows;
      const double a = (i + 0.5 * (j % 2) + (edge_row ? 0 : 0.25 * (rng.uniform() - 0.5))) * 2 * kPi / segments;
      const double y = height * j / rows + (edge_row ? 0 : 0.25 * h * (rng.uniform() - 0.5));
      m.positions.insert(m.positions.end(), {float(r * std::cos(a)), float(y), float(-r * std::sin(a))});
    }
  auto id = [segments](int i, int j) { return uint32_t(j * segments + ((i % segments) + segments) % segments); };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < segments; ++i) {
      // Offset rows: row j + 1 is shifted by half a segment when j is even.
      if (j % 2 == 0) {
        m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j), id(i, j + 1)});
        m.triangles.insert(m.triangles.end(), {id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      }
    }
  return m;
}

// A jittered flat grid in the xz plane (normal +y), n x n quads of size h.
Mesh jittered_plane(int n, double h, uint64_t seed = 3) {
  Random rng(seed);
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool border = i == 0 || j == 0 || i == n || j == n;
      const double jx = border ? 0 : 0.3 * h * (rng.uniform() - 0.5), jz = border ? 0 : 0.3 * h * (rng.uniform() - 0.5);
      m.positions.insert(m.positions.end(), {float(i * h + jx), 0.f, float(j * h + jz)});
    }
  auto id = [n](int i, int j) { return uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if ((i + j) % 2 == 0) {
        m.triangles.insert(m.triangles.end(), {id(i, j), id(i, j + 1), id(i + 1, j)});
        m.triangles.insert(m.triangles.end(), {id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)});
      } else {
        m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i + 1, j)});
        m.triangles.insert(m.triangles.end(), {id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      }
    }
  return m;
}

Sym3 outer(const Vec3& a, double s) {
  return {s * a[0] * a[0], s * a[1] * a[1], s * a[2] * a[2], s * a[0] * a[1], s * a[0] * a[2], s * a[1] * a[2]};
}

Vec3 centroid(const Mesh& m, size_t f) {
  Vec3 c{0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    auto p = m.vertex(m.triangles[3 * f + size_t(k)]);
    for (int i = 0; i < 3; ++i) c[size_t(i)] += p[size_t(i)] / 3.0;
  }
  return c;
}

// Hoop (around y) or axial (along y) tension on every face of a tube.
void tube_tension(CrackSimulator& sim, bool hoop, double s) {
  const Mesh m = sim.surface();
  for (size_t f = 0; f < m.triangle_count(); ++f) {
    const Vec3 c = centroid(m, f);
    const double l = std::hypot(c[0], c[2]);
    const Vec3 around{-c[2] / l, 0, c[0] / l};
    sim.set_face_stress(f, outer(hoop ? around : Vec3{0, 1, 0}, s));
  }
}

// Length-weighted mean angle (degrees, 0-90) between the crack edges and the y axis.
double mean_angle_to_y(const CrackSimulator& sim) {
  const Mesh m = sim.surface();
  double sum = 0, wsum = 0;
  for (const auto& e : sim.crack_edges()) {
    auto a = m.vertex(e[0]), b = m.vertex(e[1]);
    const double d[3] = {double(b[0] - a[0]), double(b[1] - a[1]), double(b[2] - a[2])};
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    sum += l * std::acos(std::min(1.0, std::fabs(d[1]) / l)) * 180 / kPi;
    wsum += l;
  }
  return wsum > 0 ? sum / wsum : -1;
}

double total_area(const Mesh& m) {
  double a = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) a += triangle_area(m, t);
  return a;
}

TEST(Cracks, NoStressNoCracks) {
  CrackSimulator sim(jittered_tube(1, 4, 40));
  for (int i = 0; i < 20; ++i) {
    CrackStats st = sim.iterate();
    EXPECT_EQ(st.new_edges, 0u);
  }
  EXPECT_EQ(sim.stats().crack_edges, 0u);
  EXPECT_EQ(sim.stats().max_stress, 0.0);
}

TEST(Cracks, SeparationStressOfUniformStressInARegularFan) {
  // A regular hexagonal fan around vertex 0 (flat, normal +z).
  Mesh m;
  m.positions = {0, 0, 0};
  for (int i = 0; i < 6; ++i) m.positions.insert(m.positions.end(), {float(std::cos(i * kPi / 3)), float(std::sin(i * kPi / 3)), 0.f});
  for (uint32_t i = 0; i < 6; ++i) m.triangles.insert(m.triangles.end(), {0u, 1 + i, 1 + (i + 1) % 6});
  CrackOptions o;
  o.threshold = 10;
  CrackSimulator sim(m, o);
  // Isotropic s: the separation tensor is s P / 8 (P the link length 6), reported as 2 pi / P of it.
  for (size_t f = 0; f < 6; ++f) sim.set_face_stress(f, {0.5, 0.5, 0, 0, 0, 0});
  EXPECT_NEAR(sim.separation_stress()[0], kPi / 4 * 0.5, 1e-6);
  // Uniform compression never separates.
  for (size_t f = 0; f < 6; ++f) sim.set_face_stress(f, {-0.5, -0.5, 0, 0, 0, 0});
  EXPECT_LE(sim.separation_stress()[0], 1e-12);
  // Uniaxial tension s along x: s / 4 times the sum of |e_y| over the hexagon's edges (2 sqrt 3),
  // times 2 pi / 6 (s for a circular link).
  for (size_t f = 0; f < 6; ++f) sim.set_face_stress(f, {0.5, 0, 0, 0, 0, 0});
  EXPECT_NEAR(sim.separation_stress()[0], 0.5 * kPi * std::sqrt(3.0) / 6, 1e-6);
  // Only the node's own forces count: stress on the far side of a crack edge does not.
  EXPECT_GT(sim.separation_stress()[0], 0.4);
}

double stress_energy(const CrackSimulator& sim) {
  const Mesh m = sim.surface();
  double e = 0;
  for (size_t f = 0; f < m.triangle_count(); ++f) {
    const Sym3& s = sim.face_stress(f);
    e += triangle_area(m, f) * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + 2 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]));
  }
  return e;
}

TEST(Cracks, RelaxationLowersTheStressEnergyAndKeepsTotalStressBounded) {
  CrackOptions o;
  o.threshold = 1e6;
  CrackSimulator sim(jittered_tube(1, 3, 32), o);
  Random rng(5);
  for (size_t f = 0; f < sim.face_count(); ++f) sim.set_face_stress(f, outer({rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5}, rng.uniform()));
  const double total0 = sim.stats().total_stress, energy0 = stress_energy(sim);
  double energy = energy0;
  for (int i = 0; i < 100; ++i) {
    sim.relax(1);
    const double now = stress_energy(sim);
    EXPECT_LE(now, energy * (1 + 1e-9)) << "step " << i;
    energy = now;
    EXPECT_LE(sim.stats().total_stress, 1.05 * total0);
  }
  EXPECT_LT(energy, 0.9 * energy0);  // random stress is far from equilibrium
}

TEST(Cracks, UniformStressOnAFlatMeshRelaxesOnlyAtFreeEdges) {
  CrackOptions o;
  o.threshold = 1e6;
  CrackSimulator sim(jittered_plane(12, 1.0), o);
  const Sym3 s = outer({1, 0, 0}, 0.3);
  for (size_t f = 0; f < sim.face_count(); ++f) sim.set_face_stress(f, s);
  sim.relax(1);
  const Mesh m = sim.surface();
  size_t inner = 0;
  for (size_t f = 0; f < m.triangle_count(); ++f) {
    const Vec3 c = centroid(m, f);
    if (c[0] < 2.5 || c[0] > 9.5 || c[2] < 2.5 || c[2] > 9.5) continue;  // two rings from the border
    ++inner;
    for (int k = 0; k < 6; ++k) ASSERT_NEAR(sim.face_stress(f)[size_t(k)], s[size_t(k)], 1e-6);
  }
  EXPECT_GT(inner, 50u);
  EXPECT_LT(sim.stats().total_stress, 0.3 * 144 * 0.999);  // the border relaxed
}

TEST(Cracks, HoopTensionOnACylinderGivesAxialCracksAndAxialTensionRings) {
  for (int hoop = 0; hoop < 2; ++hoop) {
    CrackOptions o;
    o.threshold = 0.2;
    CrackSimulator sim(jittered_tube(1, 6, 48), o);
    tube_tension(sim, hoop == 1, 0.3);
    for (int i = 0; i < 30; ++i) sim.iterate();
    const CrackStats st = sim.stats();
    ASSERT_GT(st.crack_edges, 30u) << (hoop ? "hoop" : "axial");
    const double angle = mean_angle_to_y(sim);
    if (hoop) EXPECT_LT(angle, 15.0);
    else EXPECT_GT(angle, 75.0);
    const ValidationReport r = validate(sim.surface());
    EXPECT_TRUE(r.manifold);
    EXPECT_TRUE(r.oriented);
  }
}

TEST(Cracks, CrackInsertionKeepsTheSurfaceAndTheStressOfSplitFaces) {
  CrackOptions o;
  o.threshold = 0.2;
  o.snap_angle = 0;  // every crack edge splits the edge it crosses
  o.relaxation_steps = 0;
  const Mesh plane = jittered_plane(16, 1.0);
  CrackSimulator sim(plane, o);
  const Sym3 s = outer({1, 0, 0}, 0.5);
  for (size_t f = 0; f < sim.face_count(); ++f) sim.set_face_stress(f, s);
  for (int i = 0; i < 5; ++i) sim.iterate();
  const Mesh after = sim.surface();
  EXPECT_GT(after.vertex_count(), plane.vertex_count());
  EXPECT_NEAR(total_area(after), total_area(plane), 1e-6 * total_area(plane));
  for (size_t f = 0; f < sim.face_count(); ++f)
    for (int k = 0; k < 6; ++k) ASSERT_NEAR(sim.face_stress(f)[size_t(k)], s[size_t(k)], 1e-12);
  const ValidationReport r = validate(after);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.oriented);
  EXPECT_EQ(r.degenerate_triangles, 0u);
  // Tension along x cracks along z.
  double sum = 0, wsum = 0;
  for (const auto& e : sim.crack_edges()) {
    auto a = after.vertex(e[0]), b = after.vertex(e[1]);
    const double dx = b[0] - a[0], dz = b[2] - a[2], l = std::hypot(dx, dz);
    sum += l * std::acos(std::min(1.0, std::fabs(dz) / l)) * 180 / kPi;
    wsum += l;
  }
  ASSERT_GT(wsum, 0);
  EXPECT_LT(sum / wsum, 20.0);
}

TEST(Cracks, CrackCountGrowsWithStressAndFallsWithTheThreshold) {
  // Run to the end: until relaxation against the cracks leaves no node above the threshold.
  auto edges = [](double stress, double threshold) {
    CrackOptions o;
    o.threshold = threshold;
    o.relaxation_steps = 5;
    CrackSimulator sim(jittered_tube(1, 4, 40), o);
    StressPatternOptions p;
    p.pattern = StressPattern::kVertical;
    p.stress = stress;
    sim.apply_pattern(p);
    int quiet = 0;
    for (int i = 0; i < 400 && quiet < 10; ++i) {
      const CrackStats st = sim.iterate();
      quiet = st.new_edges ? 0 : quiet + 1;
      // At rest no node that can still crack is above the threshold.
      if (!st.new_edges) {
        EXPECT_LE(st.max_stress, threshold) << "iteration " << i;
      }
    }
    EXPECT_EQ(quiet, 10) << "still cracking after 400 iterations";
    return sim.stats().crack_edges;
  };
  const size_t low = edges(0.25, 0.2), high = edges(0.6, 0.2), strict = edges(0.6, 0.4);
  EXPECT_LT(low, high);
  EXPECT_LT(strict, high);
  EXPECT_EQ(edges(0.15, 0.2), 0u);  // below the threshold nothing cracks
}

TEST(Cracks, TipStressMakesFewerLongerCracks) {
  auto run = [](double alpha) {
    CrackOptions o;
    o.threshold = 0.2;
    o.tip_stress = alpha;
    CrackSimulator sim(jittered_tube(1, 6, 48), o);
    StressPatternOptions p;
    p.pattern = StressPattern::kVertical;
    p.stress = 0.3;
    sim.apply_pattern(p);
    for (int i = 0; i < 25; ++i) sim.iterate();
    return sim.stats();
  };
  const CrackStats with = run(0.6), without = run(0);
  ASSERT_GT(with.crack_components, 0u);
  ASSERT_GT(without.crack_components, 0u);
  EXPECT_LT(with.crack_components, without.crack_components);
  EXPECT_GT(with.crack_length / double(with.crack_components), without.crack_length / double(without.crack_components));
}

TEST(Cracks, AStrokeMakesACrackAlongIt) {
  CrackOptions o;
  o.threshold = 0.2;
  const Mesh plane = jittered_plane(30, 1.0);
  CrackSimulator sim(plane, o);
  StressStroke s;
  s.points = {{5, 0, 5}, {25, 0, 25}};  // a diagonal stroke
  s.radius = 1.5;
  sim.apply_strokes({s});
  for (int i = 0; i < 20; ++i) sim.iterate();
  const Mesh m = sim.surface();
  const auto edges = sim.crack_edges();
  ASSERT_GT(edges.size(), 10u);
  double along = 0, total = 0;
  for (const auto& e : edges) {
    auto a = m.vertex(e[0]), b = m.vertex(e[1]);
    // Every crack edge within the stroke's radius plus two edge lengths of the stroke.
    for (auto p : {a, b}) {
      const double t = std::clamp((p[0] + p[2] - 10.0) / 40.0, 0.0, 1.0);
      const double qx = 5 + 20 * t, qz = 5 + 20 * t;
      EXPECT_LT(std::hypot(p[0] - qx, p[2] - qz), 3.5);
    }
    const double dx = b[0] - a[0], dz = b[2] - a[2], l = std::hypot(dx, dz);
    along += std::fabs(dx + dz) / std::sqrt(2.0);
    total += l;
  }
  EXPECT_GT(along / total, 0.8);  // mostly parallel to the stroke
}

TEST(Cracks, CurvatureStressFollowsTheLargestCurvature) {
  CrackOptions o;
  o.threshold = 1e6;
  CrackSimulator sim(jittered_tube(0.5, 3, 40), o);
  sim.add_curvature_stress(1.0);
  // On a cylinder of radius r: |kappa| = 1 / r around the axis, 0 along it; times W x a tenth of the diagonal.
  const Mesh m = sim.surface();
  const double unit = bounds(m).diagonal() / 10;
  double hoop = 0, axial = 0;
  size_t n = 0;
  for (size_t f = 0; f < m.triangle_count(); ++f) {
    const Vec3 c = centroid(m, f);
    if (c[1] < 0.5 || c[1] > 2.5) continue;  // away from the open ends
    const double l = std::hypot(c[0], c[2]);
    const Vec3 around{-c[2] / l, 0, c[0] / l};
    const Sym3& s = sim.face_stress(f);
    hoop += s[0] * around[0] * around[0] + s[2] * around[2] * around[2] + 2 * s[4] * around[0] * around[2];
    axial += s[1];
    ++n;
  }
  EXPECT_NEAR(hoop / double(n), unit / 0.5, 0.15 * unit / 0.5);
  EXPECT_LT(std::fabs(axial / double(n)), 0.1 * unit / 0.5);
}

TEST(Cracks, BadParametersAndInputGiveClearErrors) {
  const Mesh tube = jittered_tube(1, 2, 16);
  CrackOptions o;
  o.threshold = -1;
  EXPECT_THROW(CrackSimulator(tube, o), Error);
  o = {};
  o.threshold = std::nan("");
  EXPECT_THROW(CrackSimulator(tube, o), Error);
  o = {};
  o.tip_stress = 2;
  EXPECT_THROW(CrackSimulator(tube, o), Error);
  o = {};
  o.snap_angle = 4;
  EXPECT_THROW(CrackSimulator(tube, o), Error);
  CrackSimulator sim(tube);
  EXPECT_THROW(sim.set_face_stress(0, {std::nan(""), 0, 0, 0, 0, 0}), Error);
  EXPECT_THROW(sim.add_curvature_stress(-1), Error);
  EXPECT_THROW(sim.apply_strokes({StressStroke{}}), Error);
  EXPECT_THROW(CrackSimulator(Mesh{}), Error);
  Mesh nm = tube;  // a triangle used twice in one direction: not manifold
  nm.triangles.insert(nm.triangles.end(), tube.triangles.begin(), tube.triangles.begin() + 3);
  EXPECT_THROW(CrackSimulator{nm}, Error);
}

TEST(CrackGeometry, DisplacedSurfaceIsClosedManifoldAndDeepestOnTheCrack) {
  Mesh sphere = make_uv_sphere(1.f, 48, 24);
  RepairReport rr = repair(sphere);
  ASSERT_TRUE(rr.after.closed);
  CrackOptions o;
  o.threshold = 0.2;
  CrackSimulator sim(sphere, o);
  StressPatternOptions p;
  p.pattern = StressPattern::kVertical;
  p.stress = 0.35;
  sim.apply_pattern(p);
  for (int i = 0; i < 5; ++i) sim.iterate();
  ASSERT_GT(sim.stats().crack_edges, 10u);
  const Mesh surface = sim.surface();
  std::vector<float> depth;
  const Mesh out = crack_geometry(surface, sim.crack_edges(), {}, &depth);
  EXPECT_GT(out.vertex_count(), surface.vertex_count());  // refined near the cracks
  const ValidationReport r = validate(out);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.oriented);
  EXPECT_FALSE(self_intersects(out));
  const float deepest = *std::max_element(depth.begin(), depth.end());
  EXPECT_GT(deepest, 0.f);
  size_t moved = 0;
  for (float d : depth) moved += d > 0;
  EXPECT_LT(moved, out.vertex_count() / 2);
  // Without cracks nothing moves.
  std::vector<float> none;
  const Mesh same = crack_geometry(surface, {}, {}, &none);
  EXPECT_EQ(same.vertex_count(), surface.vertex_count());
  EXPECT_EQ(*std::max_element(none.begin(), none.end()), 0.f);
}

// Mean angle (degrees) to the y axis of the crack edges on the side of a vertical trunk.
double side_angle(const CrackSimulator& sim, double y0, double y1) {
  const Mesh m = sim.surface();
  double sum = 0, wsum = 0;
  for (const auto& e : sim.crack_edges()) {
    auto a = m.vertex(e[0]), b = m.vertex(e[1]);
    if (a[1] < y0 || a[1] > y1 || b[1] < y0 || b[1] > y1) continue;
    const double d[3] = {double(b[0] - a[0]), double(b[1] - a[1]), double(b[2] - a[2])};
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    sum += l * std::acos(std::min(1.0, std::fabs(d[1]) / l)) * 180 / kPi;
    wsum += l;
  }
  return wsum > 0 ? sum / wsum : -1;
}

// Mean hoop-and-axial stress (s_xx + s_yy + s_zz) over the faces: the trace, twice the mean principal stress.
double mean_trace(const CrackSimulator& sim) {
  double sum = 0;
  for (size_t f = 0; f < sim.face_count(); ++f) sum += sim.face_stress(f)[0] + sim.face_stress(f)[1] + sim.face_stress(f)[2];
  return sum / double(sim.face_count());
}

TEST(GrowthCracks, EachStressMappingTurnsAScaledSphereIntoItsStretch) {
  // The sphere scaled by k about its centre, as a growth step would move it (same ids, no events).
  const Mesh sphere = make_uv_sphere(1.f, 40, 20);
  std::vector<uint32_t> ids(sphere.vertex_count());
  for (uint32_t i = 0; i < ids.size(); ++i) ids[i] = i;
  auto scaled = [&](double k) {
    Mesh m = sphere;
    for (float& x : m.positions) x = float(x * k);
    return m;
  };
  CrackOptions o;
  o.threshold = 1e6;
  auto after = [&](CrackCoupling::Mapping mapping, double k) {
    CrackSimulator sim(sphere, o, ids);
    CrackCoupling c;
    c.mapping = mapping;
    const CrackTransfer t = sim.update_surface(scaled(k), ids, {}, c);
    EXPECT_EQ(t.faces_carried, sphere.triangle_count());
    return mean_trace(sim) / 2;  // the mean principal stress
  };
  // Normal growth: the displacement along the normal (0.1) times the curvature now (1 / 1.1).
  EXPECT_NEAR(after(CrackCoupling::Mapping::kNormalGrowth, 1.1), 0.1 / 1.1, 0.005);
  // Strain: 1 - 1 / k, stretched or squeezed; tension only drops the squeeze.
  EXPECT_NEAR(after(CrackCoupling::Mapping::kStrain, 1.1), 1 - 1 / 1.1, 0.005);
  EXPECT_NEAR(after(CrackCoupling::Mapping::kStrain, 0.9), 1 - 1 / 0.9, 0.005);
  EXPECT_NEAR(after(CrackCoupling::Mapping::kTensionOnly, 1.1), 1 - 1 / 1.1, 0.005);
  EXPECT_NEAR(after(CrackCoupling::Mapping::kTensionOnly, 0.9), 0.0, 1e-9);
  // Curvature stress W: |kappa| x a tenth of the diagonal per step, on top.
  CrackSimulator sim(sphere, o, ids);
  CrackCoupling c;
  c.gain = 0;
  c.curvature = 1;
  sim.update_surface(sphere, ids, {}, c);
  EXPECT_NEAR(mean_trace(sim) / 2, bounds(sphere).diagonal() / 10, 0.05 * bounds(sphere).diagonal() / 10);
  CrackCoupling bad;
  bad.gain = -1;
  EXPECT_THROW(sim.update_surface(sphere, ids, {}, bad), Error);
}

TEST(GrowthCracks, AGrowingTrunkCracksAlongItsAxisAndTheCracksSurviveTheRemeshing) {
  const Mesh trunk = make_tube({0, 0, 0}, {0, 3, 0}, 0.5f, 0.5f, 24);
  GrowthSimulator sim(trunk);
  sim.enable_cracks();
  ASSERT_TRUE(sim.cracks_enabled());
  size_t splits = 0, edges_before = 0, rebuilds = 0;
  std::vector<std::vector<Vec3>> lines = sim.crack_lines();
  for (int k = 0; k < 100; ++k) {
    const StepStats st = sim.step(false);
    ASSERT_TRUE(st.cracks);
    // Matched geometrically too: at least 90% of the crack polylines' length lies within half a mean
    // edge of the cracks after the step.
    std::vector<std::vector<Vec3>> now = sim.crack_lines();
    ASSERT_GE(crack_length_matched(lines, now, 0.5 * sim.cracks()->mean_edge_length()), 0.9) << "step " << k + 1;
    lines = std::move(now);
    // No crack edge is lost without a remeshing event that explains it, and at least 90% of the
    // crack length is carried from each step to the next.
    ASSERT_EQ(st.transfer.edges_lost, 0u) << "step " << k + 1;
    if (st.transfer.length_before > 0) {
      ASSERT_GE(st.transfer.length_carried, 0.9 * st.transfer.length_before) << "step " << k + 1;
    }
    ASSERT_GE(st.crack.crack_edges + st.transfer.edges_collapsed, edges_before) << "step " << k + 1;
    edges_before = st.crack.crack_edges;
    splits += st.crack.split_edges;
    rebuilds += st.transfer.rebuilt;
    if (k % 10 == 9) {
      // Followed in place, the crack model's triangles are the complex's interface triangles.
      std::vector<uint32_t> iids;
      const Mesh iface = sim.surface(&iids);
      const Mesh own = sim.cracks()->surface();
      auto keys = [](const Mesh& m, const std::vector<uint32_t>& ids) {
        std::vector<std::array<uint32_t, 3>> out;
        for (size_t f = 0; f < m.triangle_count(); ++f) {
          std::array<uint32_t, 3> t{ids[m.triangles[3 * f]], ids[m.triangles[3 * f + 1]], ids[m.triangles[3 * f + 2]]};
          std::sort(t.begin(), t.end());
          out.push_back(t);
        }
        std::sort(out.begin(), out.end());
        return out;
      };
      ASSERT_EQ(keys(iface, iids), keys(own, sim.cracks()->vertex_ids())) << "step " << k + 1;
    }
  }
  EXPECT_GE(rebuilds, 5u);
  EXPECT_LE(rebuilds, 8u);  // every 16th step; the others followed the event log in place
  const InvariantReport rep = sim.complex().check();
  ASSERT_TRUE(rep.ok) << rep.message;
  const CrackStats cs = sim.cracks()->stats();
  EXPECT_GT(cs.crack_edges, 100u);
  EXPECT_GT(splits, 0u);  // some crack edges split an edge of the complex
  // The crack model's surface is the complex's interface: same vertex ids, same triangles.
  std::vector<uint32_t> ids;
  const Mesh s = sim.surface(&ids);
  EXPECT_EQ(s.triangle_count(), sim.cracks()->face_count());
  std::vector<uint32_t> a = ids, b = sim.cracks()->vertex_ids();
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
  for (uint32_t id : sim.cracks()->crack_vertex_ids()) EXPECT_TRUE(sim.complex().is_locked(id));
  // Growth along the normals stretches the trunk around its axis: the cracks on its side run along it.
  EXPECT_LT(side_angle(*sim.cracks(), 0.6, 2.4), 20.0);
  // The displaced crack geometry is closed, manifold and does not intersect itself.
  std::vector<float> depth;
  const Mesh cracked = sim.cracked_surface({}, nullptr, &depth);
  const ValidationReport r = validate(cracked);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.oriented);
  EXPECT_FALSE(self_intersects(cracked));
  EXPECT_GT(*std::max_element(depth.begin(), depth.end()), 0.f);
  EXPECT_EQ(sim.crack_lines().empty(), false);
}

TEST(Cracks, PolylineMatchingMeasuresTheShareOfLengthNearTheOtherCracks) {
  const std::vector<std::vector<Vec3>> a = {{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}};
  EXPECT_NEAR(crack_length_matched(a, a, 0.1), 1.0, 1e-12);
  // Moved by less than the tolerance: matched; by more: not.
  EXPECT_NEAR(crack_length_matched(a, {{{0, 0.05, 0}, {2, 0.05, 0}}}, 0.1), 1.0, 1e-12);
  EXPECT_NEAR(crack_length_matched(a, {{{0, 0.2, 0}, {2, 0.2, 0}}}, 0.1), 0.0, 1e-12);
  // Half of it is still there: that half, plus the tolerance beyond its end (samples every 0.05).
  EXPECT_NEAR(crack_length_matched(a, {{{0, 0, 0}, {1, 0, 0}}}, 0.1), 0.55, 1e-9);
  // Nothing before: all carried; nothing after: none.
  EXPECT_EQ(crack_length_matched({}, a, 0.1), 1.0);
  EXPECT_EQ(crack_length_matched(a, {}, 0.1), 0.0);
  EXPECT_THROW(crack_length_matched(a, a, 0), Error);
  EXPECT_THROW(crack_length_matched(a, a, std::nan("")), Error);
}

// The trunk beside the sign post (the growth issue's sample) with bark: the front freezes against the
// plate while the cracks are carried through the remeshing around it.
TEST(GrowthCracks, TheTrunkBesideTheSignCracksWhileItWrapsThePlate) {
  GrowthSimulator sim(make_sample("trunk"), {make_sample("sign")});
  sim.enable_cracks();
  std::vector<std::vector<Vec3>> lines = sim.crack_lines();
  size_t lost = 0;
  double worst = 1;
  for (int k = 0; k < 100; ++k) {
    const StepStats st = sim.step(false);
    lost += st.transfer.edges_lost;
    std::vector<std::vector<Vec3>> now = sim.crack_lines();
    worst = std::min(worst, crack_length_matched(lines, now, 0.5 * sim.cracks()->mean_edge_length()));
    lines = std::move(now);
  }
  EXPECT_EQ(lost, 0u);
  EXPECT_GE(worst, 0.9);
  EXPECT_GT(sim.complex().stats().frozen_vertices, 0u);  // it reached the plate
  const CrackStats cs = sim.cracks()->stats();
  EXPECT_GT(cs.crack_edges, 20u);
  for (uint32_t id : sim.cracks()->crack_vertex_ids()) EXPECT_TRUE(sim.complex().is_locked(id));
  const InvariantReport rep = sim.complex().check();
  ASSERT_TRUE(rep.ok) << rep.message;
  const Mesh cracked = sim.cracked_surface();
  const ValidationReport r = validate(cracked);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.oriented);
  EXPECT_FALSE(self_intersects(cracked));
  // Turning cracking off unlocks the crack vertices again (they may be collapsed).
  const std::vector<uint32_t> locked = sim.cracks()->crack_vertex_ids();
  ASSERT_FALSE(locked.empty());
  sim.disable_cracks();
  EXPECT_FALSE(sim.cracks_enabled());
  for (uint32_t id : locked) EXPECT_FALSE(sim.complex().is_locked(id));
}

TEST(GrowthCracks, NoGrowthStressNoCracksAndAPatternCracksAtOnce) {
  const Mesh trunk = make_tube({0, 0, 0}, {0, 3, 0}, 0.5f, 0.5f, 24);
  GrowthSimulator still(trunk);
  CrackCoupling c;
  c.gain = 0;
  still.enable_cracks({}, c);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(still.step(false).crack.crack_edges, 0u);
  GrowthSimulator patterned(trunk);
  patterned.enable_cracks({}, c);
  StressPatternOptions p;
  p.pattern = StressPattern::kVertical;
  patterned.cracks()->apply_pattern(p);
  size_t edges = 0;
  for (int k = 0; k < 20; ++k) edges = patterned.step(false).crack.crack_edges;
  EXPECT_GT(edges, 50u);
  CrackCoupling bad;
  bad.gain = std::nan("");
  EXPECT_THROW(patterned.set_crack_coupling(bad), Error);
}

TEST(GrowthCracks, GrowWritesTheDisplacedSurfaceAndCrackLines) {
  GrowRun run;
  run.steps = 40;
  run.cracks = true;
  run.pattern.pattern = StressPattern::kMixed;
  int frames = 0;
  run.frames_every = 20;
  run.on_frame = [&](int, const Mesh& m, const std::vector<float>&) {
    ++frames;
    EXPECT_TRUE(validate(m).closed);
  };
  GrowthOptions go;
  const GrowResult r = grow(make_tube({0, 0, 0}, {0, 2, 0}, 0.5f, 0.4f, 20), {}, go, run);
  EXPECT_EQ(frames, 3);
  EXPECT_FALSE(r.crack_lines.empty());
  EXPECT_TRUE(validate(r.surface).closed);
  EXPECT_GT(r.steps.back().crack.crack_edges, 0u);
  const std::string json = step_stats_json(r.steps.back());
  EXPECT_NE(json.find("\"crack_edges\""), std::string::npos);
  EXPECT_NE(json.find("\"crack_length_carried\""), std::string::npos);
}

}  // namespace
}  // namespace formwerk::growth
