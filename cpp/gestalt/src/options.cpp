#include "formwerk/gestalt/options.h"

#include <nlohmann/json.hpp>

#include "formwerk/core/error.h"

#include "formwerk/gestalt/operators.h"
#include "formwerk/gestalt/visibility.h"

namespace formwerk::gestalt {
namespace {

// The abstraction settings the sketch, automatic and operator abstractions share.
void add_shape_options(OptionSchema& s, bool embrace) {
  const SketchOptions d;
  if (embrace)
    s.choice("embrace", embrace_shape_name(d.embrace_shape), {"box", "hull", "alpha"})
        .describe("embracing shape: a box along the group's axes, its convex hull or alpha shape");
  s.number("minFeature", d.min_feature).at_least(0).in("mesh units").meta("F")
      .describe("summarize: smallest gap between exemplars");
  s.number("relief", d.relief).range(0, 1).open_min().meta("F").describe("base shape: the depth the bas-relief keeps");
}

}  // namespace

Camera view_camera(const std::string& json) {
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, false);
  const double aspect = j.is_object() && j.contains("aspect") && j["aspect"].is_number() ? j["aspect"].get<double>() : 1.0;
  return parse_camera(json, aspect);
}

const OptionSchema& grouping_schema() {
  static const OptionSchema schema = [] {
    const GroupingOptions d;
    OptionSchema s("gestalt");
    s.integer("neighbours", d.proximity.neighbours).range(1, 64).meta("K").describe("proximity graph neighbours per element");
    s.integer("restarts", d.restarts).range(1, 20).describe("threshold variations tried");
    s.number("similarity", d.candidates.similarity_threshold).range(0, 1).open_min().meta("T")
        .describe("shape-distance threshold ts of similar elements");
    s.boolean("visibility", d.use_visibility).describe("no element visibility / group dominance weighting (Eq. 5.12)");
    s.integer("views", d.visibility.views).range(1, 2000).describe("visibility: view directions on the sphere");
    s.numbers("direction", {}).count(3, 3).meta("X,Y,Z").no_default()
        .describe("favour groups along this direction (Fig. 5.22)");
    s.object("view").api_only().describe("view-dependent visibility from this camera {eye, target, up, fov} or {view, projection}, optional aspect (Sec. 5.7.3)");
    s.boolean("triangleGroups", false).api_only().describe("also return each triangle's group index");
    return s;
  }();
  return schema;
}

GroupingOptions grouping_options(const OptionValues& v, OptionFace face) {
  GroupingOptions o;
  o.proximity.neighbours = int(v.integer("neighbours"));
  o.restarts = int(v.integer("restarts"));
  o.candidates.similarity_threshold = v.number("similarity");
  o.use_visibility = v.boolean("visibility");
  o.visibility.views = int(v.integer("views"));
  if (v.given("direction")) {
    const auto& d = v.numbers("direction");
    if (d[0] == 0 && d[1] == 0 && d[2] == 0) throw Error(grouping_schema().find("direction")->name(face) + " must not be 0,0,0");
    o.preferred_direction = {d[0], d[1], d[2]};
  }
  if (v.given("view")) {
    o.visibility.cameras = {view_camera(v.text("view"))};
    o.use_visibility = true;
  }
  return o;
}

const OptionSchema& sketch_schema() {
  static const OptionSchema schema = [] {
    const SketchOptions d;
    OptionSchema s("gestaltSketch");
    s.integer("gallery", double(d.gallery)).range(1, 64).describe("alternatives at most (the CLI writes them as OUT.alt2.glb ...)");
    s.number("intentWeight", d.intent_weight).range(0, 1).meta("W").describe("weight wc of the stroke intent (Eq. 5.13)");
    add_shape_options(s, true);
    return s;
  }();
  return schema;
}

SketchOptions sketch_options(const OptionValues& v) {
  SketchOptions o;
  o.gallery = size_t(v.integer("gallery"));
  o.intent_weight = v.number("intentWeight");
  o.embrace_shape = embrace_shape_from_name(v.text("embrace"));
  o.min_feature = v.number("minFeature");
  o.relief = v.number("relief");
  return o;
}

const OptionSchema& auto_abstraction_schema() {
  static const OptionSchema schema = [] {
    const AutoAbstractionOptions d;
    OptionSchema s("gestaltAuto");
    s.integer("targetElements", 0).range(1, 1e9).no_default().describe("abstract until at most N elements remain");
    s.number("degree", 0).range(0, 1).open_min().open_max().no_default().api_only()
        .describe("remove this fraction of the region's elements (instead of targetElements)");
    s.object("lasso").api_only().describe("a sketch outlining the elements that may be abstracted (all without one)");
    s.number("keep", d.keep).range(0, 1).open_min().open_max().meta("F")
        .describe("a visible row keeps F of its elements, a hidden one F/2");
    add_shape_options(s, true);
    return s;
  }();
  return schema;
}

AutoAbstractionOptions auto_abstraction_options(const OptionValues& v) {
  AutoAbstractionOptions o;
  if (v.given("targetElements")) o.target_elements = size_t(v.integer("targetElements"));
  o.keep = v.number("keep");
  o.embrace_shape = embrace_shape_from_name(v.text("embrace"));
  o.min_feature = v.number("minFeature");
  o.relief = v.number("relief");
  return o;
}

const OptionSchema& operator_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("gestaltOperator");
    s.integer("group", 0).range(0, 4e9).no_default().describe("the group to abstract (ids as gestalt reports them)");
    s.choice("operator", "box", {"box", "hull", "alpha", "summarize", "base"})
        .describe("embrace by a box, hull or alpha shape; summarize a regularity group by fewer exemplars; or a base plate with the elements as bas-relief");
    s.integer("count", 0).range(0, 1e6).describe("summarize: exemplars kept (0 = half; per row of a grid)");
    s.boolean("transfer", false)
        .describe("(also for --sketch) repeat the abstraction on every copy of the group (VF2 subgraph matching on the proximity graph, rigid fit check)");
    s.number("alpha", 0).at_least(0).in("mesh units").meta("R").describe("alpha shape: ball radius (0 = the one-piece optimum)");
    add_shape_options(s, false);
    return s;
  }();
  return schema;
}

const OptionSchema& scene_schema() {
  static const OptionSchema schema = [] {
    const SceneOptions d;
    OptionSchema s("gestaltScene");
    s.number("jitter", d.jitter).range(0, 0.5).meta("F").describe("move repeated elements by up to F x their pitch");
    s.number("drop", d.drop).range(0, 0.5).meta("F").describe("drop this fraction of the repeated elements");
    s.integer("seed", double(d.seed)).range(0, 9007199254740991.0).describe("of the jitter and dropping");
    return s;
  }();
  return schema;
}

SceneOptions scene_options(const OptionValues& v) {
  SceneOptions o;
  o.jitter = v.number("jitter");
  o.drop = v.number("drop");
  o.seed = uint64_t(v.integer("seed"));
  return o;
}

}  // namespace formwerk::gestalt
