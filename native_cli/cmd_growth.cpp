// formwerk grow, crack: cambial growth on a deformable simplicial complex and bark cracks
// (thesis chapter 6).
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <utility>

#include <nlohmann/json.hpp>

#include "args.h"
#include "formwerk/core/error.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/zip.h"
#include "formwerk/growth/options.h"

namespace formwerk::cli {
namespace {

const OptionSchema& grow_command_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("growCommand");
    s.text("output", "").cli_flag("-o").meta("OUT.glb").no_default().describe("the grown surface");
    s.text("obstacle", "").meta("MESH").no_default().describe("(repeatable) a closed obstacle the front freezes against and wraps");
    s.boolean("withObstacles", false).describe("also write the obstacles into OUT.glb (element \"obstacle\")");
    s.text("field", "").meta("FIELD.json").no_default()
        .describe("painted growth: {\"brushes\": [{\"center\": [x,y,z], \"radius\": r, \"magnitude\": m, \"direction\": [x,y,z]}]} (Gaussian fall-off)");
    s.text("ringsOut", "").meta("R.glb").no_default().describe("the --rings-every snapshots, nested, one element each");
    s.text("animationOut", "").meta("ANIM.zip").no_default()
        .describe("the surface at step 0 and every --animation-every steps, one GLB per frame (step_00000.glb, ...) and animation.json, zipped");
    s.text("stats", "").meta("STATS.jsonl").no_default()
        .describe("one JSON line per step, written as the run goes (JSON Lines; the first line is the input as step 0): interface "
                  "vertices and triangles, tets, minimum tet quality, inverted tets (always 0), volume, milliseconds, ...");
    s.boolean("check", false).describe("run the full invariant checker after every step");
    s.boolean("cracks", false).describe("bark cracking coupled to the growth (Sec. 6.5): OUT.glb and the frames are the displaced crack geometry");
    return s;
  }();
  return schema;
}

// The crack options both commands share besides the module's: strokes and the polylines out.
const OptionSchema& crack_command_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("crackCommand");
    s.text("stressStrokes", "").meta("S.json").no_default()
        .describe("{\"strokes\": [{\"points\": [[x,y,z], ...], \"radius\": r, \"stress\": s}]}: stress across each stroke, so a crack runs along it");
    s.text("crackLines", "").meta("L.json").no_default().describe("write the cracks as polylines {\"cracks\": [[[x,y,z], ...], ...]}");
    return s;
  }();
  return schema;
}

const OptionSchema& crack_only_schema() {
  static const OptionSchema schema = [] {
    OptionSchema s("crackStatic");
    s.text("output", "").cli_flag("-o").meta("OUT.glb").no_default().describe("the cracked surface");
    s.integer("iterations", 100).range(1, 100000).describe("crack iterations");
    s.text("stats", "").meta("STATS.json").no_default().describe("per iteration: crack edges, components, length, stress");
    return s;
  }();
  return schema;
}

std::vector<growth::StressStroke> stress_strokes(const Invocation& a) {
  if (!a.has("--stress-strokes")) return {};
  const std::vector<uint8_t> bytes = read_file_bytes(a.value("--stress-strokes"));
  try {
    return growth::stress_strokes_from_json(std::string(bytes.begin(), bytes.end()));
  } catch (const Error& e) {
    throw Error(std::string("--stress-strokes: ") + e.what());
  }
}

void write_crack_lines(const std::string& path, const std::vector<std::vector<growth::Vec3>>& lines) {
  nlohmann::json j;
  j["cracks"] = nlohmann::json::array();
  for (const auto& l : lines) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& p : l) pts.push_back({p[0], p[1], p[2]});
    j["cracks"].push_back(pts);
  }
  write_text_atomically(path, j.dump());
}

nlohmann::ordered_json crack_json(const growth::CrackStats& s) { return nlohmann::ordered_json::parse(growth::crack_stats_json(s)); }

