// Semantic features (thesis Sec. 4.4.2, Fig. 4.7): sharp edges, strokes and their repetitions,
// and plane patterns aligned to them.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/stylize/analysis.h"
#include "formwerk/stylize/patterns.h"
#include "formwerk/stylize/repetition.h"

using namespace formwerk;
using namespace formwerk::stylize;
using P = std::array<double, 3>;

namespace {

// A generated facade as one welded relief surface (a height field of 5 cm cells with vertical
// steps): 6 m wide, 4.5 m high, floor ledges 8 cm proud from y = f - 0.1 to f (f = 1 .. 4),
// and 4 x 6 windows recessed 10 cm, 0.55 x 0.6 m, at x = 0.35 + 0.95 c, y = r + 0.2.
Mesh relief_facade() {
  const double cell = 0.05;
  const int nx = 120, ny = 90;
  auto depth = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= nx || j >= ny) return 0.0;
    const int floor_cell = j % 20;
    if (j >= 18 && floor_cell >= 18) return 0.08;  // ledges: cells 18-19 of each metre above the first
    const int r = j / 20, in_row = j % 20, c = (i - 7) / 19, in_col = (i - 7) % 19;
    if (r < 4 && in_row >= 4 && in_row < 16 && i >= 7 && c < 6 && in_col < 11) return -0.1;
    return 0.0;
  };
  Mesh m;
  auto vertex = [&](double x, double y, double z) {
    m.positions.insert(m.positions.end(), {float(x), float(y), float(z)});
    return uint32_t(m.vertex_count() - 1);
  };
  auto quad = [&](P a, P b, P c, P d) {
    const uint32_t ia = vertex(a[0], a[1], a[2]), ib = vertex(b[0], b[1], b[2]), ic = vertex(c[0], c[1], c[2]),
                   id = vertex(d[0], d[1], d[2]);
    m.triangles.insert(m.triangles.end(), {ia, ib, ic, ia, ic, id});
  };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double x0 = i * cell, x1 = x0 + cell, y0 = j * cell, y1 = y0 + cell, z = depth(i, j);
      quad({x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z});
      if (i + 1 < nx && depth(i + 1, j) != z) quad({x1, y0, z}, {x1, y0, depth(i + 1, j)}, {x1, y1, depth(i + 1, j)}, {x1, y1, z});
      if (j + 1 < ny && depth(i, j + 1) != z) quad({x0, y1, z}, {x1, y1, z}, {x1, y1, depth(i, j + 1)}, {x0, y1, depth(i, j + 1)});
    }
  m.element_names = {"facade"};
  m.element_ids.assign(m.triangle_count(), 0);
  return m;
}

// A hand-drawn stroke: points along a to b, a little off the line.
std::vector<P> stroke(P a, P b, double wobble) {
  std::vector<P> s;
  for (int i = 0; i <= 12; ++i) {
    const double t = i / 12.0, w = wobble * std::sin(7.0 * i);
    s.push_back({a[0] + t * (b[0] - a[0]) + 0.3 * w, a[1] + t * (b[1] - a[1]) + w, a[2] + t * (b[2] - a[2])});
  }
  return s;
}

}  // namespace

TEST(SharpEdges, ChainsCollinearEdgesIntoStraightPaths) {
  const Mesh box = make_box({0, 0, 0}, {2, 1, 1});
  const SharpEdges s = sharp_edges(box);
  // A box's triangulation has 12 sharp edges (the face diagonals are flat) and 12 straight paths.
  EXPECT_EQ(s.edges.size(), 12u);
  ASSERT_EQ(s.paths.size(), 12u);
  EXPECT_NEAR(s.paths.front().length, 2.0, 1e-6);
  EXPECT_NEAR(s.paths.back().length, 1.0, 1e-6);
  // The relief facade's ledges are chains of 120 five-centimetre edges: each one path of 6 m.
  const SharpEdges f = sharp_edges(relief_facade());
  ASSERT_FALSE(f.paths.empty());
  EXPECT_NEAR(f.paths.front().length, 6.0, 1e-4);
  EXPECT_GE(f.paths.front().edges.size(), 120u);
  EXPECT_THROW(sharp_edges(box, SharpEdgeOptions{0, 10}), Error);
  EXPECT_THROW(sharp_edges(Mesh{}), Error);
}

