// Fixtures shared by the lod tests.
#pragma once
#include "formwerk/core/tree_generator.h"

namespace formwerk::test {

// A small generated broadleaf (a few thousand triangles) with the given number of leaf quads.
inline Mesh small_tree(int leaves = 1500) {
  TreeOptions o;
  o.leaf_count = leaves;
  return generate_tree(o);
}

}  // namespace formwerk::test
