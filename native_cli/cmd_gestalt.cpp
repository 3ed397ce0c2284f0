// formwerk gestalt, abstract, gestalt-scene: Gestalt grouping and abstraction (thesis chapter 5).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "args.h"
#include "formwerk/core/error.h"
#include "formwerk/gestalt/evaluation.h"
#include "formwerk/gestalt/operators.h"
#include "formwerk/gestalt/options.h"

namespace formwerk::cli {
namespace {

// The camera a view-dependent grouping is seen from (--view CAMERA.json), shared by gestalt and abstract.
const OptionSchema& view_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("gestaltView");
    s.text("view", "").meta("CAMERA.json").no_default()
        .describe("view-dependent: visibility from this camera (eye/target/up/fov or view/projection, optional aspect)");
    return s;
  }();
  return schema;
}

const OptionSchema& gestalt_command_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("gestaltCommand");
    s.text("groupsJson", "").meta("G.json").no_default().describe("write elements, candidates, groups and energy there (default: stdout)");
    s.text("truth", "").meta("T.json").no_default()
        .describe("score the groups against {\"groups\": [{\"name\", \"members\"}]}: volume-weighted F1 (Eq. 5.14), groups matched one-to-one");
    return s;
  }();
  return schema;
}

const OptionSchema& abstract_command_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("abstractCommand");
    s.text("output", "").cli_flag("-o").meta("OUT").no_default().describe("the abstracted model (gallery alternatives beside it as OUT.alt2.glb ...)");
    s.text("sketch", "").meta("S.json").no_default()
        .describe("sketch-driven (Sec. 5.5): strokes over a view (width, height, camera, strokes of [x, y, t] points) pick the group and "
                  "the operator: closed or zig-zag = embrace, single strokes = summarize, both = base shape");
    s.boolean("auto", false).describe("automatic abstraction (Sec. 5.7.2) until at most --target-elements remain, regrouping after each step");
    s.text("region", "").meta("IDS").no_default().describe("--auto: only these element ids (comma-separated; e.g. a lasso's)");
    s.text("report", "").meta("R.json").no_default().describe("stroke sets, ranked target groups and gallery, or the automatic steps");
    return s;
  }();
  return schema;
}

const OptionSchema& scene_command_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("sceneCommand");
    s.text("output", "").cli_flag("-o").meta("OUT.glb").no_default().describe("the scene");
    s.text("truth", "").meta("T.json").no_default().describe("write its ground-truth groups");
    return s;
  }();
  return schema;
}

gestalt::GroupingOptions grouping_from(const Invocation& a) {
  gestalt::GroupingOptions o = gestalt::grouping_options(a.values(gestalt::grouping_schema()), OptionFace::cli);
  if (a.has("--view")) {
    const std::vector<uint8_t> bytes = read_file_bytes(a.value("--view"));
    o.visibility.cameras = {gestalt::view_camera(std::string(bytes.begin(), bytes.end()))};
    o.use_visibility = true;
  }
  return o;
}

std::vector<std::vector<uint32_t>> read_truth(const std::string& path) {
  std::vector<std::vector<uint32_t>> truth;
  const std::vector<uint8_t> bytes = read_file_bytes(path);
  try {
    const nlohmann::json t = nlohmann::json::parse(bytes.begin(), bytes.end());
    for (const auto& g : t.at("groups")) truth.push_back(g.at("members").get<std::vector<uint32_t>>());
  } catch (const nlohmann::json::exception& e) {
    throw Error("bad ground-truth file " + path + ": " + e.what());
  }
  return truth;
}

