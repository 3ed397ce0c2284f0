// Splitting a polygonal tree into wood and leaves, and finding leaves that are copies of one shape
// (thesis Sec. 3.2.1: "leaves are represented as disconnected geometry ... leaf objects that meet a
// certain similarity criterion are considered only once").
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "formwerk/core/mesh.h"

namespace formwerk::lod {

struct TreePartsOptions {
  // Without leaf-named elements, a connected component is a leaf when its bounding-box diagonal is
  // at most this fraction of the whole tree's diagonal and it has at most leaf_max_triangles.
  double leaf_max_size = 0.08;       // fraction of the tree's bounding-box diagonal
  size_t leaf_max_triangles = 256;
  double leaf_min_planarity = 0.8;   // and when it is flat: largest eigenvalue of its area-weighted
                                     // normal tensor at least this (plane 1, tube 1/2, sphere 1/3)
  double shape_tolerance = 1e-3;     // leaves match when their pairwise-distance signatures differ by
                                     // at most this fraction of the leaf size
};

struct Leaf {
  std::vector<uint32_t> triangles;     // triangle indices into the input mesh
  std::array<double, 3> center{};      // area centroid, mesh units
  double area = 0;                     // mesh units squared
  double size = 0;                     // bounding-box diagonal, mesh units
  uint32_t prototype = 0;              // index into TreeParts::prototypes
};

struct TreeParts {
  std::vector<uint32_t> wood_triangles;  // everything that is not a leaf
  std::vector<Leaf> leaves;
  std::vector<uint32_t> prototypes;      // for each distinct leaf shape, the index of its first leaf
  bool leaves_from_names = false;        // true when the file named its leaf elements
};

// Elements whose names contain "leaf", "leaves", "needle" or "foliage" (any case) are leaves, split
// into connected components; otherwise small, flat components are. Throws formwerk::Error for an empty mesh.
TreeParts split_tree(const Mesh& tree, const TreePartsOptions& options = {});

}  // namespace formwerk::lod
