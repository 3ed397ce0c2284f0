// formwerk stylize-analyze, stylize, stylize-features: stylization with fill patterns (thesis chapter 4).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "args.h"
#include "formwerk/core/error.h"
#include "formwerk/stylize/evaluation.h"
#include "formwerk/stylize/options.h"

namespace formwerk::cli {
namespace {

const OptionSchema& analyze_command_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("analyzeCommand");
    s.boolean("json", false).describe("(the output is always JSON; kept for scripts that pass it)");
    s.text("merge", "").meta("A,B,...").no_default()
        .describe("(repeatable) these segments as one (a user's selection), before the --segment ids, which count the merged segments");
    return s;
  }();
  return schema;
}

const OptionSchema& stylize_command_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("stylizeCommand");
    s.text("output", "").cli_flag("-o").meta("OUT.glb").no_default().describe("the styled model");
    s.text("segment", "").meta("ID").no_default()
        .describe("(repeatable) a segment to style; the --pattern, --param and --align after it belong to it");
    s.text("pattern", "").meta("NAME").no_default()
        .describe("clipped to the volume: parallel_planes, crossed_planes, orthogonal_planes, tubes, rings, spheres; grown inside it: "
                  "spirals, random_splines, space_colonization, voronoi");
    s.text("align", "").meta("\"x,y,z;x,y,z;...\"").no_default()
        .describe("(per --segment, repeatable) a stroke along a sharp edge: the plane pattern's next family follows the repetition it marks");
    s.boolean("auto", false).describe("each other segment gets its first suggestion");
    s.text("stl", "").meta("OUT.stl").no_default()
        .describe("also the assembly for 3D printing: all parts and unstyled segments as one watertight, manifold union, with a printability report");
    s.boolean("evaluate", false)
        .describe("per styled segment: the pattern's time, silhouette F1 against the segment (24 views, 256^2), the largest distance outside it");
    return s;
  }();
  return schema;
}

const OptionSchema& features_command_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("featuresCommand");
    s.text("stroke", "").meta("\"x,y,z;x,y,z;...\"").no_default().describe("(repeatable) a stroke on the surface, mesh units, in drawing order");
    return s;
  }();
  return schema;
}

// A stroke on the surface: "x,y,z;x,y,z;..." (mesh units, in drawing order).
std::vector<std::array<double, 3>> parse_stroke(const std::string& text) {
  std::vector<std::array<double, 3>> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(';', start), text.size());
    const std::string point = text.substr(start, end - start);
    std::array<double, 3> p{};
    const char* c = point.c_str();
    for (int k = 0; k < 3; ++k) {
      char* next = nullptr;
      p[size_t(k)] = std::strtod(c, &next);
      if (next == c || !std::isfinite(p[size_t(k)]) || (k < 2 && *next != ',') || (k == 2 && *next != '\0'))
        throw Error("a stroke is points 'x,y,z;x,y,z;...', got '" + point + "'");
      c = next + (k < 2);
    }
    out.push_back(p);
    start = end + 1;
  }
  if (out.size() < 2) throw Error("a stroke needs at least two points 'x,y,z;x,y,z'");
  return out;
}

// --merge A,B,...: segments (ids as stylize-analyze lists them) merged into one, in order.
void apply_merges(stylize::Stylizer& st, const std::vector<std::string>& merges) {
  for (const std::string& list : merges) {
    std::vector<uint32_t> ids;
    std::stringstream in(list);
    std::string item;
    while (std::getline(in, item, ',')) {
      char* end = nullptr;
      const long id = std::strtol(item.c_str(), &end, 10);
      if (item.empty() || *end != '\0' || id < 0) throw Error("--merge needs segment ids 'A,B,...', got '" + list + "'");
      ids.push_back(uint32_t(id));
    }
    st.merge(ids);
  }
}

int cmd_stylize_analyze(const Invocation& a) {
  const OptionValues v = a.values(stylize::stylize_schema());
  const Mesh model = read_model(a.positional[0]);
  progress("segments");
  stylize::Stylizer st(model, stylize::segment_options(v), stylize::analysis_options(v));
  apply_merges(st, a.all("--merge"));
  std::vector<size_t> all;
  for (size_t i = 0; i < st.segments().size(); ++i) all.push_back(i);
  progress("analysing " + std::to_string(all.size()) + " segments");
  std::printf("%s\n", stylize::segments_json(st, all, 1).c_str());
  return 0;
}

