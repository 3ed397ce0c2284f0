// Growth benchmark (issue: cambial growth on a deformable simplicial complex): for a 4k-vertex and a
// 10k-vertex closed input, 200 steps of uniform growth at the default options (Table 6.1's SG and SL);
// the 4k case continues to 1000 steps for the quality floors. Prints JSON: ms per step (median, max;
// from a run without checks, and with the checker after every step), vertex and tet counts, and the
// invariants checked after every step (inverted tets, closed manifold interface, non-decreasing volume).
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>

#include "formwerk/core/io.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/growth/growth.h"

using namespace formwerk;
using namespace formwerk::growth;

namespace {
// The median, max and mean of a list of step times.
nlohmann::ordered_json timing(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  double sum = 0;
  for (double x : ms) sum += x;
  nlohmann::ordered_json j;
  j["ms_per_step_median"] = ms[ms.size() / 2];
  j["ms_per_step_max"] = ms.back();
  j["ms_per_step_mean"] = sum / double(ms.size());
  return j;
}

// Two runs of the same (deterministic) simulation: the first checks everything after every step (the
// invariant checker, inverted tets, volume, quality floors), the second only times the steps as the
// app runs them (the checker's sweeps over all tets would otherwise evict the step's data from the
// caches and be counted against it). Both must end with the same mesh.
nlohmann::ordered_json run_case(const std::string& name, const Mesh& model, int steps, int timed_steps) {
  const auto t0 = std::chrono::steady_clock::now();
  GrowthSimulator sim(model, {}, {});
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const ComplexStats start = sim.complex().stats();
  std::vector<double> ms_checked;
  size_t inverted = 0, invariant_failures = 0, volume_decreases = 0;
  double min_q = 1, min_angle = 180, volume = start.wood_volume;
  std::string first_failure;
  nlohmann::ordered_json at200;
  for (int k = 1; k <= steps; ++k) {
    const StepStats st = sim.step(true);
    if (k <= timed_steps) ms_checked.push_back(st.ms);
    inverted += st.inverted_tets;
    min_q = std::min(min_q, st.min_tet_quality);
    min_angle = std::min(min_angle, st.min_interface_angle_deg);
    if (st.volume < volume) ++volume_decreases;
    volume = st.volume;
    const InvariantReport rep = sim.complex().check();
    if (!rep.ok) {
      ++invariant_failures;
      if (first_failure.empty()) first_failure = "step " + std::to_string(k) + ": " + rep.message;
    }
    if (k == timed_steps) {
      at200["steps"] = k;
      at200["interface_vertices"] = st.interface_vertices;
      at200["tets"] = st.tets;
      at200["min_tet_quality_so_far"] = min_q;
      at200["min_interface_angle_deg_so_far"] = min_angle;
    }
    if (k % 50 == 0) std::fprintf(stderr, "%s: step %d, %.1f ms\n", name.c_str(), k, st.ms);
  }
  // The timed run.
  GrowthSimulator timed(model, {}, {});
  std::vector<double> ms;
  for (int k = 1; k <= timed_steps; ++k) ms.push_back(timed.step(false).ms);
  const nlohmann::ordered_json t = timing(ms), tc = timing(ms_checked);
  for (const auto& [key, value] : t.items()) at200[key] = value;
  at200["ms_per_step_median_with_checks"] = tc["ms_per_step_median"];
  at200["ms_per_step_max_with_checks"] = tc["ms_per_step_max"];
  const ComplexStats ts = timed.complex().stats();
  at200["deterministic"] = ts.interface_vertices == at200["interface_vertices"].get<size_t>() && ts.tets == at200["tets"].get<size_t>();
  const ComplexStats end = sim.complex().stats();
  nlohmann::ordered_json j;
  j["name"] = name;
  j["build_seconds"] = build_s;
  j["initial_interface_vertices"] = start.interface_vertices;
  j["initial_tets"] = start.tets;
  j["timed"] = at200;
  j["steps"] = steps;
  j["final_interface_vertices"] = end.interface_vertices;
  j["final_tets"] = end.tets;
  j["min_tet_quality"] = min_q;
  j["final_min_tet_quality"] = end.min_tet_quality;
  j["min_interface_angle_deg"] = min_angle;
  j["final_min_interface_angle_deg"] = end.min_interface_angle_deg;
  j["inverted_tets"] = inverted;
  j["invariant_failures"] = invariant_failures;
  j["first_failure"] = first_failure;
  j["volume_decreases"] = volume_decreases;
  j["volume_ratio"] = end.wood_volume / start.wood_volume;
  j["components"] = end.components;
  return j;
}
// Bark cracking (Sec. 6.5) on a 10k-triangle interface: the same growth without and with cracks (default
// crack options), the crack model's share of the step time, the continuity of the cracks between steps,
// and every 25th step's displaced surface (as exported) checked: closed, manifold, no self-intersection.
nlohmann::ordered_json crack_case(const std::string& name, const Mesh& model, int steps) {
  // The two runs take turns step by step, so that a change in the machine's speed during the run
  // (this matters on shared VMs) affects both alike.
  GrowthSimulator plain(model, {}, {});
  std::vector<double> plain_ms;
  GrowthSimulator sim(model, {}, {});
  sim.enable_cracks();
  std::vector<double> grow_ms, crack_ms, total_ms, ratio;
  size_t lost = 0, collapsed = 0, frames = 0, bad_frames = 0;
  double min_carried = 1, geometry_ms = 0;
  std::string first_bad;
  // Continuity measured geometrically too: the share of the crack polylines' length before a step that
  // lies within half a mean edge of a crack after it.
  double min_matched = 1;
  std::vector<std::vector<Vec3>> lines = sim.crack_lines();
  for (int k = 1; k <= steps; ++k) {
    plain_ms.push_back(plain.step(false).ms);
    const StepStats st = sim.step(false);
    std::vector<std::vector<Vec3>> now = sim.crack_lines();
    min_matched = std::min(min_matched, crack_length_matched(lines, now, 0.5 * sim.cracks()->mean_edge_length()));
    lines = std::move(now);
    ratio.push_back((st.ms + st.crack_ms) / plain_ms.back());
    grow_ms.push_back(st.ms);
    crack_ms.push_back(st.crack_ms);
    total_ms.push_back(st.ms + st.crack_ms);
    lost += st.transfer.edges_lost;
    collapsed += st.transfer.edges_collapsed;
    if (st.transfer.length_before > 0) min_carried = std::min(min_carried, st.transfer.length_carried / st.transfer.length_before);
    if (k % 25 == 0) {
      const auto t0 = std::chrono::steady_clock::now();
      const Mesh frame = sim.cracked_surface();
      geometry_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      ++frames;
      const ValidationReport r = validate(frame);
      const bool ok = r.closed && r.manifold && r.oriented && !self_intersects(frame);
      if (!ok) {
        ++bad_frames;
        if (first_bad.empty()) first_bad = "step " + std::to_string(k);
      }
      std::fprintf(stderr, "%s: step %d, %.1f + %.1f ms, %zu crack edges\n", name.c_str(), k, st.ms, st.crack_ms, st.crack.crack_edges);
    }
  }
  const CrackStats cs = sim.cracks()->stats();
  const InvariantReport rep = sim.complex().check();
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  nlohmann::ordered_json j;
  j["name"] = name;
  j["steps"] = steps;
  j["initial_interface_triangles"] = model.triangle_count();
  j["final_interface_triangles"] = sim.cracks()->face_count();
  j["final_interface_triangles_without_cracks"] = plain.complex().stats().interface_triangles;
  j["crack_vertices_locked"] = sim.cracks()->crack_vertex_ids().size();
  j["ms_per_step_median_without_cracks"] = median(plain_ms);
  j["ms_per_step_median_growth"] = median(grow_ms);
  j["ms_per_step_median_cracks"] = median(crack_ms);
  j["ms_per_step_median_total"] = median(total_ms);
  j["crack_share_of_growth"] = median(crack_ms) / median(grow_ms);
  j["added_over_growth_without_cracks"] = median(total_ms) / median(plain_ms) - 1;
  j["added_per_step_median"] = median(ratio) - 1;
  j["crack_edges"] = cs.crack_edges;
  j["crack_components"] = cs.crack_components;
  j["crack_edges_lost_unexplained"] = lost;
  j["crack_edges_collapsed"] = collapsed;
  j["crack_length_carried_min"] = min_carried;
  j["crack_polyline_length_matched_min"] = min_matched;
  j["frames_checked"] = frames;
  j["frames_not_closed_manifold_or_self_intersecting"] = bad_frames;
  j["first_bad_frame"] = first_bad;
  j["displaced_geometry_ms_mean"] = frames ? geometry_ms / double(frames) : 0;
  j["invariants_ok"] = rep.ok;
  return j;
}

// A scanned shape made closed: the Stanford bunny's zippered range scan (open at its base; from Debian's
// Draco source package, which scripts/setup unpacks into .deps) wrapped by CGAL's alpha wrap with a ball
// of 1/26 of its diagonal: about 1.5k vertices, closed, manifold and free of self-intersections, as
// growth needs. An empty mesh when the file is missing.
Mesh wrapped_scan(const std::string& path) {
  Mesh scan;
  try {
    scan = read_mesh_file(path);
  } catch (const std::exception&) {
    return {};
  }
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_3> pts;
  for (size_t v = 0; v < scan.vertex_count(); ++v)
    pts.emplace_back(scan.positions[3 * v], scan.positions[3 * v + 1], scan.positions[3 * v + 2]);
  std::vector<std::array<size_t, 3>> faces;
  for (size_t t = 0; t < scan.triangle_count(); ++t)
    faces.push_back({scan.triangles[3 * t], scan.triangles[3 * t + 1], scan.triangles[3 * t + 2]});
  const double alpha = bounds(scan).diagonal() / 26;
  CGAL::Surface_mesh<K::Point_3> wrap;
  CGAL::alpha_wrap_3(pts, faces, alpha, alpha / 30, wrap);
  Mesh out;
  std::vector<uint32_t> index(wrap.number_of_vertices());
  uint32_t n = 0;
  for (auto v : wrap.vertices()) {
    index[size_t(v)] = n++;
    const auto& p = wrap.point(v);
    for (int k = 0; k < 3; ++k) out.positions.push_back(float(p[k]));
  }
  for (auto f : wrap.faces())
    for (auto v : wrap.vertices_around_face(wrap.halfedge(f))) out.triangles.push_back(index[size_t(v)]);
  return out;
}

// Scaling (issue "Growth at scale"): growth three times faster than the default (SG 0.03, constant) from a small
// closed input until the interface has `max_vertices` vertices (or `max_steps` steps). The steps run
// as the app runs them (without the sweep over all tets); every 10th step the counts are taken (not
// timed). Per band of interface vertices the median microseconds per interface vertex and step, and
// the ratio of the largest band's to the smallest's (the target: at most 1.5, and 2.5 us natively).
nlohmann::ordered_json scaling_case(const std::string& name, const Mesh& model, int max_steps, size_t max_vertices) {
  GrowthOptions o;
  o.speed = 0.03;
  o.allometric = false;  // constant speed: the Weibull speed dies down before the surface is large
  GrowthSimulator sim(model, {}, o);
  nlohmann::ordered_json samples = nlohmann::ordered_json::array();
  const size_t bands[] = {1000, 2000, 5000, 10000, 20000, 40000, 80000};
  std::vector<std::vector<double>> per_band(std::size(bands) - 1);
  // The same per phase of deform(): motion, remeshing (splits, collapses), improving bad tets.
  std::vector<std::array<std::vector<double>, 3>> phase_band(std::size(bands) - 1);
  ComplexStats cs = sim.complex().stats();
  std::vector<double> window;
  int k = 0;
  while (k < max_steps && cs.interface_vertices < max_vertices) {
    const StepStats st = sim.step(false);
    const double ms = st.ms;
    ++k;
    window.push_back(ms);
    const double per = 1000 / double(cs.interface_vertices);
    for (size_t b = 0; b + 1 < std::size(bands); ++b)
      if (cs.interface_vertices >= bands[b] && cs.interface_vertices < bands[b + 1]) {
        per_band[b].push_back(ms * per);
        phase_band[b][0].push_back(st.deform.motion_ms * per);
        phase_band[b][1].push_back(st.deform.remesh_ms * per);
        phase_band[b][2].push_back(st.deform.improve_ms * per);
      }
    if (k % 10 == 0) {
      cs = sim.complex().stats();
      std::sort(window.begin(), window.end());
      samples.push_back({{"step", k}, {"interface_vertices", cs.interface_vertices}, {"tets", cs.tets}, {"ms_median", window[window.size() / 2]}});
      window.clear();
      std::fprintf(stderr, "%s: step %d, %zu vertices, %zu tets\n", name.c_str(), k, cs.interface_vertices, cs.tets);
    }
  }
  nlohmann::ordered_json j, by_band = nlohmann::ordered_json::array();
  double lo = 0, hi = 0;
  for (size_t b = 0; b + 1 < std::size(bands); ++b) {
    std::vector<double>& v = per_band[b];
    if (v.size() < 5) continue;
    std::sort(v.begin(), v.end());
    const double m = v[v.size() / 2];
    nlohmann::ordered_json band = {{"interface_vertices", std::to_string(bands[b]) + "-" + std::to_string(bands[b + 1])},
                                   {"steps", v.size()}, {"us_per_vertex_median", m}};
    const char* phases[3] = {"motion_us_per_vertex_median", "remesh_us_per_vertex_median", "improve_us_per_vertex_median"};
    for (int p = 0; p < 3; ++p) {
      std::vector<double>& w = phase_band[b][size_t(p)];
      std::sort(w.begin(), w.end());
      band[phases[p]] = w[w.size() / 2];
    }
    by_band.push_back(band);
    if (lo == 0) lo = m;
    hi = m;
  }
  j["name"] = name;
  j["speed"] = o.speed;
  j["steps"] = k;
  j["final_interface_vertices"] = cs.interface_vertices;
  j["final_tets"] = cs.tets;
  j["bands"] = by_band;
  j["largest_over_smallest_band"] = lo > 0 ? hi / lo : 0;
  j["samples"] = samples;
  return j;
}
}  // namespace

