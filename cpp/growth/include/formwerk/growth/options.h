// The growth module's options as the faces see them (CLI flags, JS keys, the web form), declared
// once: names, defaults (from the option structs), ranges, units and help.
#pragma once

#include "formwerk/core/options.h"
#include "formwerk/growth/cracks.h"
#include "formwerk/growth/growth.h"

namespace formwerk::growth {

// "growth": the growth simulator (speed, subdivision, c, allometric, ageStart, ageStep,
// eccentricity, reverse, curvature, tangentialSmoothing, edgeLength, padding).
const OptionSchema& growth_schema();
GrowthOptions growth_options(const OptionValues& values);
// Throws formwerk::Error naming the option when a field is outside the schema's range.
void check_growth_options(const GrowthOptions& options, OptionFace face = OptionFace::api);

// "growthRun": steps (of a run, and of one GrowthSession.step call), ringsEvery, framesEvery.
const OptionSchema& growth_run_schema();

// "cracks": the crack model and its coupling to growth (threshold, cpi, rpi, tipStress,
// snapAngle, pattern, patternStress, patternSeed, gain, mapping, curvature, iterations).
const OptionSchema& crack_schema();
struct CrackSettings {
  CrackOptions options;
  CrackCoupling coupling;
  StressPatternOptions pattern;
};
CrackSettings crack_settings(const OptionValues& values);
void check_crack_options(const CrackOptions& options, OptionFace face = OptionFace::api);

// "crackGeometry": the displaced cracks (width, depth, noise, refineLevels, seed, checkIntersections).
const OptionSchema& crack_geometry_schema();
CrackGeometryOptions crack_geometry_options(const OptionValues& values);

}  // namespace formwerk::growth
