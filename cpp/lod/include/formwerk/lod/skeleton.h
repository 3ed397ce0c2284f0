// The skeleton graph of a tree (thesis Sec. 3.2.1): points with connectivity for the wood, leaves
// attached to their nearest node, and the Gravelius order of every branch, so that the main stem
// and side branches can be told apart.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "formwerk/core/mesh.h"
#include "formwerk/lod/tree_parts.h"

namespace formwerk::lod {

struct SkeletonOptions {
  size_t mcf_min_triangles = 400;  // closed, manifold wood pieces with at least this many triangles
                                   // are contracted by CGAL's mean-curvature-flow skeletonization
                                   // (Tagliasacchi et al. 2012); smaller or open pieces (twig
                                   // tubes) are sliced along their principal axis instead
  int max_slices = 12;             // slices per sliced piece, at most
};

struct SkeletonNode {
  std::array<double, 3> position{0, 0, 0};
  double radius = 0;             // mean distance of the wood vertices of this node, mesh units
  int parent = -1;               // -1 for the root
  std::vector<uint32_t> children;
  int order = 1;                 // Gravelius order: 1 = main stem, +1 for each side branching
};

struct TreeSkeleton {
  std::vector<SkeletonNode> nodes;               // nodes[0] is the root, the lowest wood point
  std::vector<std::vector<uint32_t>> leaves;     // per node: indices into TreeParts::leaves
  std::vector<std::vector<uint32_t>> wood;       // per node: wood triangle indices of the mesh
  int max_order = 1;
  size_t pieces_contracted = 0;                  // wood pieces skeletonised by mean-curvature flow
  size_t pieces_sliced = 0;                      // wood pieces sliced along their principal axis
};

// Throws formwerk::Error when the tree has neither wood nor leaves.
TreeSkeleton build_skeleton(const Mesh& tree, const TreeParts& parts, const SkeletonOptions& options = {});

}  // namespace formwerk::lod