TEST(Repetition, FindsTheFloorsAndWindowColumnsOfAFacadeFromTwoStrokes) {
  const Mesh facade = relief_facade();
  const SharpEdges sharp = sharp_edges(facade);
  // Stroke 1 along the first floor ledge's top edge, drawn left to right.
  const Repetition floors = detect_repetition(facade, sharp, stroke({0.3, 1.0, 0.08}, {5.6, 1.0, 0.08}, 0.01));
  EXPECT_NEAR(std::fabs(floors.axis[1]), 1.0, 1e-6);
  EXPECT_NEAR(std::fabs(floors.direction[0]), 1.0, 1e-6);
  EXPECT_NEAR(floors.normal[2], 1.0, 1e-6);
  EXPECT_NEAR(floors.spacing, 1.0, 1e-3);
  // The ledges at 1 .. 4 m, and the facade's lower edge (at 0) in the same rhythm; the ledges'
  // lower edges (0.9, 1.9, ...), the upper edge (4.5) and the windows (0.55 m long) are not.
  ASSERT_EQ(floors.positions.size(), 5u);
  for (size_t k = 0; k < 5; ++k) EXPECT_NEAR(std::fabs(floors.positions[k]), floors.axis[1] > 0 ? double(k) : 4.0 - double(k), 1e-3);
  EXPECT_NEAR(floors.origin * floors.axis[1], 1.0, 1e-3);
  // Stroke 2 down a window's left side (the recess's edge), drawn bottom to top.
  const Repetition columns = detect_repetition(facade, sharp, stroke({0.36, 0.25, 0}, {0.34, 0.78, 0}, 0.005));
  EXPECT_NEAR(std::fabs(columns.axis[0]), 1.0, 1e-6);
  EXPECT_NEAR(columns.spacing, 0.95, 1e-3);
  ASSERT_EQ(columns.positions.size(), 6u);
  for (size_t k = 0; k < 6; ++k) {
    const double x = std::fabs(columns.positions[k]);
    const double c = (x - 0.35) / 0.95;
    EXPECT_NEAR(c, std::round(c), 1e-3) << x;
  }
  // Determinism.
  const Repetition again = detect_repetition(facade, sharp, stroke({0.3, 1.0, 0.08}, {5.6, 1.0, 0.08}, 0.01));
  EXPECT_EQ(again.positions, floors.positions);
}

TEST(Repetition, WorksOnTheFacadeSampleElements) {
  // The sample's windows are boxes on the wall: a stroke along a window's lower front edge finds
  // the four window rows, one metre apart.
  const Mesh facade = make_sample("facade");
  const SharpEdges sharp = sharp_edges(facade);
  const Repetition rows = detect_repetition(facade, sharp, stroke({0.37, 0.45, 0.62}, {0.88, 0.45, 0.62}, 0.002));
  EXPECT_NEAR(rows.spacing, 1.0, 1e-3);
  EXPECT_EQ(rows.positions.size(), 4u);
}

