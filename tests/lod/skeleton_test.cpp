#include <cmath>

#include "core/test_util.h"
#include "formwerk/core/error.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/tree_generator.h"
#include "formwerk/lod/skeleton.h"

using namespace formwerk;
using namespace formwerk::lod;
using namespace formwerk::test;

namespace {
// Distance from p to the segment a-b.
double to_segment(const std::array<double, 3>& p, const std::array<double, 3>& a, const std::array<double, 3>& b) {
  double ab[3], ap[3], l2 = 0, t = 0;
  for (int k = 0; k < 3; ++k) {
    ab[k] = b[k] - a[k];
    ap[k] = p[k] - a[k];
    l2 += ab[k] * ab[k];
    t += ab[k] * ap[k];
  }
  t = std::max(0.0, std::min(1.0, t / l2));
  double d2 = 0;
  for (int k = 0; k < 3; ++k) d2 += std::pow(ap[k] - t * ab[k], 2);
  return std::sqrt(d2);
}
// An open tube of radius r along z from 0 to length, with a ring every 0.25 units.
Mesh ringed_tube(float r, float length, int segments) {
  Mesh m;
  const int rings = int(length / 0.25f) + 1;
  for (int i = 0; i < rings; ++i)
    for (int k = 0; k < segments; ++k) {
      float a = 6.2831853f * k / segments;
      m.positions.insert(m.positions.end(), {1 + r * std::cos(a), r * std::sin(a), length * i / (rings - 1)});
    }
  for (int i = 0; i + 1 < rings; ++i)
    for (int k = 0; k < segments; ++k) {
      uint32_t a = i * segments + k, b = i * segments + (k + 1) % segments;
      m.triangles.insert(m.triangles.end(), {a, b, b + uint32_t(segments), a, b + uint32_t(segments), a + uint32_t(segments)});
    }
  return m;
}

void expect_tree(const TreeSkeleton& sk) {
  ASSERT_FALSE(sk.nodes.empty());
  EXPECT_EQ(sk.nodes[0].parent, -1);
  for (size_t i = 1; i < sk.nodes.size(); ++i) {
    ASSERT_GE(sk.nodes[i].parent, 0);
    EXPECT_LT(size_t(sk.nodes[i].parent), i);  // parents come first: no cycles
  }
}
}  // namespace

TEST(LodSkeleton, ClosedElongatedPieceContractsOntoItsAxis) {
  // An ellipsoid 8 units long along y: mean-curvature flow contracts it to a curve on the y axis.
  Mesh e = make_uv_sphere(0.5f, 32, 24);
  for (size_t v = 0; v < e.vertex_count(); ++v) e.positions[3 * v + 1] *= 8;
  TreeParts parts;
  for (uint32_t i = 0; i < e.triangle_count(); ++i) parts.wood_triangles.push_back(i);
  SkeletonOptions o;
  o.mcf_min_triangles = 1;
  TreeSkeleton sk = build_skeleton(e, parts, o);
  expect_tree(sk);
  EXPECT_EQ(sk.pieces_contracted, 1u);
  EXPECT_GE(sk.nodes.size(), 3u);
  for (const SkeletonNode& n : sk.nodes) EXPECT_LT(to_segment(n.position, {0, -4, 0}, {0, 4, 0}), 0.1);
  EXPECT_LT(sk.nodes[0].position[1], -2.0);  // the root is the lowest node
}

TEST(LodSkeleton, OpenTubeIsSlicedAlongItsAxis) {
  Mesh open = ringed_tube(0.2f, 5, 8);
  TreeParts parts;
  for (uint32_t i = 0; i < open.triangle_count(); ++i) parts.wood_triangles.push_back(i);
  TreeSkeleton sk = build_skeleton(open, parts);
  expect_tree(sk);
  EXPECT_EQ(sk.pieces_sliced, 1u);
  EXPECT_GE(sk.nodes.size(), 5u);
  for (const SkeletonNode& n : sk.nodes) {
    EXPECT_LT(to_segment(n.position, {1, 0, 0}, {1, 0, 5}), 0.05);
    EXPECT_NEAR(n.radius, 0.2, 0.02);
  }
}

TEST(LodSkeleton, GeneratedTreeFormsOneGraphWithGraveliusOrders) {
  TreeOptions o;
  o.leaf_count = 600;
  Mesh tree = generate_tree(o);
  TreeParts parts = split_tree(tree);
  TreeSkeleton sk = build_skeleton(tree, parts);
  expect_tree(sk);
  EXPECT_GE(sk.max_order, 3);  // trunk, branches, side branches at least
  EXPECT_EQ(sk.nodes[0].order, 1);
  EXPECT_LT(sk.nodes[0].position[1], 0.1 * o.height);
  // Every wood triangle and every leaf is attached to exactly one node.
  size_t wood = 0, leaves = 0;
  for (const auto& w : sk.wood) wood += w.size();
  for (const auto& l : sk.leaves) leaves += l.size();
  EXPECT_EQ(wood, parts.wood_triangles.size());
  EXPECT_EQ(leaves, parts.leaves.size());
  // Leaves hang on nodes near them (a leaf is at most about its size plus a branch radius away).
  for (size_t n = 0; n < sk.nodes.size(); ++n)
    for (uint32_t l : sk.leaves[n]) {
      const auto& c = parts.leaves[l].center;
      double d = std::sqrt(std::pow(c[0] - sk.nodes[n].position[0], 2) + std::pow(c[1] - sk.nodes[n].position[1], 2) +
                           std::pow(c[2] - sk.nodes[n].position[2], 2));
      EXPECT_LT(d, 0.2 * o.height);
    }
  // The main stem (order 1) reaches high into the crown.
  double top = 0;
  for (const SkeletonNode& n : sk.nodes)
    if (n.order == 1) top = std::max(top, n.position[1]);
  EXPECT_GT(top, 0.5 * o.height);
}

TEST(LodSkeleton, LeavesOnlyAndNothing) {
  TreeOptions o;
  o.leaf_count = 50;
  Mesh tree = generate_tree(o);
  TreeParts parts = split_tree(tree);
  parts.wood_triangles.clear();
  TreeSkeleton sk = build_skeleton(tree, parts);
  ASSERT_EQ(sk.nodes.size(), 1u);
  EXPECT_EQ(sk.leaves[0].size(), 50u);
  TreeParts none;
  EXPECT_THROW(build_skeleton(tree, none), Error);
}