int cmd_crack(const Invocation& a) {
  const std::string out_path = a.required("-o");
  const growth::CrackSettings c = growth::crack_settings(a.values(growth::crack_schema()));
  const growth::CrackGeometryOptions geometry = growth::crack_geometry_options(a.values(growth::crack_geometry_schema()));
  const std::vector<growth::StressStroke> strokes = stress_strokes(a);
  const int iterations = int(a.values(crack_only_schema()).integer("iterations"));
  progress("reading " + a.positional[0]);
  Mesh mesh = read_model(a.positional[0]);
  RepairOptions ro;
  ro.keep_attribute_seams = false;  // the crack model needs one vertex per position
  const RepairReport rr = repair(mesh, ro);
  if (mesh.triangle_count() == 0) throw Error("the mesh has no triangles");
  if (!rr.after.manifold || !rr.after.oriented)
    throw Error("the mesh is not an oriented manifold (" + std::to_string(rr.after.non_manifold_edges) + " non-manifold edges, " +
                std::to_string(rr.after.non_manifold_vertices) + " non-manifold vertices); cracks need one");
  mesh.normals.clear();
  growth::CrackSimulator sim(mesh, c.options);
  sim.apply_pattern(c.pattern);
  sim.apply_strokes(strokes);
  sim.add_curvature_stress(c.coupling.curvature);
  const auto t0 = std::chrono::steady_clock::now();
  nlohmann::ordered_json per = nlohmann::ordered_json::array();
  for (int i = 0; i < iterations; ++i) {
    if (progress_is_shown() && (i % 10 == 0)) std::fprintf(stderr, "\rformwerk: cracking, iteration %d of %d", i, iterations);
    nlohmann::ordered_json e = crack_json(sim.iterate());
    e["iteration"] = i + 1;
    per.push_back(e);
  }
  if (progress_is_shown()) std::fprintf(stderr, "\rformwerk: cracking, iteration %d of %d\n", iterations, iterations);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress("displacing the cracks");
  const Mesh surface = sim.surface();
  Mesh out = growth::crack_geometry(surface, sim.crack_edges(), geometry);
  out.element_names = {"bark"};
  out.element_ids.assign(out.triangle_count(), 0);
  write_mesh_file(out, out_path);
  if (a.has("--crack-lines")) {
    std::vector<std::vector<growth::Vec3>> lines;
    for (const auto& l : growth::crack_polylines(sim.crack_edges())) {
      std::vector<growth::Vec3> pts;
      for (uint32_t v : l) pts.push_back({surface.positions[3 * v], surface.positions[3 * v + 1], surface.positions[3 * v + 2]});
      lines.push_back(std::move(pts));
    }
    write_crack_lines(a.value("--crack-lines"), lines);
  }
  if (a.has("--stats")) write_text_atomically(a.value("--stats"), nlohmann::ordered_json{{"iterations", per}}.dump());
  nlohmann::ordered_json j = crack_json(sim.stats());
  j["iterations"] = iterations;
  j["vertices"] = out.vertex_count();
  j["triangles"] = out.triangle_count();
  j["seconds"] = seconds;
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

std::vector<growth::GrowthBrush> field_brushes(const std::string& path) {
  const std::vector<uint8_t> bytes = read_file_bytes(path);
  const nlohmann::json j = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("brushes") || !j["brushes"].is_array())
    throw Error("--field: expected a JSON object with a \"brushes\" array");
  std::vector<growth::GrowthBrush> out;
  for (const auto& b : j["brushes"]) {
    if (!b.is_object()) throw Error("--field: every brush must be an object");
    auto vec = [&](const char* key, bool required) {
      growth::Vec3 v{0, 0, 0};
      if (!b.contains(key)) {
        if (required) throw Error(std::string("--field: a brush needs \"") + key + "\"");
        return v;
      }
      const auto& x = b[key];
      if (!x.is_array() || x.size() != 3) throw Error(std::string("--field: \"") + key + "\" must be [x, y, z]");
      for (size_t k = 0; k < 3; ++k) {
        if (!x[k].is_number()) throw Error(std::string("--field: \"") + key + "\" must hold numbers");
        v[k] = x[k].get<double>();
      }
      return v;
    };
    growth::GrowthBrush br;
    br.center = vec("center", true);
    br.direction = vec("direction", false);
    if (!b.contains("radius") || !b["radius"].is_number()) throw Error("--field: a brush needs a numeric \"radius\"");
    br.radius = b["radius"].get<double>();
    if (b.contains("magnitude")) {
      if (!b["magnitude"].is_number()) throw Error("--field: \"magnitude\" must be a number");
      br.magnitude = b["magnitude"].get<double>();
    }
    out.push_back(br);
  }
  return out;
}

