// Growth patterns (thesis Sec. 4.5.1-4.5.2) and the printable assembly (Sec. 4.3).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/test_util.h"
#include "formwerk/core/vec.h"
#include "formwerk/core/aabb_tree.h"
#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/union_find.h"
#include "formwerk/stylize/analysis.h"
#include "formwerk/stylize/patterns.h"
#include "formwerk/stylize/printing.h"
#include "formwerk/stylize/segments.h"
#include "formwerk/stylize/stylizer.h"

using namespace formwerk;
using namespace formwerk::stylize;
using formwerk::test::all_triangles;

namespace {

using Vec = std::array<double, 3>;

// A closed vase: a surface of revolution about y (a bulb, a neck and a lip).
Mesh vase() {
  Mesh m;
  const int rings = 40, sides = 48;
  auto radius = [](double t) { return 0.35 + 0.25 * std::sin(kPi * t * 1.3) + 0.05 * t; };
  for (int i = 0; i <= rings; ++i)
    for (int k = 0; k < sides; ++k) {
      const double t = double(i) / rings, a = 2 * kPi * k / sides;
      m.positions.insert(m.positions.end(), {float(radius(t) * std::cos(a)), float(1.6 * t), float(radius(t) * std::sin(a))});
    }
  const uint32_t bottom = uint32_t(m.vertex_count()), top = bottom + 1;
  m.positions.insert(m.positions.end(), {0, 0, 0, 0, 1.6f, 0});
  for (uint32_t i = 0; i < uint32_t(rings); ++i)
    for (uint32_t k = 0; k < uint32_t(sides); ++k) {
      const uint32_t a = i * sides + k, b = i * sides + (k + 1) % sides, c = a + sides, d = b + sides;
      m.triangles.insert(m.triangles.end(), {a, c, d, a, d, b});
    }
  for (uint32_t k = 0; k < uint32_t(sides); ++k) {
    m.triangles.insert(m.triangles.end(), {bottom, k, (k + 1) % sides});
    const uint32_t o = uint32_t(rings) * sides;
    m.triangles.insert(m.triangles.end(), {top, o + (k + 1) % sides, o + k});
  }
  return m;
}

struct Case {
  Segment segment;
  SegmentAnalysis analysis;
};
Case prepare(const Mesh& m, const std::string& name) {
  Case c{make_segment(m, all_triangles(m), name), {}};
  c.analysis = analyze_segment(c.segment.solid);
  return c;
}

// The largest distance of a vertex outside the solid (0 when all are inside).
double outside(const Mesh& parts, const Mesh& solid) {
  const AabbTree tree(solid);
  double worst = 0;
  for (size_t v = 0; v < parts.vertex_count(); ++v) {
    const std::array<double, 3> p{parts.positions[3 * v], parts.positions[3 * v + 1], parts.positions[3 * v + 2]};
    if (!tree.inside(p)) worst = std::max(worst, tree.closest_point(p).distance);
  }
  return worst;
}

// Pieces connected through shared vertex indices, each closed on its own.
size_t closed_pieces(const Mesh& m) {
  UnionFind uf(m.vertex_count());
  for (size_t t = 0; t < m.triangle_count(); ++t) uf.unite(m.triangles[3 * t], m.triangles[3 * t + 1]), uf.unite(m.triangles[3 * t], m.triangles[3 * t + 2]);
  std::map<uint32_t, std::vector<uint32_t>> pieces;
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) pieces[uf.find(m.triangles[3 * t])].push_back(m.triangles[3 * t + size_t(k)]);
  for (const auto& [root, idx] : pieces) {
    Mesh piece = with_triangles(m, idx);
    piece.element_ids.clear(), piece.element_names.clear();
    EXPECT_TRUE(validate(piece).closed);
    EXPECT_GT(signed_volume(piece), 0);
  }
  return pieces.size();
}

}  // namespace

