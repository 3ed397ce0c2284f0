// The core's options as the faces see them: reading models, tetrahedralisation, the tree samples.
#pragma once

#include "formwerk/core/io.h"
#include "formwerk/core/options.h"
#include "formwerk/core/tetrahedralize.h"
#include "formwerk/core/tree_generator.h"

namespace formwerk {

// "read": how a model is read (elements: node|primitive|component).
const OptionSchema& read_schema();
// "tetrahedralize": quality (radius-edge bound, 0 = off, else >= 1), maxVolume.
const OptionSchema& tetrahedralize_schema();
TetrahedralizeOptions tetrahedralize_options(const OptionValues& values);
// "tree": the tree and conifer samples' generator (seed, leaves, depth, leafSize, height); the
// defaults are the broadleaf sample's.
const OptionSchema& tree_schema();
// `base` (a sample's options) with the values given.
TreeOptions tree_options(const OptionValues& values, TreeOptions base);

}  // namespace formwerk
