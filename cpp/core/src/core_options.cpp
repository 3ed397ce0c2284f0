#include "formwerk/core/core_options.h"

namespace formwerk {

const OptionSchema& read_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("read");
    s.choice("elements", element_mode_name(ReadOptions{}.elements), {"node", "primitive", "component"})
        .describe("what an element is: a glTF node that carries a mesh (all its primitives), an OBJ object (else its groups) | "
                  "one per glTF primitive, or per OBJ object or group and material | connected components (PLY, STL, OFF: always)");
    return s;
  }();
  return schema;
}

const OptionSchema& tetrahedralize_schema() {
  static const OptionSchema schema = [] {
    const TetrahedralizeOptions d;
    OptionSchema s("tetrahedralize");
    s.number("quality", d.quality).range(0, 100).meta("Q").describe("radius-edge ratio bound (0 = off, else at least 1.0)");
    s.number("maxVolume", d.max_volume).at_least(0).in("mesh units^3").meta("V").describe("largest tet volume (0 = unbounded)");
    return s;
  }();
  return schema;
}

TetrahedralizeOptions tetrahedralize_options(const OptionValues& v) {
  TetrahedralizeOptions o;
  o.quality = v.number("quality");
  o.max_volume = v.number("maxVolume");
  return o;
}

const OptionSchema& tree_schema() {
  static const OptionSchema schema = [] {
    const TreeOptions d = tree_sample_options(TreeSpecies::broadleaf);
    OptionSchema s("tree");
    s.integer("seed", double(d.seed)).range(0, 9007199254740991.0).describe("tree and conifer: the generator's seed");
    s.integer("leaves", d.leaf_count).range(0, 500000).describe("leaf quads");
    s.integer("depth", d.branching_depth).range(1, 5).describe("branch levels below the trunk");
    s.number("leafSize", d.leaf_size).range(0, 0.5).open_min().meta("F").describe("leaf length over the tree height");
    s.number("height", d.height).range(0, 1e6).open_min().in("mesh units").meta("H").describe("tree height");
    return s;
  }();
  return schema;
}

TreeOptions tree_options(const OptionValues& v, TreeOptions o) {
  if (v.given("seed")) o.seed = uint64_t(v.integer("seed"));
  if (v.given("leaves")) o.leaf_count = int(v.integer("leaves"));
  if (v.given("depth")) o.branching_depth = int(v.integer("depth"));
  if (v.given("leafSize")) o.leaf_size = float(v.number("leafSize"));
  if (v.given("height")) o.height = float(v.number("height"));
  return o;
}

}  // namespace formwerk
