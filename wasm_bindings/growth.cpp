// Embind registration of the growth module (thesis chapter 6): a simulator kept between steps,
// with bark cracks (Sec. 6.5).
#include <cmath>

#include <nlohmann/json.hpp>

#include "common.h"
#include "formwerk/growth/options.h"

using namespace emscripten;

namespace formwerk::bindings {
namespace {

// Cambial growth (thesis Sec. 6.3-6.4): a simulator kept between steps.
class GrowthHandle {
 public:
  GrowthHandle(const Mesh& model, const std::vector<Mesh>& obstacles, const growth::GrowthOptions& o)
      : sim_(model, obstacles, o) {}
  // Runs `count` steps; returns the last step's stats as JSON ({"step", "interface_vertices", ...}).
  std::string step(int count) {
    return guarded([&] {
      growth::growth_run_schema().check("steps", count);
      std::vector<growth::StepStats> st;
      for (int k = 0; k < count; ++k) st.push_back(sim_.step(k + 1 == count));
      nlohmann::ordered_json e = nlohmann::ordered_json::parse(growth::step_stats_json(st.back()));
      double ms = 0;
      for (const auto& s : st) ms += s.ms;
      e["ms_total"] = ms;
      e["age"] = sim_.age();
      return e.dump();
    });
  }
  MeshHandle* surface() {
    return guarded([&] { return new MeshHandle(sim_.surface(&ids_, &magnification_)); });
  }
  // Texture magnification per vertex of the last surface() (empty without UVs; Sec. 6.4.6).
  val magnification() { return val(typed_memory_view(magnification_.size(), magnification_.data())); }
  MeshHandle* obstacles() {
    return guarded([&] { return new MeshHandle(sim_.complex().obstacle_mesh()); });
  }
  // Brush {center: [x,y,z], radius, magnitude, direction?: [x,y,z]} (Sec. 6.4.4).
  void paint(const std::string& brush_json) {
    guarded([&] {
      const nlohmann::json j = nlohmann::json::parse(brush_json, nullptr, false);
      if (j.is_discarded() || !j.is_object()) throw Error("a brush must be an object {center, radius, magnitude?, direction?}");
      growth::GrowthBrush b;
      auto vec = [&](const char* key, growth::Vec3 fallback) {
        if (!j.contains(key) || j[key].is_null()) return fallback;
        const auto& x = j[key];
        if (!x.is_array() || x.size() != 3) throw Error(std::string("brush '") + key + "' must be [x, y, z]");
        return growth::Vec3{x[0].get<double>(), x[1].get<double>(), x[2].get<double>()};
      };
      b.center = vec("center", b.center);
      b.direction = vec("direction", b.direction);
      for (const char* key : {"radius", "magnitude"})
        if (j.contains(key) && !j[key].is_number()) throw Error(std::string("brush '") + key + "' must be a number");
      b.radius = j.value("radius", 0.0);
      b.magnitude = j.value("magnitude", 1.0);
      sim_.paint(b);
      return 0;
    });
  }
  void clear_field() { sim_.clear_field(); }
  // Per vertex of the last surface(): position and painted growth vector (direction x magnitude,
  // the normal where nothing was painted), 6 floats each.
  val field_vectors() {
    const Mesh m = sim_.surface(&ids_, &magnification_);
    vectors_.resize(6 * ids_.size());
    for (size_t i = 0; i < ids_.size(); ++i) {
      const uint32_t v = ids_[i];
      const auto& d = sim_.field_direction()[v];
      const float mag = sim_.field_magnitude()[v];
      float n[3] = {m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]};
      const double w = std::min(1.0, std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
      float dir[3];
      double len = 0;
      for (int k = 0; k < 3; ++k) {
        dir[k] = float((1 - w) * n[k] + d[size_t(k)]);
        len += double(dir[k]) * dir[k];
      }
      len = len > 0 ? std::sqrt(len) : 1;
      for (int k = 0; k < 3; ++k) {
        vectors_[6 * i + size_t(k)] = m.positions[3 * i + size_t(k)];
        vectors_[6 * i + 3 + size_t(k)] = float(dir[k] / len * mag);
      }
    }
    return val(typed_memory_view(vectors_.size(), vectors_.data()));
  }
  std::string stats() const {
    return guarded([&] {
      const growth::ComplexStats c = sim_.complex().stats();
      nlohmann::json j;
      j["step"] = sim_.steps_done();
      j["age"] = sim_.age();
      j["interface_vertices"] = c.interface_vertices;
      j["interface_triangles"] = c.interface_triangles;
      j["tets"] = c.tets;
      j["frozen_vertices"] = c.frozen_vertices;
      j["min_tet_quality"] = c.min_tet_quality;
      j["min_interface_angle_deg"] = c.min_interface_angle_deg;
      j["volume"] = c.wood_volume;
      j["components"] = c.components;
      j["inverted_tets"] = c.inverted_tets;
      j["edge_length"] = sim_.complex().edge_length();
      return j.dump();
    });
  }
  std::string check() const {
    return guarded([&] {
      const growth::InvariantReport r = sim_.complex().check();
      nlohmann::json j;
      j["ok"] = r.ok;
      j["message"] = r.message;
      j["inverted_tets"] = r.inverted_tets;
      return j.dump();
    });
  }
  // Bark cracking (Sec. 6.5). Options {threshold, cpi, rpi, tipStress, snapAngle (radians), pattern:
  // "none"|"vertical"|"horizontal"|"mixed", patternStress, patternSeed, gain, mapping: "normal"|"strain"|
  // "tension", curvature, iterations}; the pattern is applied once, to the current surface.
  void enable_cracks(const std::string& options_json) {
    guarded([&] {
      const growth::CrackSettings c = growth::crack_settings(options(growth::crack_schema(), options_json));
      if (sim_.cracks_enabled()) {
        sim_.cracks()->set_options(c.options);
        sim_.set_crack_coupling(c.coupling);
      } else {
        sim_.enable_cracks(c.options, c.coupling);
      }
      sim_.cracks()->apply_pattern(c.pattern);
      return 0;
    });
  }
  void disable_cracks() { sim_.disable_cracks(); }
  bool cracks_enabled() const { return sim_.cracks_enabled(); }
  // Stress strokes [{points: [[x,y,z], ...], radius, stress}] (Fig. 6.12).
  void crack_strokes(const std::string& strokes_json) {
    guarded([&] {
      if (!sim_.cracks_enabled()) throw Error("cracks: enable cracking first");
      const std::vector<growth::StressStroke> strokes = growth::stress_strokes_from_json(strokes_json);
      sim_.cracks()->apply_strokes(strokes);
      return 0;
    });
  }
  // The crack model's stats now (without iterating).
  std::string crack_stats() const {
    return guarded([&] {
      if (!sim_.cracks_enabled()) throw Error("cracks: cracking is not enabled");
      return crack_json(sim_.cracks()->stats());
    });
  }
  // Crack iterations without growth; returns their stats as JSON.
  std::string crack(int count) {
    return guarded([&] { return crack_json(sim_.crack_iterations(count)); });
  }
  static std::string crack_json(const growth::CrackStats& st) { return growth::crack_stats_json(st); }
  // The surface with the cracks displaced into it ({width, depth, noise, refineLevels, seed,
  // checkIntersections}); magnification() and crackDepth() then refer to its vertices.
  MeshHandle* cracked_surface(const std::string& options_json) {
    return guarded([&] {
      const growth::CrackGeometryOptions g = growth::crack_geometry_options(options(growth::crack_geometry_schema(), options_json));
      return new MeshHandle(sim_.cracked_surface(g, &magnification_, &crack_depth_));
    });
  }
  val crack_depth() { return val(typed_memory_view(crack_depth_.size(), crack_depth_.data())); }
  // The cracks as line segments on the undisplaced surface, 6 floats per segment.
  val crack_lines() {
    lines_.clear();
    for (const auto& l : sim_.crack_lines())
      for (size_t i = 1; i < l.size(); ++i)
        for (const auto* p : {&l[i - 1], &l[i]})
          for (int k = 0; k < 3; ++k) lines_.push_back(float((*p)[size_t(k)]));
    return val(typed_memory_view(lines_.size(), lines_.data()));
  }

