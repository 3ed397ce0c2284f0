#include "formwerk/lod/options.h"

#include <cmath>

namespace formwerk::lod {
namespace {

// Epsilon's range and help, shared by a level's epsilon and the chain's list of them.
OptionSpec& epsilon_range(OptionSpec& o) {
  return o.range(0, 1).open_min().open_max().in("unit-cube units");
}

}  // namespace

const OptionSchema& lod_options_schema() {
  static const OptionSchema schema = [] {
    const LodOptions d;
    OptionSchema s("lod");
    epsilon_range(s.number("epsilon", d.epsilon)).meta("E").describe("a single level with this epsilon: faces within it of a billboard are valid");
    s.integer("budget", double(d.triangle_budget)).range(0, 1e9).in("triangles").meta("TRIANGLES")
        .describe("a single level within this many triangles, a quad counting 2 (0 = no budget)");
    s.number("threshold", d.quality_threshold).range(0, 1).open_min().meta("Q")
        .describe("quality threshold a sub-graph needs to become billboards (Eq. 3.4)");
    s.boolean("occlusion", d.occlusion).describe("quality by coverage alone (no metaball occlusion weighting)");
    s.number("woodError", d.wood_error).range(0, 1).meta("F")
        .describe("the kept wood is simplified within F x epsilon (0 = as it is)");
    s.number("influenceRadius", d.influence_radius).range(0, 1).open_min().open_max().in("unit-cube units").meta("R")
        .describe("metaball influence radius (at least twice the median leaf size is used)");
    s.integer("atlasTexels", double(d.atlas_texels)).range(1024, double(size_t(1) << 26)).in("texels")
        .describe("billboard texture budget per level");
    return s;
  }();
  return schema;
}

LodOptions lod_options(const OptionValues& v) {
  LodOptions o;
  o.epsilon = v.number("epsilon");
  o.triangle_budget = size_t(v.integer("budget"));
  o.quality_threshold = v.number("threshold");
  o.occlusion = v.boolean("occlusion");
  o.wood_error = v.number("woodError");
  o.influence_radius = v.number("influenceRadius");
  o.atlas_texels = size_t(v.integer("atlasTexels"));
  return o;
}

void check_lod_options(const LodOptions& o, OptionFace face) {
  const OptionSchema& s = lod_options_schema();
  s.check("epsilon", o.epsilon, face);
  s.check("budget", double(o.triangle_budget), face);
  s.check("threshold", o.quality_threshold, face);
  s.check("woodError", o.wood_error, face);
  s.check("influenceRadius", o.influence_radius, face);
  s.check("atlasTexels", double(o.atlas_texels), face);
}

const OptionSchema& lod_chain_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("lodChain");
    epsilon_range(s.numbers("levels", {0.01, 0.025, 0.035})).count(1, 8).meta("E1,E2,...")
        .describe("epsilon per level, finest first");
    return s;
  }();
  return schema;
}

double lod_screen_coverage(size_t level) { return 0.4 / std::pow(3.0, double(level)); }

std::vector<LodChainLevel> lod_chain_levels(const LodOptions& base, const std::vector<double>& epsilons) {
  std::vector<LodChainLevel> out;
  for (size_t i = 0; i < epsilons.size(); ++i) {
    LodChainLevel l{base, lod_screen_coverage(i)};
    l.options.epsilon = epsilons[i];
    out.push_back(l);
  }
  return out;
}

SilhouetteOptions quick_silhouette_options() {
  SilhouetteOptions o;
  o.resolution = 256;
  o.max_views = 40;
  o.coverage_resolution = 64;
  return o;
}

namespace {
OptionSchema silhouette_schema(const char* name, const SilhouetteOptions& d) {
  OptionSchema s(name);
  s.choice("mode", d.mode == ReferenceMode::alpha ? "alpha" : "poly", {"alpha", "poly"})
      .describe("leaves alpha-tested, or every polygon opaque");
  s.integer("resolution", d.resolution).range(8, 4096).in("pixels").describe("pixels per image side");
  s.integer("views", double(d.max_views)).range(0, 1e6)
      .describe("evaluate the first N of the Poisson-disk view directions (min. distance 0.1 rad, about 800 on the sphere; 0 = all)");
  s.boolean("hemisphere", d.upper_hemisphere).describe("views from the upper hemisphere only");
  s.integer("coverageResolution", d.coverage_resolution).range(8, 4096).in("pixels").describe("pixels per side for the coverage error");
  return s;
}
}  // namespace

const OptionSchema& lod_evaluate_schema() {
  static const OptionSchema schema = silhouette_schema("lodEvaluate", quick_silhouette_options());
  return schema;
}

const OptionSchema& lod_eval_schema() {
  static const OptionSchema schema = [] {
    SilhouetteOptions d;
    d.max_views = 100;  // of the ~800 directions: the benchmark's setting
    return silhouette_schema("lodEval", d);
  }();
  return schema;
}

SilhouetteOptions silhouette_options(const OptionValues& v) {
  SilhouetteOptions o;
  o.mode = v.text("mode") == "alpha" ? ReferenceMode::alpha : ReferenceMode::polygons;
  o.resolution = int(v.integer("resolution"));
  o.max_views = size_t(v.integer("views"));
  o.upper_hemisphere = v.boolean("hemisphere");
  o.coverage_resolution = int(v.integer("coverageResolution"));
  return o;
}

const OptionSchema& lod_baseline_schema() {
  static const OptionSchema schema = [] {
    const KMeansCloudOptions k;
    OptionSchema s("lodBaseline");
    s.choice("method", "cross2", {"cross2", "cross3-top", "kmeans"}).no_default()
        .describe("2 crossed quads; 3 crossed quads and a top card; k-means billboard cloud after Behrendt et al. (one quad per cluster)");
    s.integer("budget", double(k.triangle_budget)).range(2, 1e9).in("triangles").describe("kmeans: triangle budget");
    s.integer("seed", double(k.seed)).range(0, 9007199254740991.0).describe("kmeans: seeding");
    s.integer("atlasTexels", double(k.atlas_texels)).range(1024, double(size_t(1) << 26)).in("texels").describe("texture budget");
    return s;
  }();
  return schema;
}

}  // namespace formwerk::lod
