// formwerk lod, lod-baseline, lod-eval: adaptive billboard clouds (thesis chapter 3).
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.h"
#include "formwerk/core/error.h"
#include "formwerk/lod/options.h"

namespace formwerk::cli {
namespace {

const OptionSchema& lod_command_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("lodCommand");
    s.text("output", "").cli_flag("-o").meta("OUT_DIR").no_default().describe("the folder for lod1.glb ... lodN.glb, chain.glb and report.json");
    s.boolean("evaluate", false)
        .describe("add F1 (40 views, 256^2, alpha mode), coverage error, close-up F1 and popping F1 against the previous level to report.json");
    return s;
  }();
  return schema;
}

const OptionSchema& baseline_output_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("lodBaselineOutput");
    s.text("output", "").cli_flag("-o").meta("OUT").no_default().describe("the impostor model");
    return s;
  }();
  return schema;
}

const OptionSchema& eval_command_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("lodEvalCommand");
    s.boolean("closeUp", true).describe("skip the close-up perspective views");
    s.boolean("json", false).describe("full JSON report with per-view values");
    return s;
  }();
  return schema;
}

void make_folder(const std::string& dir) {
  struct stat st;
  if (stat(dir.c_str(), &st) != 0) {
    if (mkdir(dir.c_str(), 0755) != 0) throw Error("cannot create the output folder '" + dir + "'");
  } else if (!S_ISDIR(st.st_mode)) {
    throw Error("'" + dir + "' exists and is not a folder");
  }
}

// The level's evaluation for report.json: against the full model and the previous level.
nlohmann::ordered_json evaluate_level(const Mesh& tree, const Mesh& level, const Mesh* previous) {
  const lod::SilhouetteOptions eo = lod::quick_silhouette_options();
  const lod::SilhouetteReport full = lod::evaluate_silhouettes(tree, level, eo);
  const lod::SilhouetteReport close = lod::evaluate_close_up(tree, level, eo);
  nlohmann::ordered_json e = {{"views", full.views.size()},        {"f1_mean", full.f1.mean},   {"f1_worst", full.f1.min},
                              {"f1_q1", full.f1.q1},               {"f1_median", full.f1.median}, {"f1_q3", full.f1.q3},
                              {"coverage_error", full.coverage_error.mean}, {"close_up_f1", close.f1.mean}};
  if (previous) e["popping_f1"] = lod::evaluate_silhouettes(*previous, level, eo).f1.mean;
  return e;
}

int cmd_lod(const Invocation& a) {
  const std::string dir = a.required("-o");
  const OptionValues lv = a.values(lod::lod_options_schema());
  const lod::LodOptions base = lod::lod_options(lv);
  const bool single = lv.given("epsilon") || lv.given("budget");
  if (single && a.has("--levels")) throw Error("--levels makes a chain; --epsilon and --budget make a single level: give one of them");
  const std::vector<lod::LodChainLevel> levels =
      single ? std::vector<lod::LodChainLevel>{{base, lod::lod_screen_coverage(0)}}
             : lod::lod_chain_levels(base, a.values(lod::lod_chain_schema()).numbers("levels"));
  const bool evaluate = a.values(lod_command_schema()).boolean("evaluate");
  progress("reading " + a.positional[0]);
  const Mesh tree = read_model(a.positional[0]);
  make_folder(dir);
  progress("analysing the tree");
  const auto analysis_start = std::chrono::steady_clock::now();
  lod::BillboardCloudBuilder builder(tree);
  const double analysis_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - analysis_start).count();
  nlohmann::ordered_json report;
  report["input"] = {{"triangles", tree.triangle_count()}};
  report["levels"] = nlohmann::ordered_json::array();
  std::vector<Mesh> chain;
  std::vector<double> coverage;
  for (size_t i = 0; i < levels.size(); ++i) {
    progress("level " + std::to_string(i + 1) + " of " + std::to_string(levels.size()));
    lod::LodResult r = builder.build(levels[i].options);
    const std::string file = "lod" + std::to_string(i + 1) + ".glb";
    write_mesh_file(r.mesh, dir + "/" + file);
    coverage.push_back(levels[i].screen_coverage);
    nlohmann::ordered_json e = {{"file", file}, {"screen_coverage", levels[i].screen_coverage},
                                {"stats", nlohmann::ordered_json::parse(lod::lod_stats_json(r.stats, -1))}};
    if (evaluate) {
      progress("evaluating level " + std::to_string(i + 1));
      e["evaluation"] = evaluate_level(tree, r.mesh, chain.empty() ? nullptr : &chain.back());
    }
    report["levels"].push_back(e);
    chain.push_back(std::move(r.mesh));
  }
  write_file_atomically(dir + "/chain.glb", write_glb_lod_chain(chain, coverage));
  report["analysis_seconds"] = analysis_seconds;
  report["chain"] = "chain.glb";
  const std::string text = report.dump(1) + "\n";
  write_text_atomically(dir + "/report.json", text);
  std::cout << text;
  return 0;
}

