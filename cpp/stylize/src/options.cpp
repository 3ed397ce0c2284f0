#include "formwerk/stylize/options.h"

#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"

namespace formwerk::stylize {

const OptionSchema& stylize_schema() {
  static const OptionSchema schema = [] {
    const SegmentOptions so;
    const AnalysisOptions ao;
    OptionSchema s("stylize");
    s.boolean("components", so.connected_components).describe("one segment per connected component");
    s.integer("lobes", so.crown_lobes).range(0, 64).describe("a tree crown's leaves as N lobes, each wrapped into a segment (0 = off)");
    s.integer("sdfClusters", so.sdf_clusters).range(0, 16).cli_flag("--sdf").meta("K")
        .describe("automatic segmentation: each element split into parts of similar shape diameter (CGAL SDF, K levels, graph cut; 0 = off)");
    s.number("sdfSmoothing", so.sdf_smoothing).range(0, 1).meta("L").describe("the SDF graph cut's smoothing: higher, fewer parts");
    s.number("threshold", ao.threshold).range(0, 1).open_min().open_max().meta("T")
        .describe("RANSAC consensus distance, a fraction of the diagonal");
    s.integer("seed", double(ao.seed)).range(0, 9007199254740991.0).describe("of the RANSAC fits and the lobes");
    return s;
  }();
  return schema;
}

SegmentOptions segment_options(const OptionValues& v) {
  SegmentOptions o;
  o.connected_components = v.boolean("components");
  o.crown_lobes = int(v.integer("lobes"));
  o.sdf_clusters = int(v.integer("sdfClusters"));
  o.sdf_smoothing = v.number("sdfSmoothing");
  o.seed = uint64_t(v.integer("seed"));
  return o;
}

AnalysisOptions analysis_options(const OptionValues& v) {
  AnalysisOptions o;
  o.threshold = v.number("threshold");
  o.seed = uint64_t(v.integer("seed"));
  return o;
}

const OptionSchema& pattern_schema() {
  static const OptionSchema schema = [] {
    const PatternOptions d;
    OptionSchema s("stylizePattern");
    auto param = [&](OptionSpec& o) -> OptionSpec& { return o.cli_flag("--param " + o.key).meta(o.type == OptionType::integer ? "=N" : "=X"); };
    param(s.integer("count", d.count).range(0, 4096))
        .describe("primitives per family or axis (0 = proposed; splines: strands, spirals: turns, space colonization: attractors, voronoi: seeds)");
    param(s.number("spacing", d.spacing).at_least(0).in("mesh units")).describe("distance between primitives (> 0 overrides count)");
    param(s.number("thickness", d.thickness).range(0, 1).open_min().open_max())
        .describe("of the diagonal: slab thickness, tube radius, strand diameter");
    param(s.number("orientation", d.orientation).range(-1e6, 1e6).in("radians")).describe("rotation about the main axis");
    param(s.integer("seed", double(d.seed)).range(0, 9007199254740991.0)).describe("of the random patterns");
    param(s.number("band", d.band).range(0, 1).open_max()).describe("growth seeds' depth band, of the largest side");
    param(s.number("growth_step", d.growth_step).range(0, 1).open_min()).describe("space colonization: branch node length, of the diagonal");
    param(s.number("influence_radius", d.influence_radius).range(0, 10).open_min())
        .describe("space colonization: attractors farther from every node do not pull, of the diagonal");
    param(s.number("kill_distance", d.kill_distance).range(0, 10).open_min())
        .describe("space colonization: attractors this close are reached, of the diagonal");
    return s;
  }();
  return schema;
}

PatternOptions pattern_options(const OptionValues& v) {
  PatternOptions o;
  o.count = int(v.integer("count"));
  o.spacing = v.number("spacing");
  o.thickness = v.number("thickness");
  o.orientation = v.number("orientation");
  o.seed = uint64_t(v.integer("seed"));
  o.band = v.number("band");
  o.growth_step = v.number("growth_step");
  o.influence_radius = v.number("influence_radius");
  o.kill_distance = v.number("kill_distance");
  return o;
}

std::vector<SegmentStyle> styles_from_json(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_array()) throw Error("styles must be an array of {segment, pattern, ...}");
  std::vector<SegmentStyle> out;
  for (const nlohmann::json& x : j) {
    if (!x.is_object() || !x.contains("segment") || !x.contains("pattern")) throw Error("a style needs a segment and a pattern");
    if (!x["segment"].is_number_unsigned()) throw Error("a style's segment must be a whole number >= 0, got " + x["segment"].dump());
    if (!x["pattern"].is_string()) throw Error("a style's pattern must be a pattern name, got " + x["pattern"].dump());
    SegmentStyle st;
    st.segment = x["segment"].get<uint32_t>();
    st.pattern = pattern_from_name(x["pattern"].get<std::string>());
    nlohmann::json params = x;
    params.erase("segment");
    params.erase("pattern");
    params.erase("families");
    st.options = pattern_options(pattern_schema().parse(params));
    if (x.contains("families")) {
      if (!x["families"].is_array()) throw Error("a style's families must be an array of {normal, origin, spacing}");
      for (const nlohmann::json& f : x["families"]) {
        if (!f.is_object() || !f.contains("normal") || !f["normal"].is_array() || f["normal"].size() != 3)
          throw Error("an aligned plane family needs a normal [x, y, z]");
        PlaneFamily pf;
        for (size_t k = 0; k < 3; ++k) {
          if (!f["normal"][k].is_number()) throw Error("an aligned plane family's normal must hold numbers");
          pf.normal[k] = f["normal"][k].get<double>();
        }
        for (const char* key : {"origin", "spacing"})
          if (f.contains(key) && !f[key].is_number()) throw Error(std::string("an aligned plane family's ") + key + " must be a number");
        pf.origin = f.value("origin", 0.0);
        pf.spacing = f.value("spacing", 0.0);
        st.options.families.push_back(pf);
      }
    }
    out.push_back(st);
  }
  return out;
}

const OptionSchema& print_schema() {
  static const OptionSchema schema = [] {
    const PrintOptions d;
    OptionSchema s("stylizePrint");
    s.number("printSize", d.print_size).range(0, 1e6).open_min().in("mm").meta("MM").describe("the model's longest side when printed");
    s.number("resolution", d.resolution).range(0, 1e3).open_min().in("mm").cli_flag("--printer-resolution").meta("MM")
        .describe("the thinnest wall the printer makes");
    return s;
  }();
  return schema;
}

PrintOptions print_options(const OptionValues& v) {
  PrintOptions o;
  o.print_size = v.number("printSize");
  o.resolution = v.number("resolution");
  return o;
}

const OptionSchema& features_schema() {
  static const OptionSchema schema = [] {
    const RepetitionOptions d;
    OptionSchema s("stylizeFeatures");
    s.number("sharpAngle", d.sharp.angle).range(0, 180).open_min().open_max().in("degrees").meta("DEG")
        .describe("an edge is sharp when its faces' normals are further apart");
    s.integer("minCopies", d.min_copies).range(2, 1000).describe("the copies a repetition needs");
    return s;
  }();
  return schema;
}

RepetitionOptions repetition_options(const OptionValues& v) {
  RepetitionOptions o;
  o.sharp.angle = v.number("sharpAngle");
  o.min_copies = int(v.integer("minCopies"));
  return o;
}

}  // namespace formwerk::stylize