int cmd_gestalt(const Invocation& a) {
  const gestalt::GroupingOptions o = grouping_from(a);
  // Ground truth read before the work, so a bad file fails fast.
  const std::vector<std::vector<uint32_t>> truth = a.has("--truth") ? read_truth(a.value("--truth")) : std::vector<std::vector<uint32_t>>{};
  progress("reading " + a.positional[0]);
  const Mesh scene = read_model(a.positional[0]);
  progress("grouping");
  const gestalt::GroupingResult r = gestalt::group_elements(scene, o);
  nlohmann::ordered_json json = nlohmann::ordered_json::parse(gestalt::grouping_json(r, -1));
  nlohmann::ordered_json accuracy;
  if (!truth.empty()) {
    for (const auto& g : truth)
      for (uint32_t e : g)
        if (e >= r.elements.size()) throw Error("the ground truth refers to element " + std::to_string(e) + " of " + std::to_string(r.elements.size()));
    std::vector<std::vector<uint32_t>> predicted;
    for (const auto& g : r.groups) predicted.push_back(g.members);
    std::vector<double> volume;
    for (const auto& e : r.elements) volume.push_back(e.volume);
    const gestalt::GroupAccuracy acc = gestalt::group_accuracy(truth, predicted, volume);
    accuracy = {{"truth_f1", acc.truth_f1}, {"predicted_f1", acc.predicted_f1}, {"truth_f1_members", acc.truth_f1_members}};
    json["accuracy"] = accuracy;
  }
  if (!a.has("--groups-json")) {
    std::cout << json.dump(1) << "\n";
    return 0;
  }
  write_text_atomically(a.value("--groups-json"), json.dump(1));
  size_t grouped = 0;
  for (const auto& g : r.groups) grouped += g.candidate >= 0 ? g.members.size() : 0;
  nlohmann::ordered_json summary = {{"elements", r.elements.size()}, {"candidates", r.candidates.size()}, {"groups", r.groups.size()},
                                    {"grouped_elements", grouped},    {"energy", r.energy},               {"seconds", r.seconds}};
  if (!accuracy.is_null()) summary["accuracy"] = accuracy;
  std::cout << summary.dump() << "\n";
  return 0;
}

// OUT.glb -> OUT.alt2.glb (gallery alternatives).
std::string alternative_path(const std::string& out, size_t i) {
  const size_t dot = out.find_last_of('.');
  const size_t slash = out.find_last_of('/');
  const bool ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (ext ? out.substr(0, dot) : out) + ".alt" + std::to_string(i + 1) + (ext ? out.substr(dot) : "");
}

std::vector<uint32_t> element_ids(const std::string& list) {
  std::vector<uint32_t> ids;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end || !(v >= 0 && v < 4e9) || v != std::floor(v)) throw Error("--region needs element ids like 0,4,7, got '" + list + "'");
    ids.push_back(uint32_t(v));
  }
  return ids;
}

int abstract_auto(const Invocation& a, const Mesh& scene, const gestalt::GroupingOptions& go) {
  const OptionValues v = a.values(gestalt::auto_abstraction_schema());
  if (!v.given("targetElements")) a.required("--target-elements");
  gestalt::AutoAbstractionOptions ao = gestalt::auto_abstraction_options(v);
  if (a.has("--region")) ao.region = element_ids(a.value("--region"));
  const gestalt::AutoAbstractionResult r = gestalt::auto_abstract(scene, go, ao, [](int step, size_t elements) {
    progress("step " + std::to_string(step + 1) + ": " + std::to_string(elements) + " elements");
    return true;
  });
  write_mesh_file(r.mesh, a.value("-o"));
  if (a.has("--report")) write_text_atomically(a.value("--report"), gestalt::auto_abstraction_json(r));
  std::printf("{\"elements_before\": %zu, \"elements_after\": %zu, \"steps\": %zu, \"reached\": %s, \"seconds\": %.3f}\n",
              r.elements_before, r.elements_after, r.steps.size(), r.reached ? "true" : "false", r.seconds);
  return 0;
}

