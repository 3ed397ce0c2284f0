// Growth functions of Sec. 6.4 driving the deformable complex.
#include "formwerk/growth/growth.h"

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "formwerk/core/error.h"
#include "formwerk/growth/options.h"
#include "geometry.h"

namespace formwerk::growth {

namespace {
// The options the faces offer are checked against their schema (growth/options.cpp); these are the rest.
void check_options(const GrowthOptions& o) {
  check_growth_options(o);
  const double ul = norm(o.up);
  if (!(ul > 0) || !std::isfinite(ul)) throw Error("the up direction must be a non-zero vector");
  if (o.sub_iterations < 1 || o.sub_iterations > 50) throw Error("sub-iterations must be in [1, 50]");
}

double diagonal_of(const Mesh& m) { return bounds(m).diagonal(); }

double weibull(double c, double t) { return t <= 0 ? (c < 1 ? 0 : (c == 1 ? 1 : 0)) : c * std::pow(t, c - 1) * std::exp(-std::pow(t, c)); }

ComplexOptions complex_options(const Mesh& model, const GrowthOptions& o) {
  check_options(o);
  check_consistent(model);
  ComplexOptions co;
  // The target edge length: the input's mean, but at least 16 edges along the diagonal (a coarse box
  // is refined, so that it can grow round).
  if (o.edge_length > 0) {
    co.edge_length = o.edge_length;
  } else {
    const double mean = mean_edge_length(model), diag = diagonal_of(model);
    if (mean > 0 && std::isfinite(mean) && diag > 0) co.edge_length = std::min(mean, diag / 16);
  }
  co.split_length = 6 * o.subdivision;
  co.collapse_length = 1.5 * o.subdivision;
  if (o.padding > 0) {
    co.padding = o.padding;
  } else {
    // Enough room for 400 steps at this speed.
    double travel = 0;
    for (int k = 0; k < 400; ++k)
      travel += std::fabs(o.speed) * 0.1 * (o.allometric ? weibull(o.c, o.age_start + o.age_step * k) : 1.0) * (1 + std::fabs(o.eccentricity));
    co.padding = std::clamp(0.2 + 1.2 * travel, 0.3, 3.0);
  }
  return co;
}
}  // namespace

GrowthSimulator::GrowthSimulator(const Mesh& model, const std::vector<Mesh>& obstacles, const GrowthOptions& options)
    : options_(options), complex_(model, obstacles, complex_options(model, options)) {
  options_.up = scale(options_.up, 1.0 / norm(options_.up));
  unit_ = diagonal_of(model) / 10.0;

  magnitude_.assign(complex_.vertex_capacity(), 1.f);
  direction_.assign(complex_.vertex_capacity(), Vec3{0, 0, 0});
  complex_.improve_all();  // TetGen's -Y leaves slivers at the surface
  follow_events();
  if (!complex_.uvs().empty()) {
    std::vector<uint32_t> ids;
    const Mesh start = complex_.interface_mesh(&ids);
    const std::vector<float> local = local_texture_scale(start);
    reference_scale_.assign(complex_.vertex_capacity(), 0.f);
    for (size_t i = 0; i < ids.size(); ++i) reference_scale_[ids[i]] = local[i];
  }
}

double GrowthSimulator::speed_at(double t) const { return options_.allometric ? weibull(options_.c, t) : 1.0; }

void GrowthSimulator::follow_events(bool append) {
  std::vector<ComplexEvent> events = complex_.take_events();
  const size_t n = complex_.vertex_capacity();
  magnitude_.resize(n, 1.f);
  direction_.resize(n, Vec3{0, 0, 0});
  if (!reference_scale_.empty()) reference_scale_.resize(n, 0.f);
  for (const ComplexEvent& e : events)
    if (e.kind == ComplexEvent::kSplit) {
      const float t = e.t;
      magnitude_[e.c] = (1 - t) * magnitude_[e.a] + t * magnitude_[e.b];
      direction_[e.c] = lerp(direction_[e.a], direction_[e.b], t);
      if (!reference_scale_.empty()) {
        const float ra = reference_scale_[e.a], rb = reference_scale_[e.b];
        reference_scale_[e.c] = ra > 0 && rb > 0 ? (1 - t) * ra + t * rb : std::max(ra, rb);
      }
    }
  if (append) last_events_.insert(last_events_.end(), events.begin(), events.end());
  else last_events_.swap(events);
}

void GrowthSimulator::attach_splitter() {
  if (!cracks_) return;
  cracks_->set_edge_splitter([this](uint32_t a, uint32_t b, double t, uint32_t* id) {
    const uint32_t m = complex_.split_interface_edge(a, b, t);
    if (m == UINT32_MAX) return false;
    *id = m;
    return true;
  });
}

void GrowthSimulator::enable_cracks(const CrackOptions& options, const CrackCoupling& coupling) {
  set_crack_coupling(coupling);
  std::vector<uint32_t> ids;
  const Mesh m = complex_.interface_mesh(&ids);
  cracks_ = std::make_unique<CrackSimulator>(m, options, ids);
  attach_splitter();
}

void GrowthSimulator::disable_cracks() {
  if (!cracks_) return;
  for (uint32_t id : cracks_->crack_vertex_ids()) complex_.unlock(id);
  cracks_.reset();
}

void GrowthSimulator::set_crack_coupling(const CrackCoupling& c) {
  if (!(c.gain >= 0 && c.gain <= 1000)) throw Error("cracks: the growth stress gain must be in [0, 1000]");
  if (!(c.curvature >= 0 && c.curvature <= 1000)) throw Error("cracks: the curvature weight must be in [0, 1000]");
  if (c.iterations < 0 || c.iterations > 100) throw Error("cracks: crack iterations per step must be in [0, 100]");
  coupling_ = c;
}

CrackStats GrowthSimulator::crack_iterations(int count) {
  if (!cracks_) throw Error("cracks: cracking is not enabled");
  if (count < 1 || count > 100000) throw Error("cracks: iterations must be in [1, 100000]");
  attach_splitter();
  CrackStats st;
  for (int i = 0; i < count; ++i) st = cracks_->iterate();
  for (uint32_t id : cracks_->take_new_crack_vertex_ids()) complex_.lock(id);
  follow_events(true);
  return st;
}

CrackSimulator* GrowthSimulator::cracks() {
  attach_splitter();  // the simulator may have moved
  return cracks_.get();
}

Mesh GrowthSimulator::cracked_surface(const CrackGeometryOptions& geometry, std::vector<float>* magnification,
                                      std::vector<float>* crack_depth) const {
  std::vector<uint32_t> ids;
  std::vector<float> mag;
  Mesh m = surface(&ids, &mag);
  if (!cracks_) {
    if (magnification) *magnification = mag;
    if (crack_depth) crack_depth->assign(m.vertex_count(), 0.f);
    return m;
  }
  std::unordered_map<uint32_t, uint32_t> index;
  index.reserve(ids.size() * 2);
  for (uint32_t i = 0; i < ids.size(); ++i) index[ids[i]] = i;
  std::vector<std::array<uint32_t, 2>> edges;
  for (const auto& e : cracks_->crack_edge_ids()) {
    auto a = index.find(e[0]), b = index.find(e[1]);
    if (a != index.end() && b != index.end()) edges.push_back({a->second, b->second});
  }
  std::vector<float> mag_out;
  const bool carry = !mag.empty();
  Mesh out = crack_geometry(m, edges, geometry, crack_depth, carry ? &mag : nullptr, carry ? &mag_out : nullptr);
  if (magnification) *magnification = std::move(mag_out);
  return out;
}

std::vector<std::vector<Vec3>> GrowthSimulator::crack_lines() const {
  std::vector<std::vector<Vec3>> out;
  if (!cracks_) return out;
  const Mesh m = cracks_->surface();
  for (const auto& line : crack_polylines(cracks_->crack_edges())) {
    std::vector<Vec3> pts;
    for (uint32_t v : line) pts.push_back({m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]});
    out.push_back(std::move(pts));
  }
  return out;
}