 private:
  growth::GrowthSimulator sim_;
  std::vector<uint32_t> ids_;
  std::vector<float> magnification_;
  std::vector<float> vectors_;
  std::vector<float> crack_depth_;
  std::vector<float> lines_;
};

GrowthHandle* growth_session(const MeshHandle& m, val obstacles, const std::string& options_json) {
  return guarded([&] {
    const growth::GrowthOptions o = growth::growth_options(options(growth::growth_schema(), options_json));
    return new GrowthHandle(m.mesh(), meshes_of(obstacles), o);
  });
}

}  // namespace
}  // namespace formwerk::bindings

EMSCRIPTEN_BINDINGS(formwerk_growth) {
  using namespace formwerk::bindings;
  class_<GrowthHandle>("GrowthSession")
      .function("step", &GrowthHandle::step)
      .function("surface", &GrowthHandle::surface, allow_raw_pointers())
      .function("magnification", &GrowthHandle::magnification)
      .function("obstacles", &GrowthHandle::obstacles, allow_raw_pointers())
      .function("paint", &GrowthHandle::paint)
      .function("clearField", &GrowthHandle::clear_field)
      .function("fieldVectors", &GrowthHandle::field_vectors)
      .function("stats", &GrowthHandle::stats)
      .function("check", &GrowthHandle::check)
      .function("enableCracks", &GrowthHandle::enable_cracks)
      .function("disableCracks", &GrowthHandle::disable_cracks)
      .function("cracksEnabled", &GrowthHandle::cracks_enabled)
      .function("crackStrokes", &GrowthHandle::crack_strokes)
      .function("crack", &GrowthHandle::crack)
      .function("crackStats", &GrowthHandle::crack_stats)
      .function("crackedSurface", &GrowthHandle::cracked_surface, allow_raw_pointers())
      .function("crackDepth", &GrowthHandle::crack_depth)
      .function("crackLines", &GrowthHandle::crack_lines);
  function("growthSession", &growth_session, allow_raw_pointers());
}
