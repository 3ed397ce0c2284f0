// The growth module's option schemas, and the names and JSON the faces give crack options in.
#include "formwerk/growth/options.h"

#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"
#include "formwerk/core/vec.h"
#include "formwerk/growth/cracks.h"

namespace formwerk::growth {

const OptionSchema& growth_schema() {
  static const OptionSchema schema = [] {
    const GrowthOptions d;
    OptionSchema s("growth");
    s.number("speed", d.speed).range(-1, 1).in("tenths of the diagonal per step").meta("SG")
        .describe("displacement per step at s(t) = 1 (Table 6.1)");
    s.number("subdivision", d.subdivision).range(0.1, 2).meta("SL")
        .describe("adaptive resolution: interface edges split above 6 SL and collapsed below 1.5 SL edge lengths");
    s.number("c", d.c).range(0, 20).open_min().describe("Weibull species parameter of s(t) = c t^(c-1) exp(-t^c) (Eq. 6.2)");
    s.boolean("allometric", d.allometric).cli_flag("--constant-speed").describe("s(t) = 1 instead of the allometric Weibull speed");
    s.number("ageStart", d.age_start).range(0, 1e6).meta("T").describe("the age t at step 0");
    s.number("ageStep", d.age_step).range(0, 1).meta("T").describe("the age added per step");
    s.number("eccentricity", d.eccentricity).range(-1, 1).meta("E")
        .describe("reaction wood: speed x (1 + E n.y) (E < 0 softwood compression wood, E > 0 hardwood tension wood)");
    s.boolean("reverse", d.reverse).describe("reversed growth (negated speed plus a curvature term) to infer the inner rings of an adult trunk");
    s.number("curvature", d.curvature).range(0, 1).meta("W").describe("reversed growth: share of the mean-curvature vector added per step");
    s.number("tangentialSmoothing", d.tangential_smoothing).range(0, 1).meta("W")
        .describe("share of the tangential umbrella vector added per step (keeps triangles well shaped)");
    s.number("edgeLength", d.edge_length).at_least(0).in("mesh units").meta("L")
        .describe("the edge length the subdivision is relative to (0 = the input's mean)");
    s.number("padding", d.padding).range(0, 10).meta("F").describe("box margin, a fraction of the diagonal (0 = enough for 400 default steps)");
    return s;
  }();
  return schema;
}

GrowthOptions growth_options(const OptionValues& v) {
  GrowthOptions o;
  o.speed = v.number("speed");
  o.subdivision = v.number("subdivision");
  o.c = v.number("c");
  o.allometric = v.boolean("allometric");
  o.age_start = v.number("ageStart");
  o.age_step = v.number("ageStep");
  o.eccentricity = v.number("eccentricity");
  o.reverse = v.boolean("reverse");
  o.curvature = v.number("curvature");
  o.tangential_smoothing = v.number("tangentialSmoothing");
  o.edge_length = v.number("edgeLength");
  o.padding = v.number("padding");
  return o;
}

void check_growth_options(const GrowthOptions& o, OptionFace face) {
  const OptionSchema& s = growth_schema();
  s.check("speed", o.speed, face);
  s.check("subdivision", o.subdivision, face);
  s.check("c", o.c, face);
  s.check("ageStart", o.age_start, face);
  s.check("ageStep", o.age_step, face);
  s.check("eccentricity", o.eccentricity, face);
  s.check("curvature", o.curvature, face);
  s.check("tangentialSmoothing", o.tangential_smoothing, face);
  s.check("edgeLength", o.edge_length, face);
  s.check("padding", o.padding, face);
}

const OptionSchema& growth_run_schema() {
  static const OptionSchema schema = [] {
    const GrowRun d;
    OptionSchema s("growthRun");
    s.integer("steps", d.steps).range(1, 100000).describe("growth steps");
    s.integer("ringsEvery", d.rings_every).range(0, 100000).describe("a snapshot of the surface every N steps (0 = none)");
    s.integer("framesEvery", d.frames_every).range(0, 100000).cli_flag("--animation-every")
        .describe("an animation frame every N steps (0 = none)");
    return s;
  }();
  return schema;
}

const OptionSchema& crack_schema() {
  static const OptionSchema schema = [] {
    const CrackOptions d;
    const CrackCoupling c;
    OptionSchema s("cracks");
    s.number("threshold", d.threshold).range(0, 1e6).open_min().cli_flag("--crack-threshold").meta("T")
        .describe("material toughness: the separation stress that cracks");
    s.integer("cpi", d.cracks_per_iteration).range(1, 100000).describe("crack edges per iteration (CPI, Table 6.2)");
    s.integer("rpi", d.relaxation_steps).range(0, 100).describe("relaxation steps per iteration (RPI)");
    s.number("tipStress", d.tip_stress).range(0, 1).meta("A").describe("share of the stress added at new crack tips (alpha)");
    s.number("snapAngle", d.snap_angle).range(0, kPi).in("radians").meta("R")
        .describe("edge snap angle ESA (radians, or e.g. 0.4pi on the CLI)");
    s.choice("pattern", "none", {"none", "vertical", "horizontal", "mixed"}).cli_flag("--stress-pattern")
        .describe("initial stress pattern of the species");
    s.number("patternStress", 0).range(0, 1e6).meta("S").describe("its magnitude (0 = 1.5 x the threshold)");
    s.integer("patternSeed", 1).range(0, 9007199254740991.0).describe("of the pattern's noise");
    s.number("gain", c.gain).range(0, 1000).cli_flag("--growth-stress").meta("G")
        .describe("growth: stress per unit of normal growth x curvature");
    s.choice("mapping", "normal", {"normal", "strain", "tension"}).cli_flag("--stress-mapping")
        .describe("growth: how the motion becomes stress");
    s.number("curvature", c.curvature).range(0, 1000).cli_flag("--curvature-stress").meta("W")
        .describe("curvature tensor x W added (growth: per step; crack: once)");
    s.integer("iterations", c.iterations).range(0, 100).cli_flag("--crack-iterations").describe("growth: crack iterations per growth step");
    return s;
  }();
  return schema;
}

CrackSettings crack_settings(const OptionValues& v) {
  CrackSettings c;
  c.options.threshold = v.number("threshold");
  c.options.cracks_per_iteration = int(v.integer("cpi"));
  c.options.relaxation_steps = int(v.integer("rpi"));
  c.options.tip_stress = v.number("tipStress");
  c.options.snap_angle = v.number("snapAngle");
  c.pattern.pattern = stress_pattern_from_name(v.text("pattern"));
  c.pattern.stress = v.number("patternStress");
  c.pattern.seed = uint64_t(v.integer("patternSeed"));
  c.coupling.gain = v.number("gain");
  c.coupling.mapping = stress_mapping_from_name(v.text("mapping"));
  c.coupling.curvature = v.number("curvature");
  c.coupling.iterations = int(v.integer("iterations"));
  return c;
}

void check_crack_options(const CrackOptions& o, OptionFace face) {
  const OptionSchema& s = crack_schema();
  s.check("threshold", o.threshold, face);
  s.check("cpi", o.cracks_per_iteration, face);
  s.check("rpi", o.relaxation_steps, face);
  s.check("tipStress", o.tip_stress, face);
  s.check("snapAngle", o.snap_angle, face);
}

const OptionSchema& crack_geometry_schema() {
  static const OptionSchema schema = [] {
    const CrackGeometryOptions d;
    OptionSchema s("crackGeometry");
    s.number("width", d.width).at_least(0).in("mesh units").cli_flag("--crack-width").meta("W")
        .describe("widest opening of a crack (0 = 1.2 edge lengths)");
    s.number("depth", d.depth).range(0, 10).cli_flag("--crack-depth").meta("D").describe("depth over width of the displaced cracks");
    s.number("noise", d.noise).range(0, 1).cli_flag("--crack-noise").meta("F").describe("seeded variation of width and depth along a crack");
    s.integer("refineLevels", d.refine_levels).range(0, 3).cli_flag("--crack-refine").describe("1-to-4 refinements near the cracks");
    s.integer("seed", double(d.seed)).range(0, 9007199254740991.0).cli_flag("--crack-seed").describe("of the width and depth noise");
    s.boolean("checkIntersections", d.check_intersections).cli_flag("--no-crack-check")
        .describe("skip the self-intersection check (CGAL) that makes cracks shallower where they would cross");
    return s;
  }();
  return schema;
}

CrackGeometryOptions crack_geometry_options(const OptionValues& v) {
  CrackGeometryOptions o;
  o.width = v.number("width");
  o.depth = v.number("depth");
  o.noise = v.number("noise");
  o.refine_levels = int(v.integer("refineLevels"));
  o.seed = uint64_t(v.integer("seed"));
  o.check_intersections = v.boolean("checkIntersections");
  return o;
}

// ---- Crack options by name and from JSON ---------------------------------------------------------

StressPattern stress_pattern_from_name(const std::string& name) {
  if (name == "none") return StressPattern::kNone;
  if (name == "vertical") return StressPattern::kVertical;
  if (name == "horizontal") return StressPattern::kHorizontal;
  if (name == "mixed") return StressPattern::kMixed;
  throw Error("cracks: the stress pattern must be vertical, horizontal, mixed or none (got '" + name + "')");
}

CrackCoupling::Mapping stress_mapping_from_name(const std::string& name) {
  if (name == "normal") return CrackCoupling::Mapping::kNormalGrowth;
  if (name == "strain") return CrackCoupling::Mapping::kStrain;
  if (name == "tension") return CrackCoupling::Mapping::kTensionOnly;
  throw Error("cracks: the stress mapping must be normal, strain or tension (got '" + name + "')");
}

std::vector<StressStroke> stress_strokes_from_json(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw Error("strokes: not valid JSON");
  const nlohmann::json* list = &j;
  if (j.is_object() && j.contains("strokes")) list = &j["strokes"];
  if (!list->is_array()) throw Error("strokes: expected an array of strokes (or {\"strokes\": [...]})");
  std::vector<StressStroke> out;
  for (const auto& st : *list) {
    if (!st.is_object() || !st.contains("points") || !st["points"].is_array()) throw Error("strokes: every stroke needs a \"points\" array");
    StressStroke s;
    for (const auto& p : st["points"]) {
      if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
        throw Error("strokes: a point must be [x, y, z]");
      s.points.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
    }
    for (const char* key : {"radius", "stress"}) {
      if (!st.contains(key) || st[key].is_null()) continue;
      if (!st[key].is_number()) throw Error(std::string("strokes: \"") + key + "\" must be a number");
      (std::string(key) == "radius" ? s.radius : s.stress) = st[key].get<double>();
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::string crack_stats_json(const CrackStats& s) {
  nlohmann::ordered_json j;
  j["crack_edges"] = s.crack_edges;
  j["crack_components"] = s.crack_components;
  j["crack_length"] = s.crack_length;
  j["max_stress"] = s.max_stress;
  j["total_stress"] = s.total_stress;
  j["new_crack_edges"] = s.new_edges;
  return j.dump();
}

}  // namespace formwerk::growth