void GrowthSimulator::paint(const GrowthBrush& b) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(b.center[size_t(k)]) || !std::isfinite(b.direction[size_t(k)])) throw Error("brush: centre and direction must be finite");
  if (!(b.radius > 0) || !std::isfinite(b.radius)) throw Error("brush: radius must be a positive number");
  if (!(b.magnitude >= 0 && b.magnitude <= 10)) throw Error("brush: magnitude must be in [0, 10]");
  const double dl = norm(b.direction);
  const Vec3 dir = dl > 0 ? scale(b.direction, 1.0 / dl) : Vec3{0, 0, 0};
  const double sigma = b.radius / 2;
  for (uint32_t v : complex_.interface_vertices()) {
    if (!complex_.alive(v)) continue;
    const double d2 = dist2(complex_.position(v), b.center);
    if (d2 > b.radius * b.radius) continue;
    const double g = std::exp(-d2 / (2 * sigma * sigma));
    magnitude_[v] += float(g * (b.magnitude - magnitude_[v]));
    if (dl > 0) direction_[v] = add(direction_[v], scale(sub(dir, direction_[v]), g));
  }
}

void GrowthSimulator::clear_field() {
  std::fill(magnitude_.begin(), magnitude_.end(), 1.f);
  std::fill(direction_.begin(), direction_.end(), Vec3{0, 0, 0});
}