// The run a grow command describes, every option checked before anything is read or written.
growth::GrowRun grow_run(const Invocation& a) {
  const OptionValues rv = a.values(growth::growth_run_schema());
  const OptionValues cv = a.values(grow_command_schema());
  growth::GrowRun run;
  run.steps = int(rv.integer("steps"));
  run.rings_every = int(rv.integer("ringsEvery"));
  run.frames_every = int(rv.integer("framesEvery"));
  if (run.rings_every > 0 && !cv.given("ringsOut")) throw Error("--rings-every needs --rings-out RINGS.glb");
  if (cv.given("ringsOut") && run.rings_every == 0) throw Error("--rings-out needs --rings-every N");
  if (run.frames_every > 0 && !cv.given("animationOut")) throw Error("--animation-every needs --animation-out ANIM.zip");
  if (cv.given("animationOut") && run.frames_every == 0) throw Error("--animation-out needs --animation-every N");
  if (run.frames_every > 0 && run.steps / run.frames_every + 1 > 10000) throw Error("--animation-every: at most 10000 frames (take a larger N)");
  run.check_invariants = cv.boolean("check");
  run.cracks = cv.boolean("cracks");
  if (!run.cracks)
    for (const OptionSchema* s : {&growth::crack_schema(), &growth::crack_geometry_schema(), &crack_command_schema()})
      for (const OptionSpec& o : s->options())
        if (a.has(o.flag)) throw Error(o.flag + " needs --cracks");
  const growth::CrackSettings c = growth::crack_settings(a.values(growth::crack_schema()));
  run.crack = c.options;
  run.pattern = c.pattern;
  run.coupling = c.coupling;
  run.strokes = stress_strokes(a);
  run.crack_geometry = growth::crack_geometry_options(a.values(growth::crack_geometry_schema()));
  if (cv.given("field")) run.field = field_brushes(cv.text("field"));
  return run;
}

// The animation frames, encoded as they come (a GLB each) and zipped at the end with a manifest.
struct Animation {
  std::vector<ZipEntry> frames;
  nlohmann::ordered_json manifest;
  uint64_t bytes = 0;

  void add(int step, const Mesh& surface, const std::vector<float>& mag) {
    char name[32];
    std::snprintf(name, sizeof name, "step_%05d.glb", step);
    Mesh m = surface;
    m.element_names = {"wood"};
    m.element_ids.assign(m.triangle_count(), 0);
    frames.push_back({name, write_mesh(m, MeshFormat::glb)});
    bytes += frames.back().data.size();
    if (bytes > (uint64_t(3) << 30)) throw Error("--animation-every: the frames exceed 3 GiB (take a larger N)");
    nlohmann::ordered_json f = {{"step", step}, {"file", name}, {"vertices", m.vertex_count()}, {"triangles", m.triangle_count()}};
    if (!mag.empty()) {
      double sum = 0, mx = 0;
      for (float x : mag) sum += x, mx = std::max(mx, double(x));
      f["texture_magnification_mean"] = sum / double(mag.size());
      f["texture_magnification_max"] = mx;
    }
    manifest["frames"].push_back(f);
  }
};