int abstract_sketch(const Invocation& a, const Mesh& scene, const gestalt::GroupingOptions& go, const gestalt::GroupingResult& r) {
  const gestalt::SketchOptions so = gestalt::sketch_options(a.values(gestalt::sketch_schema()));
  const std::vector<uint8_t> bytes = read_file_bytes(a.value("--sketch"));
  const gestalt::Sketch sketch = gestalt::parse_sketch(std::string(bytes.begin(), bytes.end()));
  progress("reading the sketch");
  const gestalt::SketchReading reading = gestalt::read_sketch(scene, r, sketch, so);
  std::vector<gestalt::SketchAbstraction> alts = gestalt::abstract_by_sketch(scene, r, sketch, go, so, &reading);
  size_t copies = 0;
  if (a.values(gestalt::operator_schema()).boolean("transfer")) {
    progress("transferring to similar structures");
    gestalt::TransferredAbstraction t = gestalt::transfer_sketch_abstraction(scene, r, sketch, alts[0], so);
    copies = t.matches.size();
    alts[0].mesh = std::move(t.mesh);
  }
  write_mesh_file(alts[0].mesh, a.value("-o"));
  for (size_t i = 1; i < alts.size(); ++i) write_mesh_file(alts[i].mesh, alternative_path(a.value("-o"), i));
  if (a.has("--report")) write_text_atomically(a.value("--report"), gestalt::sketch_json(reading, alts, r));
  std::printf("{\"operator\": \"%s\", \"candidate\": %u, \"type\": \"%s\", \"elements_before\": %zu, \"elements_after\": %zu, "
              "\"triangles\": %zu, \"alternatives\": %zu, \"copies\": %zu}\n",
              gestalt::sketch_operator_name(alts[0].op), alts[0].target.candidate,
              gestalt::group_type_name(r.candidates[alts[0].target.candidate].type), r.elements.size(),
              alts[0].mesh.element_names.size(), alts[0].mesh.triangle_count(), alts.size(), copies);
  return 0;
}

int abstract_group(const Invocation& a, const Mesh& scene, const gestalt::GroupingResult& r) {
  const OptionValues v = a.values(gestalt::operator_schema());
  const std::string op = v.text("operator");
  const size_t group = size_t(v.integer("group"));
  if (group >= r.groups.size())
    throw Error("--group must be one of the " + std::to_string(r.groups.size()) + " group ids (0.." + std::to_string(r.groups.size() - 1) + ")");
  const gestalt::Group& g = r.groups[group];
  const bool summarize = op == "summarize";
  if (summarize && (g.candidate < 0 || r.candidates[size_t(g.candidate)].members != g.members ||
                    (!v.boolean("transfer") && r.candidates[size_t(g.candidate)].type != gestalt::GroupType::regularity)))
    throw Error("group " + std::to_string(group) + " is not a whole regularity group; summarize needs one");
  nlohmann::ordered_json j = {{"operator", op}, {"group", group}, {"elements_before", r.elements.size()}};
  Mesh out;
  if (v.boolean("transfer")) {
    if (g.candidate < 0) throw Error("group " + std::to_string(group) + " is a single element; --transfer needs a group");
    gestalt::OperatorSettings st;
    st.op = summarize ? gestalt::AbstractionOperator::summarize : op == "base" ? gestalt::AbstractionOperator::base_shape
                                                                              : gestalt::AbstractionOperator::embrace;
    if (st.op == gestalt::AbstractionOperator::embrace) st.embrace_shape = gestalt::embrace_shape_from_name(op);
    st.summarize.count = size_t(v.integer("count"));
    st.summarize.min_feature = v.number("minFeature");
    st.base_shape.relief = v.number("relief");
    gestalt::Candidate k = r.candidates[size_t(g.candidate)];
    k.members = g.members;
    progress("transferring to similar structures");
    gestalt::TransferredAbstraction t = gestalt::abstract_with_transfer(scene, r.elements, r.graph, k, st);
    j["copies"] = t.matches.size();
    out = std::move(t.mesh);
  } else if (summarize) {
    gestalt::SummarizeOptions so;
    so.count = size_t(v.integer("count"));
    so.min_feature = v.number("minFeature");
    out = gestalt::summarize(scene, r.elements, r.candidates[size_t(g.candidate)], so);
  } else if (op == "base") {
    gestalt::BaseShapeOptions bo;
    bo.relief = v.number("relief");
    out = gestalt::substitute_base_shape(scene, r.elements, g.members, bo);
  } else {
    out = gestalt::embrace(scene, r.elements, g.members, gestalt::embrace_shape_from_name(op), "embraced", v.number("alpha"));
  }
  write_mesh_file(out, a.value("-o"));
  j["elements_after"] = out.element_names.size();
  j["triangles"] = out.triangle_count();
  if (j.contains("copies")) {  // the order the report has always had
    const auto copies = j["copies"];
    j.erase("copies");
    j["copies"] = copies;
  }
  std::cout << j.dump() << "\n";
  return 0;
}