int cmd_stylize_features(const Invocation& a) {
  const stylize::RepetitionOptions ro = stylize::repetition_options(a.values(stylize::features_schema()));
  std::vector<std::vector<std::array<double, 3>>> strokes;
  for (const std::string& s : a.all("--stroke")) strokes.push_back(parse_stroke(s));
  const Mesh model = read_model(a.positional[0]);
  progress("sharp edges");
  const stylize::SharpEdges sharp = stylize::sharp_edges(model, ro.sharp);
  nlohmann::ordered_json j = {{"sharp_edges", sharp.edges.size()}, {"paths", sharp.paths.size()}};
  j["repetitions"] = nlohmann::ordered_json::array();
  for (const auto& st : strokes)
    j["repetitions"].push_back(nlohmann::ordered_json::parse(stylize::repetition_json(stylize::detect_repetition(model, sharp, st, ro), sharp)));
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

// One --segment and what follows it (up to the next --segment).
struct Request {
  uint32_t segment = 0;
  std::string pattern;
  stylize::PatternOptions options;
  std::vector<std::vector<std::array<double, 3>>> align;  // strokes whose repetitions the plane families follow
};

std::vector<Request> segment_requests(const Invocation& a) {
  std::vector<Request> requests;
  std::vector<Invocation> parts;  // each segment's own flags, parsed with the pattern schema
  for (const auto& [flag, value] : a.sequence) {
    if (flag == "--segment") {
      char* end = nullptr;
      const long id = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || id < 0) throw Error("--segment needs a segment id (stylize-analyze lists them), got '" + value + "'");
      requests.push_back({uint32_t(id), "", {}, {}});
      parts.emplace_back();
      continue;
    }
    if (flag != "--pattern" && flag != "--param" && flag != "--align") continue;
    if (requests.empty()) throw Error(flag + " belongs to a --segment ID before it");
    if (flag == "--pattern") requests.back().pattern = value;
    else if (flag == "--align") requests.back().align.push_back(parse_stroke(value));
    else parts.back().sequence.push_back({flag, value});
  }
  for (size_t i = 0; i < requests.size(); ++i) {
    Request& r = requests[i];
    if (r.pattern.empty()) throw Error("--segment " + std::to_string(r.segment) + " needs a --pattern NAME");
    const stylize::PatternKind kind = stylize::pattern_from_name(r.pattern);
    if (!r.align.empty() && kind != stylize::PatternKind::parallel_planes && kind != stylize::PatternKind::crossed_planes &&
        kind != stylize::PatternKind::orthogonal_planes)
      throw Error("--align lays plane patterns on a repetition: use parallel_planes, crossed_planes or orthogonal_planes, not " + r.pattern);
    r.options = stylize::pattern_options(parts[i].values(stylize::pattern_schema()));
  }
  return requests;
}