// What grow prints: the last step's counts, the extremes over the run, the cracks.
nlohmann::ordered_json grow_summary(const growth::GrowResult& r, const growth::GrowRun& run) {
  std::vector<double> ms;
  double min_q = 1;
  size_t inverted = 0;
  for (const auto& st : r.steps) {
    ms.push_back(st.ms);
    min_q = std::min(min_q, st.min_tet_quality);
    inverted += st.inverted_tets;
  }
  std::sort(ms.begin(), ms.end());
  const growth::StepStats& last = r.steps.back();
  nlohmann::ordered_json j = {{"steps", r.steps.size()},          {"interface_vertices", last.interface_vertices},
                              {"interface_triangles", last.interface_triangles}, {"tets", last.tets},
                              {"volume", last.volume},             {"frozen_vertices", last.frozen_vertices},
                              {"min_tet_quality", min_q},          {"inverted_tets", inverted},
                              {"ms_per_step_median", ms[ms.size() / 2]}, {"ms_per_step_max", ms.back()}};
  if (!r.magnification.empty()) {
    double sum = 0;
    for (float x : r.magnification) sum += x;
    j["texture_magnification_mean"] = sum / double(r.magnification.size());
    j["texture_magnification_max"] = double(*std::max_element(r.magnification.begin(), r.magnification.end()));
  }
  if (run.cracks) {
    j["cracks"] = crack_json(last.crack);
    std::vector<double> cms;
    size_t lost = 0;
    double carried = 1;
    for (const auto& st : r.steps) {
      cms.push_back(st.crack_ms);
      lost += st.transfer.edges_lost;
      if (st.transfer.length_before > 0) carried = std::min(carried, st.transfer.length_carried / st.transfer.length_before);
    }
    std::sort(cms.begin(), cms.end());
    j["cracks"]["crack_ms_per_step_median"] = cms[cms.size() / 2];
    j["cracks"]["edges_lost_unexplained"] = lost;
    j["cracks"]["length_carried_min"] = carried;
  }
  return j;
}

// SIGINT and SIGTERM during grow: the run ends after the step in progress and writes what it has;
// a second signal ends the process at once.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
  std::signal(sig, SIG_DFL);
}

// Stops on SIGINT/SIGTERM while it lives (the previous handlers come back after).
struct StopOnSignal {
  using Handler = void (*)(int);
  Handler old_int, old_term;
  StopOnSignal() {
    g_stop_signal = 0;
    old_int = std::signal(SIGINT, on_stop_signal);
    old_term = std::signal(SIGTERM, on_stop_signal);
  }
  ~StopOnSignal() {
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
  }
  bool stopped() const { return g_stop_signal != 0; }
};

// The --stats stream: one JSON line per step, flushed as it is written. The file is made with the
// first line (step 0, once the complex is built), so a model that cannot be read leaves none.
struct StatsStream {
  std::string path;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file{nullptr, std::fclose};
  explicit StatsStream(std::string p) : path(std::move(p)) {}
  void add(const growth::StepStats& st) {
    if (path.empty()) return;
    if (!file) {
      file.reset(std::fopen(path.c_str(), "w"));
      if (!file) throw Error("cannot write " + path);
    }
    const std::string line = growth::step_stats_json(st) + "\n";
    if (std::fwrite(line.data(), 1, line.size(), file.get()) != line.size() || std::fflush(file.get()) != 0)
      throw Error("writing the stats failed (disk full?)");
  }
};