int cmd_abstract(const Invocation& a) {
  a.required("-o");
  const OptionValues ov = a.values(gestalt::operator_schema());
  const int modes = int(ov.given("group")) + int(a.has("--sketch")) + int(a.has("--auto"));
  if (modes != 1) throw Error("formwerk abstract needs one of --sketch S.json, --auto --target-elements N or --group N");
  const gestalt::GroupingOptions go = grouping_from(a);
  progress("reading " + a.positional[0]);
  const Mesh scene = read_model(a.positional[0]);
  if (a.has("--auto")) return abstract_auto(a, scene, go);
  progress("grouping");
  const gestalt::GroupingResult r = gestalt::group_elements(scene, go);
  if (a.has("--sketch")) return abstract_sketch(a, scene, go, r);
  return abstract_group(a, scene, r);
}

int cmd_gestalt_scene(const Invocation& a) {
  const std::string out = a.required("-o");
  const gestalt::SceneOptions so = gestalt::scene_options(a.values(gestalt::scene_schema()));
  const gestalt::GestaltScene s = gestalt::gestalt_scene(a.positional[0], so);
  write_mesh_file(s.mesh, out);
  if (a.has("--truth")) {
    nlohmann::ordered_json t;
    t["scene"] = a.positional[0];
    t["groups"] = nlohmann::ordered_json::array();
    for (size_t g = 0; g < s.truth.size(); ++g) t["groups"].push_back({{"name", s.truth_names[g]}, {"members", s.truth[g]}});
    write_text_atomically(a.value("--truth"), t.dump(1));
  }
  std::printf("{\"scene\": \"%s\", \"elements\": %zu, \"truth_groups\": %zu, \"triangles\": %zu}\n", a.positional[0].c_str(),
              s.mesh.element_names.size(), s.truth.size(), s.mesh.triangle_count());
  return 0;
}

}  // namespace

std::vector<Command> gestalt_commands() {
  std::vector<Command> c;
  c.push_back({"gestalt", "IN [options]",
               "Gestalt grouping (thesis chapter 5): elements (the file's, else connected components), proximity graph, proximity, "
               "similarity and regularity candidates, conjoined by alpha-expansion with label costs.",
               {&gestalt::grouping_schema(), &view_schema(), &gestalt_command_schema()}, 1, 1, {}, cmd_gestalt});
  c.push_back({"abstract", "IN (--sketch S.json | --auto --target-elements N | --group N) -o OUT [options]",
               "Abstraction of a group (thesis Sec. 5.5): by a sketch, automatically to a target element count (levels of detail, "
               "Sec. 5.7.2; occluded rows keep fewer), or of one group gestalt reports by an operator.",
               {&abstract_command_schema(), &gestalt::operator_schema(), &gestalt::sketch_schema(), &gestalt::auto_abstraction_schema(),
                &gestalt::grouping_schema(), &view_schema()},
               1, 1, {}, cmd_abstract});
  c.push_back({"gestalt-scene", "NAME -o OUT.glb [options]",
               "A built-in scene with ground truth: " + [] {
                 std::string s;
                 for (const std::string& n : gestalt::gestalt_scene_names()) s += (s.empty() ? "" : ", ") + n;
                 return s;
               }() + ".",
               {&scene_command_schema(), &gestalt::scene_schema()}, 1, 1, {}, cmd_gestalt_scene});
  return c;
}

}  // namespace formwerk::cli