int main(int argc, char** argv) {
  bool quick = false, cracks_only = false, scaling_only = false, no_scaling = false;
  std::string scan_path = ".deps/draco-src/testdata/bun_zipper.ply", write_scan;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--scan") == 0 && i + 1 < argc) scan_path = argv[++i];              // the scanned shape
    if (std::strcmp(argv[i], "--write-scan") == 0 && i + 1 < argc) write_scan = argv[++i];  // write it, and stop
    quick |= std::strcmp(argv[i], "--quick") == 0;
    cracks_only |= std::strcmp(argv[i], "--cracks") == 0;    // only the crack case
    scaling_only |= std::strcmp(argv[i], "--scaling") == 0;  // only the scaling cases
    no_scaling |= std::strcmp(argv[i], "--no-scaling") == 0;  // all but the scaling cases
  }
  if (!write_scan.empty()) {
    const Mesh scan = wrapped_scan(scan_path);
    if (scan.triangles.empty()) {
      std::fprintf(stderr, "growth_bench: cannot read %s\n", scan_path.c_str());
      return 2;
    }
    write_mesh_file(scan, write_scan);
    std::fprintf(stderr, "%s: %zu vertices, %zu triangles\n", write_scan.c_str(), scan.vertex_count(), scan.triangle_count());
    return 0;
  }
  nlohmann::ordered_json out;
  out["options"] = {{"speed", GrowthOptions{}.speed}, {"subdivision", GrowthOptions{}.subdivision}, {"c", GrowthOptions{}.c}};
  out["cases"] = nlohmann::ordered_json::array();
  // Scaling: from about 1-2k interface vertices to 40k (quick: 10k).
  out["scaling"] = nlohmann::ordered_json::array();
  if (!cracks_only && !no_scaling) {
    const size_t limit = quick ? 10000 : 40000;
    out["scaling"].push_back(scaling_case("sphere_2k", make_uv_sphere(1.f, 64, 32), 1500, limit));
    out["scaling"].push_back(scaling_case("trunk", make_sample("trunk"), 1500, limit));
    const Mesh scan = wrapped_scan(scan_path);
    if (scan.triangles.empty()) out["scaling_skipped"] = "the scanned shape (" + scan_path + ") is missing: run scripts/setup";
    else out["scaling"].push_back(scaling_case("bunny_scan", scan, 1500, limit));
  }
  if (scaling_only) {
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  // 4k: a UV sphere of 3962 vertices; 10k: a torus of 10240 vertices.
  if (!cracks_only) {
    out["cases"].push_back(run_case("sphere_4k", make_uv_sphere(1.f, 90, 45), quick ? 200 : 1000, 200));
    out["cases"].push_back(run_case("torus_10k", make_torus(1.f, 0.35f, 128, 80), 200, 200));
  }
  // Cracks: a torus with a 10k-triangle interface, 100 steps.
  out["cracks"] = crack_case("cracks_torus_10k_triangles", make_torus(1.f, 0.35f, 100, 50), quick ? 50 : 100);
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}