// The progress line of a run: step, vertices, the last step's milliseconds; at most once a second.
struct GrowProgress {
  std::chrono::steady_clock::time_point last{};
  bool shown = progress_is_shown(), tty = shown && stderr_is_terminal();
  void add(const growth::StepStats& st, int steps) {
    if (!shown || st.step == 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (st.step != steps && now - last < std::chrono::seconds(1)) return;
    last = now;
    std::fprintf(stderr, "%sformwerk: step %d of %d, %zu vertices, %.0f ms%s", tty ? "\r" : "", st.step, steps, st.interface_vertices,
                 st.ms, tty && st.step != steps ? "" : "\n");
  }
};

int cmd_grow(const Invocation& a) {
  const std::string out_path = a.required("-o");
  const growth::GrowthOptions o = growth::growth_options(a.values(growth::growth_schema()));
  growth::GrowRun run = grow_run(a);
  const OptionValues cv = a.values(grow_command_schema());
  progress("reading " + a.positional[0]);
  const Mesh model = read_model(a.positional[0]);
  std::vector<Mesh> obstacles;
  for (const std::string& p : a.all("--obstacle")) obstacles.push_back(read_model(p));
  StatsStream stats(cv.given("stats") ? cv.text("stats") : "");
  GrowProgress line;
  run.on_step = [&](const growth::StepStats& st) {
    stats.add(st);
    line.add(st, run.steps);
  };
  const StopOnSignal signals;
  run.stop = [&] { return signals.stopped(); };
  Animation animation;
  animation.manifest = {{"every", run.frames_every}, {"frames", nlohmann::ordered_json::array()}};
  run.on_frame = [&](int step, const Mesh& surface, const std::vector<float>& mag) { animation.add(step, surface, mag); };
  progress("building the complex");
  const auto t0 = std::chrono::steady_clock::now();
  growth::GrowResult r = growth::grow(model, obstacles, o, run);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Mesh out = r.surface;
  out.element_names = {"wood"};
  out.element_ids.assign(out.triangle_count(), 0);
  if (cv.boolean("withObstacles"))
    for (Mesh ob : obstacles) {
      ob.element_names = {"obstacle"};
      ob.element_ids.assign(ob.triangle_count(), 0);
      ob.uvs.clear();
      ob.normals.clear();
      append(out, ob);
    }
  write_mesh_file(out, out_path);
  if (run.rings_every > 0) {
    Mesh rings;
    for (size_t k = 0; k < r.rings.size(); ++k) {
      Mesh ring = r.rings[k];
      ring.uvs.clear();
      ring.element_names = {"ring_" + std::to_string(k * size_t(run.rings_every))};
      ring.element_ids.assign(ring.triangle_count(), 0);
      append(rings, ring);
    }
    write_mesh_file(rings, cv.text("ringsOut"));
  }
  if (run.frames_every > 0) {
    const std::string text = animation.manifest.dump(2);
    animation.frames.insert(animation.frames.begin(), ZipEntry{"animation.json", std::vector<uint8_t>(text.begin(), text.end())});
    write_file_atomically(cv.text("animationOut"), write_zip(animation.frames));
  }
  if (run.cracks && a.has("--crack-lines")) write_crack_lines(a.value("--crack-lines"), r.crack_lines);
  nlohmann::ordered_json j = grow_summary(r, run);
  if (r.stopped) {
    j["stopped"] = true;
    j["steps_requested"] = run.steps;
  }
  if (run.frames_every > 0) j["animation_frames"] = animation.frames.size() - 1;
  if (run.cracks) {
    j["vertices"] = out.vertex_count();
    j["triangles"] = out.triangle_count();
  }
  j["seconds"] = seconds;
  std::printf("%s\n", j.dump().c_str());
  if (r.stopped) {
    std::fprintf(stderr, "formwerk: stopped by a signal after step %zu of %d; wrote that step's surface\n", r.steps.size(), run.steps);
    return 130;
  }
  return 0;
}

}  // namespace

std::vector<Command> growth_commands() {
  std::vector<Command> c;
  c.push_back({"grow", "IN -o OUT.glb [options]",
               "Cambial growth on a deformable simplicial complex (thesis Sec. 6.3-6.4): the closed model grows along its normals around "
               "obstacles, fronts that meet keep a precise contact, UVs follow the surface. With --cracks, the crack options apply.",
               {&grow_command_schema(), &growth::growth_run_schema(), &growth::growth_schema(), &growth::crack_schema(),
                &growth::crack_geometry_schema(), &crack_command_schema()},
               1, 1, {"--obstacle"}, cmd_grow});
  c.push_back({"crack", "IN -o OUT.glb [options]", "Bark cracks on a static mesh (Iben and O'Brien; thesis Sec. 6.5).",
               {&crack_only_schema(), &growth::crack_schema(), &growth::crack_geometry_schema(), &crack_command_schema()}, 1, 1, {},
               cmd_crack});
  return c;
}

}  // namespace formwerk::cli