TEST(Repetition, RefusesStrokesWithoutARepeatedEdge) {
  const Mesh facade = relief_facade();
  const SharpEdges sharp = sharp_edges(facade);
  // In the middle of a wall, far from any edge.
  EXPECT_THROW(detect_repetition(facade, sharp, stroke({2.0, 0.5, 0}, {2.2, 0.5, 0}, 0)), Error);
  // Close to a window's upper edge but beyond its end, on the wall between two windows.
  EXPECT_THROW(detect_repetition(facade, sharp, stroke({0.91, 0.8, 0}, {0.99, 0.8, 0}, 0)), Error);
  EXPECT_NO_THROW(detect_repetition(facade, sharp, stroke({0.81, 0.8, 0}, {0.89, 0.8, 0}, 0)));
  // Along a box's long front edge: only the other long edge of that face is like it, and two
  // copies are no rhythm unless two are enough.
  Mesh box = make_box({0, 0, 0}, {2, 1, 1});
  const SharpEdges box_edges = sharp_edges(box);
  const auto edge = stroke({0.1, 0.01, 1}, {1.9, 0.01, 1}, 0);
  EXPECT_THROW(detect_repetition(box, box_edges, edge), Error);
  RepetitionOptions pairs;
  pairs.min_copies = 2;
  const Repetition two = detect_repetition(box, box_edges, edge, pairs);
  EXPECT_NEAR(two.spacing, 1.0, 1e-6);
  EXPECT_EQ(two.positions.size(), 2u);
  EXPECT_THROW(detect_repetition(facade, sharp, {{1, 1, 0}}), Error);
  EXPECT_THROW(detect_repetition(facade, sharp, {{1, 1, 0}, {NAN, 1, 0}}), Error);
  RepetitionOptions bad;
  bad.length_tolerance = 0;
  EXPECT_THROW(detect_repetition(facade, sharp, stroke({0.3, 1.0, 0.08}, {5.6, 1.0, 0.08}, 0), bad), Error);
}

TEST(Repetition, AlignsPlanePatternsToFloorsAndColumns) {
  const Mesh facade = relief_facade();
  const SharpEdges sharp = sharp_edges(facade);
  const Repetition floors = detect_repetition(facade, sharp, stroke({0.3, 1.0, 0.08}, {5.6, 1.0, 0.08}, 0.01));
  const Repetition columns = detect_repetition(facade, sharp, stroke({0.36, 0.25, 0}, {0.34, 0.78, 0}, 0.005));
  // The wall behind the facade as a closed segment.
  Mesh wall = make_box({0, 0, -0.5f}, {6, 4.5f, 0});
  RepairOptions weld;
  weld.keep_attribute_seams = false;
  repair(wall, weld);
  const SegmentAnalysis a = analyze_segment(wall);
  PatternOptions o;
  o.thickness = 0.01;
  o.families = {{floors.axis, floors.origin, floors.spacing}, {columns.axis, columns.origin, columns.spacing}};
  const Mesh parts = apply_pattern(wall, a, PatternKind::crossed_planes, o, "wall");
  const double t = o.thickness * a.diagonal;
  int floor_slabs = 0, column_slabs = 0;
  for (uint32_t e = 0; e < parts.element_names.size(); ++e) {
    const Bounds b = bounds(extract_element(parts, e));
    const auto ext = b.extent();
    if (ext[1] < 1.5 * t) {
      ++floor_slabs;
      const double y = 0.5 * (b.min[1] + b.max[1]);
      EXPECT_NEAR(y, std::round(y), 0.5 * t) << "a floor slab off the floors: " << y;
    } else if (ext[0] < 1.5 * t) {
      ++column_slabs;
      const double c = (0.5 * (b.min[0] + b.max[0]) - 0.35) / 0.95;
      EXPECT_NEAR(c, std::round(c), 0.5 * t / 0.95) << "a column slab off the columns";
    }
  }
  // Floors at 0 (cut in half by the wall's bottom), 1, 2, 3 and 4; columns at 0.35 + 0.95 k
  // over the wall's width (k = 0..5) and the rhythm's continuation at 6.05 is outside.
  EXPECT_EQ(floor_slabs, 5);
  EXPECT_EQ(column_slabs, 6);
  // Parallel planes take the first family only; a parallel pair is refused.
  PatternOptions par = o;
  par.families = {{floors.axis, floors.origin, floors.spacing}, {floors.axis, 0, 1}};
  EXPECT_THROW(apply_pattern(wall, a, PatternKind::crossed_planes, par, "wall"), Error);
  par.families.resize(1);
  const Mesh slabs = apply_pattern(wall, a, PatternKind::parallel_planes, par, "wall");
  EXPECT_EQ(slabs.element_names.size(), 5u);
}