// Per segment of the model: its pattern, suggestions, parts and (with --evaluate) fidelity.
nlohmann::ordered_json segment_report(stylize::Stylizer& st, const std::vector<stylize::SegmentStyle>& styles, const Mesh& result,
                                      bool automatic, bool evaluate) {
  nlohmann::ordered_json report = nlohmann::ordered_json::array();
  for (const stylize::Segment& seg : st.segments()) {
    nlohmann::ordered_json e = {{"id", seg.id}, {"name", seg.name}, {"pattern", nullptr}};
    const stylize::SegmentStyle* style = nullptr;
    for (const stylize::SegmentStyle& x : styles)
      if (x.segment == seg.id) style = &x;
    if (style) e["pattern"] = stylize::pattern_name(style->pattern);
    if (automatic) {
      e["suggestions"] = nlohmann::ordered_json::array();
      for (stylize::PatternKind k : st.analysis(seg.id).suggestions) e["suggestions"].push_back(stylize::pattern_name(k));
    }
    if (style) {
      size_t parts = 0;
      const std::string prefix = seg.name + "_" + e["pattern"].get<std::string>() + "_";
      for (const std::string& n : result.element_names) parts += n.rfind(prefix, 0) == 0;
      e["parts"] = parts;
    }
    if (evaluate && style) {
      // The pattern alone, timed, and its fidelity: silhouette F1 against the segment, and how far
      // any vertex lies outside it.
      progress("evaluating " + seg.name);
      const auto t0 = std::chrono::steady_clock::now();
      const Mesh parts = stylize::apply_pattern(seg.solid, st.analysis(seg.id), style->pattern, style->options, seg.name);
      e["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const stylize::StylizationFidelity f = stylize::stylization_fidelity(seg.solid, parts);
      e["segment_triangles"] = seg.solid.triangle_count();
      e["silhouette_f1"] = f.silhouette_f1;
      e["silhouette_f1_min"] = f.silhouette_f1_min;
      e["outside"] = f.outside;
    }
    report.push_back(e);
  }
  return report;
}

int cmd_stylize(const Invocation& a) {
  const std::string out = a.required("-o");
  const OptionValues cv = a.values(stylize_command_schema());
  const bool automatic = cv.boolean("auto");
  std::vector<Request> requests = segment_requests(a);
  if (requests.empty() && !automatic) throw Error("formwerk stylize needs --segment ID --pattern NAME, or --auto (see formwerk stylize --help)");
  const OptionValues sv = a.values(stylize::stylize_schema());
  const stylize::PrintOptions print = stylize::print_options(a.values(stylize::print_schema()));
  const Mesh model = read_model(a.positional[0]);
  // Plane families aligned to the repetitions the strokes mark (Sec. 4.4.2).
  std::unique_ptr<stylize::SharpEdges> sharp;
  for (Request& r : requests)
    for (const auto& stroke : r.align) {
      if (!sharp) {
        progress("sharp edges");
        sharp = std::make_unique<stylize::SharpEdges>(stylize::sharp_edges(model));
      }
      const stylize::Repetition rep = stylize::detect_repetition(model, *sharp, stroke);
      r.options.families.push_back({rep.axis, rep.origin, rep.spacing});
    }
  progress("segments");
  stylize::Stylizer st(model, stylize::segment_options(sv), stylize::analysis_options(sv));
  apply_merges(st, a.all("--merge"));
  std::vector<stylize::SegmentStyle> styles;
  std::vector<uint8_t> styled(st.segments().size(), 0);
  for (const Request& r : requests) {
    if (r.segment >= st.segments().size())
      throw Error("there is no segment " + std::to_string(r.segment) + " (the model has " + std::to_string(st.segments().size()) + ")");
    styles.push_back({r.segment, stylize::pattern_from_name(r.pattern), r.options});
    styled[r.segment] = 1;
  }
  if (automatic) {
    progress("analysing " + std::to_string(st.segments().size()) + " segments");
    for (const stylize::SegmentStyle& s : st.automatic_styles())
      if (!styled[s.segment]) styles.push_back(s);
  }
  progress("stylizing " + std::to_string(styles.size()) + " segments");
  const Mesh result = st.apply(styles);
  write_mesh_file(result, out);
  nlohmann::ordered_json j = {{"segments", segment_report(st, styles, result, automatic, cv.boolean("evaluate"))},
                              {"elements", result.element_names.size()},
                              {"triangles", result.triangle_count()}};
  if (cv.given("stl")) {
    // The assembly for printing: every part and unstyled segment as one watertight solid.
    progress("assembling the printable union");
    const Mesh solid = st.printable(styles);
    write_mesh_file(solid, cv.text("stl"));
    j["print"] = nlohmann::ordered_json::parse(stylize::print_report_json(stylize::print_report(solid, print)));
  }
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

}  // namespace

std::vector<Command> stylize_commands() {
  std::vector<Command> c;
  c.push_back({"stylize-analyze", "IN [options]",
               "Stylization analysis (thesis chapter 4), JSON per segment (the file's elements, else connected components; open ones "
               "alpha-wrapped): RANSAC fits of box, ellipsoid and cone (errors, frames), PCA, proposed primitive counts per axis, three "
               "ranked fill-pattern suggestions.",
               {&stylize::stylize_schema(), &analyze_command_schema()}, 1, 1, {"--merge"}, cmd_stylize_analyze});
  c.push_back({"stylize", "IN -o OUT.glb [--segment ID --pattern NAME [--param k=v]...]... [--auto] [options]",
               "Fill segments with patterns; the other segments stay.",
               {&stylize_command_schema(), &stylize::pattern_schema(), &stylize::stylize_schema(), &analyze_command_schema(),
                &stylize::print_schema()},
               1, 1, {"--segment", "--pattern", "--param", "--align", "--merge"}, cmd_stylize});
  c.push_back({"stylize-features", "IN [--stroke \"x,y,z;x,y,z;...\"]... [options]",
               "Semantic features (thesis Sec. 4.4.2): sharp edges chained into straight paths, and per stroke the regularly spaced "
               "copies of the sharp path it follows, as JSON.",
               {&features_command_schema(), &stylize::features_schema()}, 1, 1, {"--stroke"}, cmd_stylize_features});
  return c;
}

}  // namespace formwerk::cli