StepStats GrowthSimulator::step(bool full_stats) {
  const auto t0 = std::chrono::steady_clock::now();
  const double s = speed_at(age());
  const double base = options_.speed * unit_ * s * (options_.reverse ? -1 : 1);
  const bool need_laplacian = (options_.reverse && options_.curvature > 0) || options_.tangential_smoothing > 0;
  complex_.interface_geometry(geometry_, need_laplacian, true);
  const std::vector<Vec3>& normals = geometry_.normals;
  const std::vector<Vec3>& laplacian = geometry_.laplacian;
  displacement_.assign(complex_.vertex_capacity(), Vec3{0, 0, 0});
  // Once the Weibull speed has died down (below a billionth of an edge length a step) nothing moves:
  // the tangential smoothing alone would only shift the surface within itself, at a step's full cost.
  const bool still = std::fabs(base) < 1e-9 * complex_.edge_length();
  for (uint32_t v : complex_.interface_vertices()) {
    if (still) break;
    if (!complex_.alive(v) || complex_.is_frozen(v)) continue;
    const Vec3& n = normals[v];
    Vec3 d = n;
    const double w = norm(direction_[v]);
    if (w > 0) {
      d = add(scale(n, 1 - std::min(w, 1.0)), direction_[v]);
      const double l = norm(d);
      d = l > 0 ? scale(d, 1 / l) : n;
    }
    const double se = base * (1 + options_.eccentricity * dot(n, options_.up)) * magnitude_[v];
    displacement_[v] = scale(d, se);
    if (options_.reverse && options_.curvature > 0) add_to(displacement_[v], scale(laplacian[v], options_.curvature));
    if (options_.tangential_smoothing > 0) {
      const Vec3& l = laplacian[v];
      add_to(displacement_[v], scale(sub(l, scale(n, dot(l, n))), options_.tangential_smoothing));
    }
  }
  StepStats st;
  complex_.set_volume_sign(base > 0 ? 1 : (base < 0 ? -1 : 0));
  st.deform = complex_.deform(displacement_, &geometry_, options_.sub_iterations);
  ++steps_;
  follow_events();
  const auto t1 = std::chrono::steady_clock::now();
  st.ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  if (cracks_) {
    attach_splitter();
    st.cracks = true;
    // The crack model follows the complex's events in place; every 16th step (and whenever an event
    // does not fit) it is rebuilt from the interface instead, which also checks that nothing was lost.
    const bool followed = steps_ % 16 != 0 &&
                          cracks_->follow_events(last_events_, [this](uint32_t id) { return complex_.position(id); }, coupling_, &st.transfer);
    if (!followed) {
      std::vector<uint32_t> ids;
      const Mesh m = complex_.interface_mesh(&ids);
      st.transfer = cracks_->update_surface(m, ids, last_events_, coupling_);
      st.transfer.rebuilt = true;
    }
    for (int i = 0; i < coupling_.iterations; ++i) st.crack = cracks_->iterate();
    if (coupling_.iterations == 0) st.crack = cracks_->stats();
    for (uint32_t id : cracks_->take_new_crack_vertex_ids()) complex_.lock(id);
    follow_events(true);  // the crack model's splits
    st.crack_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  }
  st.step = steps_;
  st.speed = base;
  if (full_stats) add_counts(st);
  return st;
}

