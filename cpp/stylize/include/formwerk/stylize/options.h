// The stylization module's options as the faces see them (CLI flags, JS keys, the web form),
// declared once: names, defaults (from the option structs), ranges, units and help.
#pragma once

#include <string>
#include <vector>

#include "formwerk/core/options.h"
#include "formwerk/stylize/analysis.h"
#include "formwerk/stylize/patterns.h"
#include "formwerk/stylize/printing.h"
#include "formwerk/stylize/repetition.h"
#include "formwerk/stylize/segments.h"
#include "formwerk/stylize/stylizer.h"

namespace formwerk::stylize {

// "stylize": segments and their analysis (components, lobes, sdfClusters, sdfSmoothing,
// threshold, seed).
const OptionSchema& stylize_schema();
SegmentOptions segment_options(const OptionValues& values);
AnalysisOptions analysis_options(const OptionValues& values);

// "stylizePattern": a fill pattern's parameters (count, spacing, thickness, orientation, seed,
// band, growth_step, influence_radius, kill_distance); on the CLI --param key=value.
const OptionSchema& pattern_schema();
PatternOptions pattern_options(const OptionValues& values);
// A list of styles [{segment, pattern, families?, <pattern parameters>...}] (the JS API's
// `apply` and `printable`), checked against the pattern schema.
std::vector<SegmentStyle> styles_from_json(const std::string& json);

// "stylizePrint": the printability report (printSize, resolution, in mm).
const OptionSchema& print_schema();
PrintOptions print_options(const OptionValues& values);

// "stylizeFeatures": sharp edges and the repetitions strokes mark (sharpAngle, minCopies).
const OptionSchema& features_schema();
RepetitionOptions repetition_options(const OptionValues& values);

}  // namespace formwerk::stylize
