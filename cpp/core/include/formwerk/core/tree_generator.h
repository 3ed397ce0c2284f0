// Procedural botanical trees: the built-in tree samples and the test fixture of the level-of-detail
// module. Wood is made of closed, capped tubes along curved branch polylines (pipe-model radii,
// phyllotaxis, tropism); leaves are separate alpha-textured quads, as in most real tree assets.
#pragma once
#include <cstdint>

#include "formwerk/core/mesh.h"

namespace formwerk {

enum class TreeSpecies {
  broadleaf,  // deciduous crown: trunk splitting into ascending main branches, broad leaves
  conifer,    // excurrent leader with whorls of drooping branches in a cone, needle sprays
};

struct TreeOptions {
  TreeSpecies species = TreeSpecies::broadleaf;
  uint64_t seed = 1;            // same seed and options, same tree
  int branching_depth = 3;      // branch levels below the trunk, 1..5
  int leaf_count = 4000;        // leaf quads (2 triangles each), 0..500000, distributed exactly
  float leaf_size = 0.05f;      // leaf length as a fraction of the tree height, (0, 0.5]
  float height = 10.0f;         // tree height, mesh units (metres for a landscape), > 0
  int radial_segments = 10;     // trunk tube segments; each branch level uses fewer (at least 3)
};

// Elements: "trunk", "branches" (every level below the trunk) and "leaves" (every leaf quad is a
// separate connected component). Materials: 0 "bark", 1 "leaf" (alpha-masked, double-sided,
// texture 0). Throws formwerk::Error for options outside the documented ranges.
Mesh generate_tree(const TreeOptions& options = {});

// The options of the built-in "tree" and "conifer" samples.
TreeOptions tree_sample_options(TreeSpecies species);

}  // namespace formwerk