TEST(StylizeGrowthPatterns, EveryGrowthPatternStaysInsideAndIsClosedAndSeeded) {
  const Case c = prepare(vase(), "vase");
  const double diagonal = c.analysis.diagonal;
  for (PatternKind kind : {PatternKind::random_splines, PatternKind::spirals, PatternKind::space_colonization, PatternKind::voronoi}) {
    SCOPED_TRACE(pattern_name(kind));
    EXPECT_TRUE(is_growth_pattern(kind));
    const Mesh parts = apply_pattern(c.segment.solid, c.analysis, kind, {}, "vase");
    ASSERT_GT(parts.triangle_count(), 100u);
    EXPECT_EQ(parts.element_names[0], std::string("vase_") + pattern_name(kind) + "_0");
    EXPECT_GT(closed_pieces(parts), 0u);
    // The fidelity bound: within 0.5% of the diagonal of the surface.
    EXPECT_LE(outside(parts, c.segment.solid), 0.005 * diagonal);
    // Deterministic, and the seed matters for the random ones.
    const Mesh again = apply_pattern(c.segment.solid, c.analysis, kind, {}, "vase");
    EXPECT_EQ(again.positions, parts.positions);
    if (kind != PatternKind::spirals) {
      PatternOptions o;
      o.seed = 7;
      EXPECT_NE(apply_pattern(c.segment.solid, c.analysis, kind, o, "vase").positions, parts.positions);
    }
  }
  EXPECT_FALSE(is_growth_pattern(PatternKind::rings));
}

TEST(StylizeGrowthPatterns, ASpiralWindsItsTurnsCloseToTheSurface) {
  const Case c = prepare(vase(), "vase");
  PatternOptions o;
  o.count = 5;
  o.thickness = 0.02;
  const Mesh spiral = apply_pattern(c.segment.solid, c.analysis, PatternKind::spirals, o, "vase");
  ASSERT_EQ(spiral.element_names.size(), 1u);  // one strand: the vase has room all along
  // The centre line's winding about y: the mean of each ring of the tube, in sweep order.
  const size_t sides = [&] {
    for (size_t s = 3; s < 40; ++s)
      if (spiral.vertex_count() % s == 2) return s;
    return size_t(0);
  }();
  ASSERT_GT(sides, 0u);
  double winding = 0, prev = 0;
  const size_t rings = (spiral.vertex_count() - 2) / sides;
  double max_gap = 0;
  const AabbTree surface(c.segment.solid);
  for (size_t r = 0; r < rings; ++r) {
    double x = 0, y = 0, z = 0;
    for (size_t s = 0; s < sides; ++s) {
      const auto p = spiral.vertex(r * sides + s);
      x += p[0], y += p[1], z += p[2];
    }
    x /= double(sides), y /= double(sides), z /= double(sides);
    const double a = std::atan2(z, x);
    if (r > 0) winding += std::remainder(a - prev, 2 * kPi);
    prev = a;
    // Near the wall: the strand's centre within radius + 4% of the diagonal of the surface.
    if (r > rings / 10 && r < rings * 9 / 10) max_gap = std::max(max_gap, surface.closest_point({x, y, z}).distance);
  }
  EXPECT_NEAR(std::fabs(winding) / (2 * kPi), 5, 0.3);
  EXPECT_LT(max_gap, 0.01 * c.analysis.diagonal + 0.04 * c.analysis.diagonal);
}

TEST(StylizeGrowthPatterns, VoronoiStrutsAreTheRestrictedVoronoiEdgesOnASphere) {
  // On a sphere S well-spread seeds make a restricted Voronoi diagram with 2S - 4 nodes and
  // 3S - 6 edges (Euler): one joint per node and one strut per edge.
  const Case c = prepare(make_uv_sphere(1, 64, 32), "ball");
  PatternOptions o;
  o.count = 60;
  o.thickness = 0.01;
  const Mesh v = apply_pattern(c.segment.solid, c.analysis, PatternKind::voronoi, o, "ball");
  const double pieces = double(closed_pieces(v)), expected = (2 * 60 - 4) + (3 * 60 - 6);
  EXPECT_NEAR(pieces, expected, 0.12 * expected);
  EXPECT_LE(outside(v, c.segment.solid), 0.005 * c.analysis.diagonal);
}

TEST(StylizeGrowthPatterns, SpaceColonizationBranchesFillTheSegmentFromItsBase) {
  const Case c = prepare(vase(), "vase");
  const Mesh tree = apply_pattern(c.segment.solid, c.analysis, PatternKind::space_colonization, {}, "vase");
  const Bounds b = bounds(tree), s = bounds(c.segment.solid);
  for (int k = 0; k < 3; ++k) EXPECT_GT(b.extent()[size_t(k)], 0.8 * s.extent()[size_t(k)]) << k;
  EXPECT_LT(b.min[1], s.min[1] + 0.1);  // grown from the base
  EXPECT_GT(closed_pieces(tree), 20u);  // branches
  // Fewer attractors: a sparser tree.
  PatternOptions few;
  few.count = 60;
  EXPECT_LT(apply_pattern(c.segment.solid, c.analysis, PatternKind::space_colonization, few, "vase").triangle_count(), tree.triangle_count());
}