int cmd_lod_baseline(const Invocation& a) {
  const std::string out = a.required("-o");
  const OptionValues v = a.values(lod::lod_baseline_schema());
  if (!v.given("method")) a.required("--method");
  const std::string method = v.text("method");
  format_from_filename(out);
  progress("reading " + a.positional[0]);
  const Mesh tree = read_model(a.positional[0]);
  const auto t0 = std::chrono::steady_clock::now();
  Mesh result;
  if (method == "kmeans") {
    lod::KMeansCloudOptions o;
    o.triangle_budget = size_t(v.integer("budget"));
    o.seed = uint64_t(v.integer("seed"));
    o.atlas_texels = size_t(v.integer("atlasTexels"));
    progress("k-means billboard cloud");
    result = lod::kmeans_billboard_cloud(tree, o);
  } else {
    lod::CrossedQuadsOptions o;
    o.quads = method == "cross2" ? 2 : 3;
    o.top_card = method == "cross3-top";
    o.atlas_texels = size_t(v.integer("atlasTexels"));
    progress("crossed quads");
    result = lod::crossed_quads(tree, o);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_mesh_file(result, out);
  std::printf("{\"method\": \"%s\", \"triangles\": %zu, \"seconds\": %.3f}\n", method.c_str(), result.triangle_count(), seconds);
  return 0;
}

void print_eval_text(const std::vector<std::string>& files, const Mesh& full, const std::vector<const Mesh*>& tests,
                     const std::vector<lod::SilhouetteReport>& sphere, const std::vector<lod::SilhouetteReport>& close,
                     const lod::SilhouetteOptions& o, bool close_up) {
  for (size_t i = 0; i < tests.size(); ++i) {
    if (tests.size() > 1) std::printf("%s\n", files[i].c_str());
    std::printf("triangles: full %zu, simplified %zu\n", full.triangle_count(), tests[i]->triangle_count());
    std::printf("views: %zu (%s, %s)\n", sphere[i].views.size(), o.upper_hemisphere ? "upper hemisphere" : "sphere",
                o.mode == lod::ReferenceMode::alpha ? "alpha-tested leaves" : "opaque polygons");
    std::printf("F1: mean %.4f, worst %.4f, quartiles %.4f / %.4f / %.4f\n", sphere[i].f1.mean, sphere[i].f1.min,
                sphere[i].f1.q1, sphere[i].f1.median, sphere[i].f1.q3);
    std::printf("precision %.4f, recall %.4f, coverage error %.4f\n", sphere[i].precision.mean, sphere[i].recall.mean,
                sphere[i].coverage_error.mean);
    if (close_up)
      std::printf("close-up (1.5 crown radii, %zu views): F1 mean %.4f, worst %.4f\n", close[i].views.size(), close[i].f1.mean,
                  close[i].f1.min);
  }
}

int cmd_lod_eval(const Invocation& a) {
  const lod::SilhouetteOptions o = lod::silhouette_options(a.values(lod::lod_eval_schema()));
  const OptionValues cv = a.values(eval_command_schema());
  const bool close_up = cv.boolean("closeUp");
  progress("reading models");
  const Mesh full = read_model(a.positional[0]);
  std::vector<Mesh> simplified;
  std::vector<const Mesh*> tests;
  std::vector<std::string> files(a.positional.begin() + 1, a.positional.end());
  for (const std::string& f : files) simplified.push_back(read_model(f));
  for (const Mesh& m : simplified) tests.push_back(&m);
  progress("rendering views");
  const std::vector<lod::SilhouetteReport> sphere = lod::evaluate_silhouettes(full, tests, o);
  progress("close-up views");
  const std::vector<lod::SilhouetteReport> close =
      close_up ? lod::evaluate_close_up(full, tests, o) : std::vector<lod::SilhouetteReport>(tests.size());
  if (!cv.boolean("json")) {
    print_eval_text(files, full, tests, sphere, close, o, close_up);
    return 0;
  }
  // One object per simplified model; a single model prints its object alone.
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (size_t i = 0; i < tests.size(); ++i) {
    nlohmann::ordered_json j = {{"file", files[i]},
                                {"mode", o.mode == lod::ReferenceMode::alpha ? "alpha" : "poly"},
                                {"hemisphere", o.upper_hemisphere},
                                {"resolution", o.resolution},
                                {"full_triangles", full.triangle_count()},
                                {"simplified_triangles", tests[i]->triangle_count()},
                                {"views", nlohmann::ordered_json::parse(lod::report_json(sphere[i], true, -1))}};
    if (close_up) j["close_up"] = nlohmann::ordered_json::parse(lod::report_json(close[i], true, -1));
    all.push_back(j);
  }
  std::cout << (tests.size() > 1 ? all.dump(1) : all[0].dump(1)) << std::endl;
  return 0;
}

}  // namespace

std::vector<Command> lod_commands() {
  std::vector<Command> c;
  c.push_back({"lod", "IN -o OUT_DIR [options]",
               "Adaptive billboard clouds (thesis chapter 3): OUT_DIR/lod1.glb ... lodN.glb (lod1 the finest), chain.glb (MSFT_lod with "
               "screen-coverage hints 0.4 / 3^i) and report.json. --epsilon or --budget make a single level.",
               {&lod_command_schema(), &lod::lod_chain_schema(), &lod::lod_options_schema()}, 1, 1, {}, cmd_lod});
  c.push_back({"lod-baseline", "IN -o OUT --method cross2|cross3-top|kmeans [options]",
               "The impostors the benchmark compares against, with the same texture baking.",
               {&baseline_output_schema(), &lod::lod_baseline_schema()}, 1, 1, {}, cmd_lod_baseline});
  c.push_back({"lod-eval", "FULL SIMPLIFIED... [options]",
               "Precision, recall and F1 of each simplified model's pixels over view directions on the sphere (thesis Sec. 3.4), "
               "coverage error and close-up views; several models share the reference renders (JSON: an array).",
               {&lod::lod_eval_schema(), &eval_command_schema()}, 2, 1000, {}, cmd_lod_eval});
  return c;
}

}  // namespace formwerk::cli