void GrowthSimulator::add_counts(StepStats& st) const {
  const ComplexStats cs = complex_.stats();
  st.interface_vertices = cs.interface_vertices;
  st.interface_triangles = cs.interface_triangles;
  st.tets = cs.tets;
  st.frozen_vertices = cs.frozen_vertices;
  st.components = cs.components;
  st.min_tet_quality = cs.min_tet_quality;
  st.min_interface_angle_deg = cs.min_interface_angle_deg;
  st.volume = cs.wood_volume;
  st.inverted_tets = cs.inverted_tets;
  st.tet_quality_percentiles = cs.tet_quality_percentiles;
  st.interface_angle_percentiles_deg = cs.interface_angle_percentiles_deg;
  st.tets_near_floor = cs.tets_near_floor;
}

StepStats GrowthSimulator::current_stats() const {
  StepStats st;
  st.step = steps_;
  add_counts(st);
  if (cracks_) {
    st.cracks = true;
    st.crack = cracks_->stats();
  }
  return st;
}

Mesh GrowthSimulator::surface(std::vector<uint32_t>* vertex_ids, std::vector<float>* magnification) const {
  std::vector<uint32_t> ids;
  Mesh m = complex_.interface_mesh(&ids);
  m.normals = compute_vertex_normals(m);
  if (magnification) {
    magnification->clear();
    if (!reference_scale_.empty()) {
      const std::vector<float> local = local_texture_scale(m);
      magnification->assign(ids.size(), 1.f);
      for (size_t i = 0; i < ids.size(); ++i) {
        const float ref = reference_scale_[ids[i]];
        if (ref > 0 && local[i] > 0) (*magnification)[i] = local[i] / ref;
      }
    }
  }
  if (vertex_ids) vertex_ids->swap(ids);
  return m;
}

GrowResult grow(const Mesh& model, const std::vector<Mesh>& obstacles, const GrowthOptions& options, const GrowRun& run) {
  growth_run_schema().check("steps", run.steps);
  if (run.rings_every < 0) throw Error("rings-every must be >= 0");
  GrowthSimulator sim(model, obstacles, options);
  for (const GrowthBrush& b : run.field) sim.paint(b);
  if (run.frames_every < 0) throw Error("frames-every must be >= 0");
  if (run.cracks) {
    sim.enable_cracks(run.crack, run.coupling);
    sim.cracks()->apply_pattern(run.pattern);
    sim.cracks()->apply_strokes(run.strokes);
  }
  GrowResult r;
  if (run.rings_every > 0) r.rings.push_back(sim.surface());
  std::vector<float> mag;
  auto frame = [&](int step) {
    const Mesh m = run.cracks ? sim.cracked_surface(run.crack_geometry, &mag) : sim.surface(nullptr, &mag);
    run.on_frame(step, m, mag);
  };
  if (run.frames_every > 0 && run.on_frame) frame(0);
  if (run.on_step) run.on_step(sim.current_stats());
  for (int k = 0; k < run.steps; ++k) {
    if (run.progress && !run.progress(k, run.steps)) throw Cancelled();
    r.steps.push_back(sim.step(true));
    if (run.check_invariants) {
      InvariantReport rep = sim.complex().check();
      if (!rep.ok) throw Error("invariant violated after step " + std::to_string(k + 1) + ": " + rep.message);
    }
    if (run.on_step) run.on_step(r.steps.back());
    if (run.rings_every > 0 && (k + 1) % run.rings_every == 0) r.rings.push_back(sim.surface());
    if (run.frames_every > 0 && run.on_frame && (k + 1) % run.frames_every == 0) frame(k + 1);
    if (k + 1 < run.steps && run.stop && run.stop()) {
      r.stopped = true;
      break;
    }
  }
  if (run.progress) run.progress(int(r.steps.size()), run.steps);
  if (run.cracks) {
    r.surface = sim.cracked_surface(run.crack_geometry, &r.magnification);
    r.crack_lines = sim.crack_lines();
  } else {
    r.surface = sim.surface(nullptr, &r.magnification);
  }
  return r;
}