TEST(StylizeGrowthPatterns, BadParametersAndThinSegmentsAreRefused) {
  const Case c = prepare(vase(), "vase");
  PatternOptions o;
  o.band = -1;
  EXPECT_THROW(apply_pattern(c.segment.solid, c.analysis, PatternKind::voronoi, o), Error);
  o = {};
  o.count = 5000;
  EXPECT_THROW(apply_pattern(c.segment.solid, c.analysis, PatternKind::voronoi, o), Error);
  o = {};
  o.influence_radius = 0.001;  // below the step
  EXPECT_THROW(apply_pattern(c.segment.solid, c.analysis, PatternKind::space_colonization, o), Error);
  // Strands 10% of the diagonal across do not fit into a plate 2% thick.
  const Case plate = prepare(make_box({0, 0, 0}, {1, 0.02f, 1}), "plate");
  o = {};
  o.thickness = 0.1;
  for (PatternKind kind : {PatternKind::random_splines, PatternKind::spirals, PatternKind::voronoi, PatternKind::space_colonization})
    EXPECT_THROW(apply_pattern(plate.segment.solid, plate.analysis, kind, o), Error) << pattern_name(kind);
}

TEST(StylizePrinting, TheUnionOfOverlappingPartsIsOneWatertightSolid) {
  Mesh two = make_box({0, 0, 0}, {2, 1, 1});
  append(two, make_box({1, 0.5f, 0.5f}, {3, 1.5f, 1.5f}));
  const Mesh u = printable_union(two);
  const ValidationReport v = validate(u);
  EXPECT_TRUE(v.closed);
  EXPECT_TRUE(v.manifold);
  EXPECT_NEAR(signed_volume(u), 2 + 2 - 0.25, 1e-5);
  const PrintReport r = print_report(u);
  EXPECT_TRUE(r.printable);
  EXPECT_FALSE(r.self_intersecting);
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.voids, 0u);
  EXPECT_NEAR(r.scale, 100.0 / 3, 1e-6);             // the longest side, 3 units, printed at 100 mm
  EXPECT_NEAR(r.thickness_p01, 100.0 / 3, 1);  // the thinnest walls: a unit across
  // Crossed planes through a box: slabs that cross, united.
  Stylizer st(make_box({0, 0, 0}, {1, 4, 1}));
  PatternOptions o;
  o.count = 3;
  const Mesh crossed = st.printable({{0, PatternKind::crossed_planes, o}});
  const PrintReport rc = print_report(crossed);
  EXPECT_TRUE(rc.closed && rc.manifold && !rc.self_intersecting);
  EXPECT_EQ(rc.components, 1u);
  EXPECT_LT(signed_volume(crossed), 4.0);
  // Plane lattices through curved solids (a vase, a torus, turned): cut exactly for printing, they
  // stay closed, manifold and free of self-intersections after rounding to float.
  for (const auto& [solid, kind] : {std::pair{vase(), PatternKind::orthogonal_planes}, std::pair{vase(), PatternKind::crossed_planes},
                                    std::pair{make_torus(1.f, 0.35f, 64, 32), PatternKind::orthogonal_planes}}) {
    Stylizer curved(solid);
    PatternOptions turned;
    turned.orientation = 0.4;
    const Mesh lattice = curved.printable({{0, kind, turned}});
    const PrintReport rl = print_report(lattice);
    EXPECT_TRUE(rl.closed && rl.manifold && !rl.self_intersecting) << pattern_name(kind);
    EXPECT_GT(rl.volume, 0);
    EXPECT_LT(rl.volume, signed_volume(curved.segments()[0].solid));
  }
}

