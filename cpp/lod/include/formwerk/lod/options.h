// The LoD module's options as the faces see them (CLI flags, JS keys, the web form), declared
// once: names, defaults (from the option structs), ranges, units and help.
#pragma once

#include <string>
#include <vector>

#include "formwerk/core/options.h"
#include "formwerk/lod/baselines.h"
#include "formwerk/lod/billboard_cloud.h"
#include "formwerk/lod/evaluation.h"

namespace formwerk::lod {

// "lod": one level of a billboard cloud (epsilon, budget, threshold, occlusion, woodError,
// influenceRadius, atlasTexels).
const OptionSchema& lod_options_schema();
LodOptions lod_options(const OptionValues& values);
// Throws formwerk::Error naming the option when a field is outside the schema's range.
void check_lod_options(const LodOptions& options, OptionFace face = OptionFace::api);

// "lodChain": the levels of a chain, `levels` epsilons finest first (default 0.01, 0.025, 0.035,
// the thesis's LoD 1-3).
const OptionSchema& lod_chain_schema();
struct LodChainLevel {
  LodOptions options;      // the base options with this level's epsilon
  double screen_coverage;  // MSFT_screencoverage hint: show this level while the tree covers more
};
// The levels of a chain over `base`, each with its screen-coverage hint.
std::vector<LodChainLevel> lod_chain_levels(const LodOptions& base, const std::vector<double>& epsilons);
// The screen-coverage hint of level i (0 = finest): the finest level while the tree covers more
// than 40% of the screen, each coarser one down to a third of the previous share.
double lod_screen_coverage(size_t level);

// "lodEvaluate": silhouette evaluation (mode, resolution, views, hemisphere, coverageResolution)
// with the quick defaults of `lod --evaluate` and the JS evaluateLod (256 pixels, 40 views,
// 64-pixel coverage); "lodEval": the same with the full defaults of `lod-eval` (SilhouetteOptions{}).
const OptionSchema& lod_evaluate_schema();
const OptionSchema& lod_eval_schema();
SilhouetteOptions quick_silhouette_options();
SilhouetteOptions silhouette_options(const OptionValues& values);

// "lodBaseline": method (cross2|cross3-top|kmeans), budget, seed, atlasTexels.
const OptionSchema& lod_baseline_schema();

}  // namespace formwerk::lod