namespace {
// World and UV areas of triangle t.
std::pair<double, double> areas(const Mesh& m, size_t t) {
  const uint32_t* i = &m.triangles[3 * t];
  const Vec3 a{m.positions[3 * i[0]], m.positions[3 * i[0] + 1], m.positions[3 * i[0] + 2]};
  const Vec3 b{m.positions[3 * i[1]], m.positions[3 * i[1] + 1], m.positions[3 * i[1] + 2]};
  const Vec3 c{m.positions[3 * i[2]], m.positions[3 * i[2] + 1], m.positions[3 * i[2] + 2]};
  const double world = 0.5 * norm(cross(sub(b, a), sub(c, a)));
  const double u1 = double(m.uvs[2 * i[1]]) - m.uvs[2 * i[0]], v1 = double(m.uvs[2 * i[1] + 1]) - m.uvs[2 * i[0] + 1];
  const double u2 = double(m.uvs[2 * i[2]]) - m.uvs[2 * i[0]], v2 = double(m.uvs[2 * i[2] + 1]) - m.uvs[2 * i[0] + 1];
  return {world, 0.5 * std::fabs(u1 * v2 - u2 * v1)};
}
}  // namespace

std::vector<float> local_texture_scale(const Mesh& m) {
  std::vector<float> out(m.vertex_count(), 0.f);
  if (m.uvs.size() != 2 * m.vertex_count()) return out;
  std::vector<double> world(m.vertex_count(), 0), uv(m.vertex_count(), 0);
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const auto [w, u] = areas(m, t);
    for (int k = 0; k < 3; ++k) {
      world[m.triangles[3 * t + size_t(k)]] += w;
      uv[m.triangles[3 * t + size_t(k)]] += u;
    }
  }
  for (size_t v = 0; v < out.size(); ++v)
    if (uv[v] > 0 && world[v] > 0) out[v] = float(std::sqrt(world[v] / uv[v]));
  return out;
}

std::string step_stats_json(const StepStats& s) {
  nlohmann::ordered_json e;
  e["step"] = s.step;
  e["interface_vertices"] = s.interface_vertices;
  e["interface_triangles"] = s.interface_triangles;
  e["tets"] = s.tets;
  e["min_tet_quality"] = s.min_tet_quality;
  e["min_interface_angle_deg"] = s.min_interface_angle_deg;
  e["tet_quality_p1"] = s.tet_quality_percentiles[0];
  e["tet_quality_p5"] = s.tet_quality_percentiles[1];
  e["tet_quality_median"] = s.tet_quality_percentiles[2];
  e["tets_near_quality_floor"] = s.tets_near_floor;
  e["interface_angle_p1_deg"] = s.interface_angle_percentiles_deg[0];
  e["interface_angle_p5_deg"] = s.interface_angle_percentiles_deg[1];
  e["interface_angle_median_deg"] = s.interface_angle_percentiles_deg[2];
  e["inverted_tets"] = s.inverted_tets;
  e["volume"] = s.volume;
  e["frozen_vertices"] = s.frozen_vertices;
  e["components"] = s.components;
  e["speed"] = s.speed;
  e["ms"] = s.ms;
  e["moved"] = s.deform.moved;
  e["blocked"] = s.deform.blocked;
  e["frozen_now"] = s.deform.frozen;
  e["flips"] = s.deform.flips;
  e["edge_removals"] = s.deform.edge_removals;
  e["multi_face_removals"] = s.deform.multi_face_removals;
  e["splits"] = s.deform.splits;
  e["collapses"] = s.deform.collapses;
  e["motion_ms"] = s.deform.motion_ms;
  e["remesh_ms"] = s.deform.remesh_ms;
  e["improve_ms"] = s.deform.improve_ms;
  if (s.cracks) {
    e["crack_ms"] = s.crack_ms;
    e["crack_edges"] = s.crack.crack_edges;
    e["crack_components"] = s.crack.crack_components;
    e["crack_length"] = s.crack.crack_length;
    e["max_stress"] = s.crack.max_stress;
    e["total_stress"] = s.crack.total_stress;
    e["new_crack_edges"] = s.crack.new_edges;
    e["crack_edges_lost"] = s.transfer.edges_lost;
    e["crack_surface_rebuilt"] = s.transfer.rebuilt;
    e["crack_length_carried"] = s.transfer.length_before > 0 ? s.transfer.length_carried / s.transfer.length_before : 1.0;
  }
  return e.dump();
}

}  // namespace formwerk::growth