TEST(StylizePrinting, APieceThatCrossesItselfIsRepairedIntoOneSolid) {
  // A closed tube along a figure eight (x = sin t, y = sin t cos t): one piece whose surface passes
  // through itself where the loop crosses.
  Mesh eight;
  const int n = 160, sides = 12;
  const double r = 0.08;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n;
    const Vec c{std::sin(t), std::sin(t) * std::cos(t), 0};
    const Vec d{std::cos(t), std::cos(2 * t), 0};
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1]);
    const Vec side{-d[1] / l, d[0] / l, 0};
    for (int k = 0; k < sides; ++k) {
      const double a = 2 * kPi * k / sides;
      eight.positions.insert(eight.positions.end(), {float(c[0] + r * std::cos(a) * side[0]), float(c[1] + r * std::cos(a) * side[1]),
                                                     float(r * std::sin(a))});
    }
  }
  for (uint32_t i = 0; i < uint32_t(n); ++i)
    for (uint32_t k = 0; k < uint32_t(sides); ++k) {
      const uint32_t a = i * sides + k, b = i * sides + (k + 1) % sides, a2 = ((i + 1) % n) * sides + k,
                     b2 = ((i + 1) % n) * sides + (k + 1) % sides;
      eight.triangles.insert(eight.triangles.end(), {a, b2, b, a, a2, b2});
    }
  if (signed_volume(eight) < 0)
    for (size_t t = 0; t < eight.triangle_count(); ++t) std::swap(eight.triangles[3 * t + 1], eight.triangles[3 * t + 2]);
  ASSERT_TRUE(validate(eight).closed);
  ASSERT_TRUE(print_report(eight).self_intersecting);
  const Mesh solid = printable_union(eight);
  const PrintReport rep = print_report(solid);
  EXPECT_TRUE(rep.closed && rep.manifold && !rep.self_intersecting);
  EXPECT_EQ(rep.components, 1u);
  // The crossing is counted once: less than the tube's own (doubly counted) volume, but most of it.
  EXPECT_LT(rep.volume, signed_volume(eight));
  EXPECT_GT(rep.volume, 0.8 * signed_volume(eight));
}

TEST(StylizePrinting, ThinWallsAndOpenPartsAreReported) {
  // A plate 0.2% of its side thick: at 100 mm it is 0.2 mm, below a 0.4 mm printer.
  const Mesh plate = printable_union(make_box({0, 0, 0}, {1, 0.002f, 1}));
  const PrintReport r = print_report(plate);
  EXPECT_FALSE(r.printable);
  EXPECT_GT(r.thin_fraction, 0.9);
  PrintOptions fine;
  fine.resolution = 0.1;
  EXPECT_TRUE(print_report(plate, fine).printable);
  Mesh open = make_box({0, 0, 0}, {1, 1, 1});
  open.triangles.resize(open.triangles.size() - 3);
  EXPECT_THROW(printable_union(open), Error);
  EXPECT_THROW(printable_union(Mesh{}), Error);
  PrintOptions bad;
  bad.print_size = 0;
  EXPECT_THROW(print_report(plate, bad), Error);
}

TEST(StylizeSegments, ATreeCrownBecomesLobesOfWrappedLeaves) {
  Mesh tree = make_sample("crown");
  SegmentOptions o;
  o.crown_lobes = 5;
  const std::vector<Segment> segs = model_segments(tree, o);
  ASSERT_EQ(segs.size(), 2u + 5u);  // trunk, branches and five lobes
  EXPECT_EQ(segs[0].name, "trunk");
  size_t leaf_triangles = 0;
  const uint32_t leaves = uint32_t(std::find(tree.element_names.begin(), tree.element_names.end(), "leaves") - tree.element_names.begin());
  for (size_t t = 0; t < tree.triangle_count(); ++t) leaf_triangles += tree.element_ids[t] == leaves && triangle_area(tree, t) > 0;
  size_t in_lobes = 0;
  for (size_t i = 2; i < segs.size(); ++i) {
    EXPECT_EQ(segs[i].name, "lobe_" + std::to_string(i - 2));
    EXPECT_TRUE(segs[i].wrapped);  // leaf quads are open: each lobe is a closed wrap around them
    EXPECT_TRUE(validate(segs[i].solid).closed);
    EXPECT_GT(signed_volume(segs[i].solid), 0);
    in_lobes += segs[i].triangles.size();
    for (uint32_t t : segs[i].triangles) EXPECT_EQ(tree.element_ids[t], leaves);
  }
  EXPECT_EQ(in_lobes, leaf_triangles);  // every leaf in exactly one lobe
  // Lobes are compact: each lobe's extent well below the crown's.
  const double crown = bounds(tree).diagonal();
  for (size_t i = 2; i < segs.size(); ++i) EXPECT_LT(bounds(segs[i].solid).diagonal(), 0.8 * crown);
  // A lobe analyses and takes a growth pattern.
  const SegmentAnalysis a = analyze_segment(segs[2].solid);
  EXPECT_FALSE(apply_pattern(segs[2].solid, a, PatternKind::random_splines, {}, "lobe").triangles.empty());
  o.crown_lobes = -1;
  EXPECT_THROW(model_segments(tree, o), Error);
  o.crown_lobes = 3;
  EXPECT_THROW(model_segments(make_box({0, 0, 0}, {1, 1, 1}), o), Error);  // no leaves
}
