// Embind registration of the Formwerk core. Thin by design: raw calls and a mesh handle; the JS
// wrapper (formwerk.js) adds defaults, copies results out of the heap and owns lifetimes.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <chrono>
#include <memory>
#include <string>

#include "formwerk/core/describe.h"
#include "formwerk/core/error.h"
#include "formwerk/core/io.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/tetrahedralize.h"
#include "formwerk/gestalt/abstraction.h"
#include "formwerk/gestalt/grouping.h"
#include "formwerk/gestalt/sketch.h"
#include "formwerk/growth/growth.h"
#include "formwerk/core/zip.h"
#include "formwerk/core/parallel.h"
#include "formwerk/lod/billboard_cloud.h"
#include "formwerk/lod/evaluation.h"
#include "formwerk/stylize/repetition.h"
#include "formwerk/stylize/stylizer.h"

#include <nlohmann/json.hpp>

using namespace emscripten;

namespace {

// C++ exceptions reach JS as bare pointers; every entry point turns them into a JS Error instead.
[[noreturn]] void throw_js_error(const std::string& message) {
  val::global("Error").new_(val(message)).throw_();
}

template <typename F>
auto guarded(F&& f) -> decltype(f()) {
  std::string message;
  try {
    return f();
  } catch (const formwerk::Error& e) {
    message = e.what();
  } catch (const std::bad_alloc&) {
    message = "out of memory (the model is too large for the browser)";
  } catch (const std::exception& e) {
    message = std::string("internal error: ") + e.what();
  }
  throw_js_error(message);
}

class MeshHandle {
 public:
  explicit MeshHandle(formwerk::Mesh m, formwerk::ReadReport source = {})
      : mesh_(std::move(m)), source_(std::move(source)) {}

  // The tree analysis of the LoD module, made on the first buildLod and shared by later levels
  // (the mesh of a handle never changes).
  formwerk::lod::BillboardCloudBuilder& lod_builder() {
    if (!lod_builder_) lod_builder_ = std::make_unique<formwerk::lod::BillboardCloudBuilder>(mesh_);
    return *lod_builder_;
  }

  std::string info() const {
    return guarded([&] { return formwerk::mesh_info_json(mesh_, -1, &source_); });
  }
  size_t vertex_count() const { return mesh_.vertex_count(); }
  size_t triangle_count() const { return mesh_.triangle_count(); }

  // Views into memory owned by this handle; valid until the next call into the module.
  val positions() const { return val(typed_memory_view(mesh_.positions.size(), mesh_.positions.data())); }
  val triangles() const { return val(typed_memory_view(mesh_.triangles.size(), mesh_.triangles.data())); }
  val normals() {
    if (mesh_.normals.empty()) scratch_normals_ = formwerk::compute_vertex_normals(mesh_);
    const auto& n = mesh_.normals.empty() ? scratch_normals_ : mesh_.normals;
    return val(typed_memory_view(n.size(), n.data()));
  }
  val uvs() const { return val(typed_memory_view(mesh_.uvs.size(), mesh_.uvs.data())); }
  val element_ids() {
    if (mesh_.element_ids.empty()) scratch_ids_.assign(mesh_.triangle_count(), 0);
    const auto& e = mesh_.element_ids.empty() ? scratch_ids_ : mesh_.element_ids;
    return val(typed_memory_view(e.size(), e.data()));
  }
  val material_ids() {
    if (mesh_.material_ids.empty()) scratch_mat_.assign(mesh_.triangle_count(), 0);
    const auto& m = mesh_.material_ids.empty() ? scratch_mat_ : mesh_.material_ids;
    return val(typed_memory_view(m.size(), m.data()));
  }
  size_t element_count() const { return mesh_.element_count(); }
  std::string element_name(size_t i) const {
    return i < mesh_.element_names.size() ? mesh_.element_names[i] : (i == 0 ? "mesh" : "");
  }
  std::string materials_json() const {
    return guarded([&] { return formwerk::materials_json(mesh_); });
  }
  size_t texture_count() const { return mesh_.textures.size(); }
  int texture_width(size_t i) const { return i < mesh_.textures.size() ? mesh_.textures[i].width : 0; }
  int texture_height(size_t i) const { return i < mesh_.textures.size() ? mesh_.textures[i].height : 0; }
  val texture_rgba(size_t i) const {
    static const std::vector<uint8_t> none;
    const auto& t = i < mesh_.textures.size() ? mesh_.textures[i].rgba : none;
    return val(typed_memory_view(t.size(), t.data()));
  }

  val to_glb() {
    guarded([&] {
      scratch_bytes_ = formwerk::write_mesh(mesh_, formwerk::MeshFormat::glb);
      return 0;
    });
    return val(typed_memory_view(scratch_bytes_.size(), scratch_bytes_.data()));
  }
  // A new handle: this mesh's vertices with the given index buffer (a Uint32Array).
  MeshHandle* with_triangles(const val& indices) const {
    const std::vector<uint32_t> t = convertJSArrayToNumberVector<uint32_t>(indices);
    return guarded([&] { return new MeshHandle(formwerk::with_triangles(mesh_, t)); });
  }
  val to_format(const std::string& filename) {
    guarded([&] {
      scratch_bytes_ = formwerk::write_mesh(mesh_, formwerk::format_from_filename(filename));
      return 0;
    });
    return val(typed_memory_view(scratch_bytes_.size(), scratch_bytes_.data()));
  }

  const formwerk::Mesh& mesh() const { return mesh_; }

 private:
  formwerk::Mesh mesh_;
  formwerk::ReadReport source_;  // where each element came from in the file, the reader's warnings
  std::unique_ptr<formwerk::lod::BillboardCloudBuilder> lod_builder_;
  std::vector<float> scratch_normals_;
  std::vector<uint32_t> scratch_ids_, scratch_mat_;
  std::vector<uint8_t> scratch_bytes_;
};

// Bytes arrive as std::string: Embind copies a Uint8Array or ArrayBuffer straight into it.
// `elements` is "node", "primitive" or "component"; `files` an object of the files that came with
// the model ({"Duck0.bin": Uint8Array, ...}), which its references resolve among.
MeshHandle* load_mesh(const std::string& bytes, const std::string& filename, const std::string& elements, val files) {
  return guarded([&] {
    formwerk::ReadOptions o;
    o.elements = formwerk::element_mode_from_name(elements);
    if (!files.isUndefined() && !files.isNull()) {
      const val names = val::global("Object").call<val>("keys", files);
      const size_t n = names["length"].as<size_t>();
      for (size_t i = 0; i < n; ++i) {
        const std::string name = names[i].as<std::string>();
        const std::string data = files[name].as<std::string>();
        o.side_files[name] = std::vector<uint8_t>(data.begin(), data.end());
      }
    }
    formwerk::ReadReport source;
    formwerk::Mesh m = formwerk::read_mesh(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), filename, o, &source);
    return new MeshHandle(std::move(m), std::move(source));
  });
}

MeshHandle* make_sample(const std::string& name) {
  return guarded([&] { return new MeshHandle(formwerk::make_sample(name)); });
}

std::string sample_names() {
  std::string s;
  for (const auto& n : formwerk::sample_names()) s += (s.empty() ? "" : ",") + n;
  return s;
}

class TetResultHandle {
 public:
  TetResultHandle(std::string stats, std::unique_ptr<MeshHandle> boundary)
      : stats_(std::move(stats)), boundary_(std::move(boundary)) {}
  std::string stats() const { return stats_; }
  // Hands the boundary surface to JS (which must delete() it); null after the first call.
  MeshHandle* take_boundary() { return boundary_.release(); }

 private:
  std::string stats_;
  std::unique_ptr<MeshHandle> boundary_;
};

TetResultHandle* tetrahedralize(const MeshHandle& m, double quality, double max_volume) {
  return guarded([&] {
    formwerk::TetrahedralizeOptions o;
    o.quality = quality;
    o.max_volume = max_volume;
    formwerk::TetMesh t = formwerk::tetrahedralize(m.mesh(), o);
    return new TetResultHandle(formwerk::tet_stats_json(t, -1), std::make_unique<MeshHandle>(formwerk::boundary_mesh(t)));
  });
}

// Options arrive as a JSON object string so that the JS wrapper owns defaults and names.
nlohmann::json parse_options(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text.empty() ? "{}" : text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw formwerk::Error("options must be a JSON object");
  return j;
}
template <typename T>
T option(const nlohmann::json& j, const char* key, T fallback) {
  if (!j.contains(key) || j[key].is_null()) return fallback;
  try {
    return j[key].get<T>();
  } catch (const std::exception&) {
    throw formwerk::Error(std::string("option '") + key + "' has the wrong type");
  }
}

class LodResultHandle {
 public:
  LodResultHandle(std::string stats, std::unique_ptr<MeshHandle> mesh) : stats_(std::move(stats)), mesh_(std::move(mesh)) {}
  std::string stats() const { return stats_; }
  MeshHandle* take_mesh() { return mesh_.release(); }

 private:
  std::string stats_;
  std::unique_ptr<MeshHandle> mesh_;
};

LodResultHandle* build_lod(MeshHandle& m, const std::string& options_json) {
  return guarded([&] {
    const nlohmann::json j = parse_options(options_json);
    formwerk::lod::LodOptions o;
    o.epsilon = option(j, "epsilon", o.epsilon);
    o.quality_threshold = option(j, "threshold", o.quality_threshold);
    o.triangle_budget = option<size_t>(j, "budget", 0);
    o.occlusion = option(j, "occlusion", o.occlusion);
    o.wood_error = option(j, "woodError", o.wood_error);
    o.influence_radius = option(j, "influenceRadius", o.influence_radius);
    o.atlas_texels = option<size_t>(j, "atlasTexels", o.atlas_texels);
    formwerk::lod::LodResult r = m.lod_builder().build(o);
    return new LodResultHandle(formwerk::lod::lod_stats_json(r.stats, -1), std::make_unique<MeshHandle>(std::move(r.mesh)));
  });
}

std::string evaluate_lod(const MeshHandle& reference, const MeshHandle& test, const std::string& options_json) {
  return guarded([&] {
    const nlohmann::json j = parse_options(options_json);
    formwerk::lod::SilhouetteOptions o;
    const std::string mode = option<std::string>(j, "mode", "alpha");
    if (mode != "alpha" && mode != "poly") throw formwerk::Error("mode must be 'alpha' or 'poly'");
    o.mode = mode == "alpha" ? formwerk::lod::ReferenceMode::alpha : formwerk::lod::ReferenceMode::polygons;
    o.resolution = option(j, "resolution", 256);
    o.max_views = option<size_t>(j, "views", 40);
    o.upper_hemisphere = option(j, "hemisphere", false);
    o.coverage_resolution = option(j, "coverageResolution", 64);
    return formwerk::lod::report_json(formwerk::lod::evaluate_silhouettes(reference.mesh(), test.mesh(), o), true, -1);
  });
}

formwerk::gestalt::GroupingOptions grouping_options(const nlohmann::json& j) {
  formwerk::gestalt::GroupingOptions o;
  o.proximity.neighbours = option(j, "neighbours", o.proximity.neighbours);
  o.restarts = option(j, "restarts", o.restarts);
  o.candidates.similarity_threshold = option(j, "similarity", o.candidates.similarity_threshold);
  o.use_visibility = option(j, "visibility", o.use_visibility);
  o.visibility.views = option(j, "views", o.visibility.views);
  if (j.contains("direction") && !j["direction"].is_null()) {
    const auto d = j["direction"].get<std::vector<double>>();
    if (d.size() != 3) throw formwerk::Error("direction needs 3 numbers");
    o.preferred_direction = {d[0], d[1], d[2]};
  }
  if (j.contains("view") && !j["view"].is_null()) {  // view-dependent: a camera object
    o.visibility.cameras = {formwerk::gestalt::parse_camera(j["view"].dump(), j["view"].value("aspect", 1.0))};
    o.use_visibility = true;
  }
  return o;
}

// Gestalt grouping of a mesh's elements: the JSON of `formwerk gestalt`.
std::string group_elements(const MeshHandle& m, const std::string& options_json) {
  return guarded([&] {
    const nlohmann::json j = parse_options(options_json);
    const formwerk::gestalt::GroupingResult r = formwerk::gestalt::group_elements(m.mesh(), grouping_options(j));
    std::string json = formwerk::gestalt::grouping_json(r, -1);
    if (option(j, "triangleGroups", false)) {
      const std::vector<int32_t> tg = formwerk::gestalt::triangle_groups(r, m.mesh().triangle_count());
      json.pop_back();  // the closing brace
      json += ",\"triangle_groups\":" + nlohmann::json(tg).dump() + "}";
    }
    return json;
  });
}

// The alternatives of one sketch: the report JSON and one mesh per alternative (taken by JS).
class SketchResultHandle {
 public:
  std::string report;
  std::vector<std::unique_ptr<MeshHandle>> meshes;
  std::string report_json() const { return report; }
  size_t count() const { return meshes.size(); }
  MeshHandle* take_mesh(size_t i) {
    if (i >= meshes.size() || !meshes[i]) throw_js_error("no such alternative");
    return meshes[i].release();
  }
};

// A grouping kept for the interactions that follow it (sketches), over a copy of the scene.
class GestaltHandle {
 public:
  GestaltHandle(const formwerk::Mesh& scene, const formwerk::gestalt::GroupingOptions& o)
      : scene_(scene), options_(o), result_(formwerk::gestalt::group_elements(scene_, options_)) {}
  std::string json(bool triangle_groups) const {
    return guarded([&] {
      std::string out = formwerk::gestalt::grouping_json(result_, -1);
      if (triangle_groups) {
        const std::vector<int32_t> tg = formwerk::gestalt::triangle_groups(result_, scene_.triangle_count());
        out.pop_back();
        out += ",\"triangle_groups\":" + nlohmann::json(tg).dump() + "}";
      }
      return out;
    });
  }
  // The cut and join tools: edit the kept grouping; returns how many groups were cut / joined.
  size_t cut(const std::string& sketch_json) {
    return guarded([&] { return formwerk::gestalt::cut_groups(result_, formwerk::gestalt::parse_sketch(sketch_json), options_); });
  }
  size_t join(const std::string& sketch_json) {
    return guarded([&] { return formwerk::gestalt::join_lassoed(result_, formwerk::gestalt::parse_sketch(sketch_json), options_).size(); });
  }
  // Automatic abstraction of the elements a lasso encloses (all without one) until the target.
  SketchResultHandle* auto_abstract(const std::string& options_json) const {
    return guarded([&] {
      const nlohmann::json j = parse_options(options_json);
      formwerk::gestalt::AutoAbstractionOptions o;
      o.target_elements = option<size_t>(j, "targetElements", 0);
      o.keep = option(j, "keep", o.keep);
      o.min_feature = option(j, "minFeature", o.min_feature);
      if (j.contains("lasso") && !j["lasso"].is_null()) {
        o.region = formwerk::gestalt::elements_in_lasso(result_.elements, formwerk::gestalt::parse_sketch(j["lasso"].dump()));
        if (o.region.empty()) throw formwerk::Error("the lasso encloses no element");
      }
      if (j.contains("degree")) {  // remove this fraction of the region's elements
        const double degree = j["degree"].get<double>();
        if (!(degree > 0 && degree < 1)) throw formwerk::Error("the degree of abstraction must be in (0, 1)");
        const size_t n = result_.elements.size(), region = o.region.empty() ? n : o.region.size();
        o.target_elements = std::max<size_t>(1, n - size_t(std::lround(degree * double(region))));
      }
      formwerk::gestalt::AutoAbstractionResult r = formwerk::gestalt::auto_abstract(scene_, options_, o, {}, &result_);
      auto* out = new SketchResultHandle;
      nlohmann::json rep = nlohmann::json::parse(formwerk::gestalt::auto_abstraction_json(r, -1));
      rep["region"] = o.region.size();
      out->report = rep.dump();
      out->meshes.push_back(std::make_unique<MeshHandle>(std::move(r.mesh)));
      return out;
    });
  }
  SketchResultHandle* abstract_sketch(const std::string& sketch_json, const std::string& options_json) {
    return guarded([&] {
      const nlohmann::json j = parse_options(options_json);
      formwerk::gestalt::SketchOptions o;
      o.gallery = option<size_t>(j, "gallery", o.gallery);
      o.intent_weight = option(j, "intentWeight", o.intent_weight);
      o.min_feature = option(j, "minFeature", o.min_feature);
      o.relief = option(j, "relief", o.relief);
      o.embrace_shape = formwerk::gestalt::embrace_shape_from_name(option<std::string>(j, "embrace", "hull"));
      const auto t0 = std::chrono::steady_clock::now();
      const formwerk::gestalt::Sketch sketch = formwerk::gestalt::parse_sketch(sketch_json);
      const formwerk::gestalt::SketchReading reading = formwerk::gestalt::read_sketch(scene_, result_, sketch, o);
      std::vector<formwerk::gestalt::SketchAbstraction> alts = formwerk::gestalt::abstract_by_sketch(scene_, result_, sketch, options_, o, &reading);
      auto* r = new SketchResultHandle;
      r->report = formwerk::gestalt::sketch_json(reading, alts, result_);
      r->report.pop_back();
      while (!r->report.empty() && (r->report.back() == '\n' || r->report.back() == ' ')) r->report.pop_back();
      r->report += ",\"seconds\":" + std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) + "}";
      for (auto& a : alts) r->meshes.push_back(std::make_unique<MeshHandle>(std::move(a.mesh)));
      last_sketch_ = sketch;
      last_options_ = o;
      last_ = std::move(alts);  // meshes moved out: what remains says how each was made
      return r;
    });
  }
  // Alternative `index` of the last sketch, repeated on every copy of its group.
  SketchResultHandle* transfer(size_t index) const {
    return guarded([&] {
      if (index >= last_.size()) throw formwerk::Error("there is no such alternative to transfer; sketch first");
      formwerk::gestalt::TransferredAbstraction t =
          formwerk::gestalt::transfer_sketch_abstraction(scene_, result_, last_sketch_, last_[index], last_options_);
      auto* r = new SketchResultHandle;
      r->report = nlohmann::json{{"copies", t.matches.size()}, {"elements", t.mesh.element_names.size()}}.dump();
      r->meshes.push_back(std::make_unique<MeshHandle>(std::move(t.mesh)));
      return r;
    });
  }

 private:
  formwerk::Mesh scene_;
  formwerk::gestalt::GroupingOptions options_;
  formwerk::gestalt::GroupingResult result_;
  formwerk::gestalt::Sketch last_sketch_;
  formwerk::gestalt::SketchOptions last_options_;
  std::vector<formwerk::gestalt::SketchAbstraction> last_;
};

GestaltHandle* gestalt_session(const MeshHandle& m, const std::string& options_json) {
  return guarded([&] {
    const nlohmann::json j = parse_options(options_json);
    return new GestaltHandle(m.mesh(), grouping_options(j));
  });
}

// A model's stylization (thesis chapter 4): segments made once, analyses on first use, patterns
// applied as often as the user changes them.
class StylizeHandle {
 public:
  StylizeHandle(const formwerk::Mesh& model, const formwerk::stylize::SegmentOptions& so, const formwerk::stylize::AnalysisOptions& ao)
      : stylizer_(model, so, ao) {}
  size_t segment_count() const { return stylizer_.segments().size(); }
  // Several segments (a JSON array of ids) as one; returns its id. Styles' ids shift after it.
  int merge(const std::string& ids_json) {
    return guarded([&] {
      const nlohmann::json j = nlohmann::json::parse(ids_json, nullptr, false);
      if (j.is_discarded() || !j.is_array()) throw formwerk::Error("segment ids must be a JSON array");
      std::vector<uint32_t> ids;
      for (const auto& x : j) {
        if (!x.is_number_unsigned()) throw formwerk::Error("segment ids must be whole numbers >= 0");
        ids.push_back(x.get<uint32_t>());
      }
      return int(stylizer_.merge(ids));
    });
  }
  // The analyses of the segments listed (a JSON array of ids; empty = all).
  std::string analysis(const std::string& ids_json) {
    return guarded([&] {
      const nlohmann::json j = nlohmann::json::parse(ids_json, nullptr, false);
      if (j.is_discarded() || !j.is_array()) throw formwerk::Error("segment ids must be a JSON array");
      std::vector<size_t> ids;
      for (const auto& x : j) ids.push_back(x.get<size_t>());
      if (ids.empty())
        for (size_t i = 0; i < stylizer_.segments().size(); ++i) ids.push_back(i);
      return formwerk::stylize::segments_json(stylizer_, ids);
    });
  }
  val triangle_segments() {
    scratch_ = stylizer_.triangle_segments();
    return val(typed_memory_view(scratch_.size(), scratch_.data()));
  }
  // styles: [{segment, pattern, count?, spacing?, thickness?, orientation?, seed?, band?,
  // growth_step?, influence_radius?, kill_distance?}]; "auto" as the whole string: every
  // segment's first suggestion.
  MeshHandle* apply(const std::string& styles_json) {
    return guarded([&] { return new MeshHandle(stylizer_.apply(styles(styles_json))); });
  }
  // The assembly for 3D printing (one watertight union) and its report as JSON; the report is
  // read with printReport() after this call.
  MeshHandle* printable(const std::string& styles_json, const std::string& print_json) {
    return guarded([&] {
      const nlohmann::json j = parse_options(print_json);
      formwerk::stylize::PrintOptions po;
      po.print_size = option(j, "printSize", po.print_size);
      po.resolution = option(j, "resolution", po.resolution);
      formwerk::Mesh solid = stylizer_.printable(styles(styles_json));
      report_ = formwerk::stylize::print_report_json(formwerk::stylize::print_report(solid, po));
      return new MeshHandle(std::move(solid));
    });
  }
  std::string print_report() const { return report_; }
  // The repetition a stroke on the model marks (Sec. 4.4.2): stroke_json [[x,y,z], ...]; options
  // {sharpAngle?, minCopies?}. The sharp edges are found once per angle.
  std::string repetition(const std::string& stroke_json, const std::string& options_json) {
    return guarded([&] {
      const nlohmann::json j = parse_options(options_json);
      formwerk::stylize::RepetitionOptions ro;
      ro.sharp.angle = option(j, "sharpAngle", ro.sharp.angle);
      ro.min_copies = option(j, "minCopies", ro.min_copies);
      const nlohmann::json s = nlohmann::json::parse(stroke_json, nullptr, false);
      if (s.is_discarded() || !s.is_array()) throw formwerk::Error("a stroke must be a JSON array of [x, y, z] points");
      std::vector<std::array<double, 3>> stroke;
      for (const auto& p : s) {
        if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
          throw formwerk::Error("a stroke's points must be [x, y, z] numbers");
        stroke.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
      }
      if (!sharp_ || sharp_angle_ != ro.sharp.angle) {
        sharp_ = std::make_unique<formwerk::stylize::SharpEdges>(formwerk::stylize::sharp_edges(stylizer_.model(), ro.sharp));
        sharp_angle_ = ro.sharp.angle;
      }
      return formwerk::stylize::repetition_json(formwerk::stylize::detect_repetition(stylizer_.model(), *sharp_, stroke, ro), *sharp_);
    });
  }

  std::vector<formwerk::stylize::SegmentStyle> styles(const std::string& styles_json) {
    std::vector<formwerk::stylize::SegmentStyle> out;
    if (styles_json == "\"auto\"") return stylizer_.automatic_styles();
    const nlohmann::json j = nlohmann::json::parse(styles_json, nullptr, false);
    if (j.is_discarded() || !j.is_array()) throw formwerk::Error("styles must be a JSON array of {segment, pattern, ...}");
    for (const auto& x : j) {
      if (!x.is_object() || !x.contains("segment") || !x.contains("pattern")) throw formwerk::Error("a style needs a segment and a pattern");
      formwerk::stylize::SegmentStyle st;
      st.segment = x["segment"].get<uint32_t>();
      st.pattern = formwerk::stylize::pattern_from_name(x["pattern"].get<std::string>());
      formwerk::stylize::PatternOptions& o = st.options;
      o.count = option(x, "count", o.count);
      o.spacing = option(x, "spacing", o.spacing);
      o.thickness = option(x, "thickness", o.thickness);
      o.orientation = option(x, "orientation", o.orientation);
      o.seed = option(x, "seed", o.seed);
      o.band = option(x, "band", o.band);
      o.growth_step = option(x, "growth_step", o.growth_step);
      o.influence_radius = option(x, "influence_radius", o.influence_radius);
      o.kill_distance = option(x, "kill_distance", o.kill_distance);
      if (x.contains("families")) {
        if (!x["families"].is_array()) throw formwerk::Error("a style's families must be an array of {normal, origin, spacing}");
        for (const auto& f : x["families"]) {
          if (!f.is_object() || !f.contains("normal") || !f["normal"].is_array() || f["normal"].size() != 3)
            throw formwerk::Error("an aligned plane family needs a normal [x, y, z]");
          formwerk::stylize::PlaneFamily pf;
          for (size_t k = 0; k < 3; ++k) pf.normal[k] = f["normal"][k].get<double>();
          pf.origin = option(f, "origin", 0.0);
          pf.spacing = option(f, "spacing", 0.0);
          o.families.push_back(pf);
        }
      }
      out.push_back(st);
    }
    return out;
  }

 private:
  formwerk::stylize::Stylizer stylizer_;
  std::vector<int32_t> scratch_;
  std::string report_;
  std::unique_ptr<formwerk::stylize::SharpEdges> sharp_;
  double sharp_angle_ = 0;
};

StylizeHandle* stylize_session(const MeshHandle& m, const std::string& options_json) {
  return guarded([&] {
    const nlohmann::json j = parse_options(options_json);
    formwerk::stylize::SegmentOptions so;
    so.connected_components = option(j, "components", false);
    so.crown_lobes = option(j, "lobes", 0);
    so.sdf_clusters = option(j, "sdfClusters", 0);
    so.sdf_smoothing = option(j, "sdfSmoothing", so.sdf_smoothing);
    formwerk::stylize::AnalysisOptions ao;
    ao.threshold = option(j, "threshold", ao.threshold);
    ao.seed = option(j, "seed", ao.seed);
    return new StylizeHandle(m.mesh(), so, ao);
  });
}

// RGBA8 precision/recall picture (resolution x resolution) from the view direction (dx, dy, dz).
val lod_overlay(const MeshHandle& reference, const MeshHandle& test, double dx, double dy, double dz, int resolution,
                bool alpha) {
  static std::vector<uint8_t> image;
  guarded([&] {
    formwerk::RasterOptions ro;
    if (resolution < 8 || resolution > 2048) throw formwerk::Error("overlay resolution must be between 8 and 2048");
    ro.width = ro.height = resolution;
    ro.alpha_test = alpha;
    image = formwerk::lod::precision_recall_image(reference.mesh(), test.mesh(),
                                                  formwerk::lod::evaluation_camera(reference.mesh(), {dx, dy, dz}), ro);
    return 0;
  });
  return val(typed_memory_view(image.size(), image.data()));
}

// The levels as one GLB with MSFT_lod; `levels` is a JS array of Mesh handles (finest first).
// A stored zip of [{name, data: Uint8Array}] (e.g. a growth animation's frames).
val zip_stored(val entries) {
  static std::vector<uint8_t> bytes;
  guarded([&] {
    const unsigned n = entries["length"].as<unsigned>();
    std::vector<formwerk::ZipEntry> list;
    for (unsigned i = 0; i < n; ++i) {
      const std::string data = entries[i]["data"].as<std::string>();
      list.push_back({entries[i]["name"].as<std::string>(), std::vector<uint8_t>(data.begin(), data.end())});
    }
    bytes = formwerk::write_zip(list);
    return 0;
  });
  return val(typed_memory_view(bytes.size(), bytes.data()));
}

val lod_chain_glb(val levels, const std::string& coverage_json) {
  static std::vector<uint8_t> bytes;
  guarded([&] {
    const unsigned n = levels["length"].as<unsigned>();
    std::vector<formwerk::Mesh> meshes;
    for (unsigned i = 0; i < n; ++i) meshes.push_back(levels[i].as<MeshHandle&>().mesh());
    nlohmann::json c = nlohmann::json::parse(coverage_json, nullptr, false);
    if (c.is_discarded() || !c.is_array()) throw formwerk::Error("screen coverage must be a JSON array");
    std::vector<double> coverage;
    for (const auto& x : c) coverage.push_back(x.get<double>());
    bytes = formwerk::write_glb_lod_chain(meshes, coverage);
    return 0;
  });
  return val(typed_memory_view(bytes.size(), bytes.data()));
}

// Cambial growth (thesis Sec. 6.3-6.4): a simulator kept between steps.
class GrowthHandle {
 public:
  GrowthHandle(const formwerk::Mesh& model, const std::vector<formwerk::Mesh>& obstacles, const formwerk::growth::GrowthOptions& o)
      : sim_(model, obstacles, o) {}
  // Runs `count` steps; returns the last step's stats as JSON ({"step", "interface_vertices", ...}).
  std::string step(int count) {
    return guarded([&] {
      if (count < 1 || count > 10000) throw formwerk::Error("steps must be in [1, 10000]");
      std::vector<formwerk::growth::StepStats> st;
      for (int k = 0; k < count; ++k) st.push_back(sim_.step(k + 1 == count));
      const nlohmann::json j = nlohmann::json::parse(formwerk::growth::stats_json({st.back()}));
      nlohmann::json e = j["steps"][0];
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
      const nlohmann::json j = parse_options(brush_json);
      formwerk::growth::GrowthBrush b;
      auto vec = [&](const char* key, formwerk::growth::Vec3 fallback) {
        if (!j.contains(key) || j[key].is_null()) return fallback;
        const auto& x = j[key];
        if (!x.is_array() || x.size() != 3) throw formwerk::Error(std::string("brush '") + key + "' must be [x, y, z]");
        return formwerk::growth::Vec3{x[0].get<double>(), x[1].get<double>(), x[2].get<double>()};
      };
      b.center = vec("center", b.center);
      b.direction = vec("direction", b.direction);
      b.radius = option(j, "radius", 0.0);
      b.magnitude = option(j, "magnitude", 1.0);
      sim_.paint(b);
      return 0;
    });
  }
  void clear_field() { sim_.clear_field(); }
  // Per vertex of the last surface(): position and painted growth vector (direction x magnitude,
  // the normal where nothing was painted), 6 floats each.
  val field_vectors() {
    const formwerk::Mesh m = sim_.surface(&ids_, &magnification_);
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
      const formwerk::growth::ComplexStats c = sim_.complex().stats();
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
      const formwerk::growth::InvariantReport r = sim_.complex().check();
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
      const nlohmann::json j = parse_options(options_json);
      namespace g = formwerk::growth;
      g::CrackOptions o;
      o.threshold = option(j, "threshold", o.threshold);
      o.cracks_per_iteration = option(j, "cpi", o.cracks_per_iteration);
      o.relaxation_steps = option(j, "rpi", o.relaxation_steps);
      o.tip_stress = option(j, "tipStress", o.tip_stress);
      o.snap_angle = option(j, "snapAngle", o.snap_angle);
      g::CrackCoupling c;
      c.gain = option(j, "gain", c.gain);
      c.curvature = option(j, "curvature", c.curvature);
      c.iterations = option(j, "iterations", c.iterations);
      c.mapping = g::stress_mapping_from_name(option(j, "mapping", std::string("normal")));
      g::StressPatternOptions p;
      p.pattern = g::stress_pattern_from_name(option(j, "pattern", std::string("none")));
      p.stress = option(j, "patternStress", 0.0);
      p.seed = uint64_t(option(j, "patternSeed", 1.0));
      if (sim_.cracks_enabled()) {
        sim_.cracks()->set_options(o);
        sim_.set_crack_coupling(c);
      } else {
        sim_.enable_cracks(o, c);
      }
      sim_.cracks()->apply_pattern(p);
      return 0;
    });
  }
  void disable_cracks() { sim_.disable_cracks(); }
  bool cracks_enabled() const { return sim_.cracks_enabled(); }
  // Stress strokes [{points: [[x,y,z], ...], radius, stress}] (Fig. 6.12).
  void crack_strokes(const std::string& strokes_json) {
    guarded([&] {
      if (!sim_.cracks_enabled()) throw formwerk::Error("cracks: enable cracking first");
      const std::vector<formwerk::growth::StressStroke> strokes = formwerk::growth::stress_strokes_from_json(strokes_json);
      sim_.cracks()->apply_strokes(strokes);
      return 0;
    });
  }
  // The crack model's stats now (without iterating).
  std::string crack_stats() const {
    return guarded([&] {
      if (!sim_.cracks_enabled()) throw formwerk::Error("cracks: cracking is not enabled");
      return crack_json(sim_.cracks()->stats());
    });
  }
  // Crack iterations without growth; returns their stats as JSON.
  std::string crack(int count) {
    return guarded([&] { return crack_json(sim_.crack_iterations(count)); });
  }
  static std::string crack_json(const formwerk::growth::CrackStats& st) { return formwerk::growth::crack_stats_json(st); }
  // The surface with the cracks displaced into it ({width, depth, noise, refineLevels, seed,
  // checkIntersections}); magnification() and crackDepth() then refer to its vertices.
  MeshHandle* cracked_surface(const std::string& options_json) {
    return guarded([&] {
      const nlohmann::json j = parse_options(options_json);
      formwerk::growth::CrackGeometryOptions g;
      g.width = option(j, "width", g.width);
      g.depth = option(j, "depth", g.depth);
      g.noise = option(j, "noise", g.noise);
      g.refine_levels = option(j, "refineLevels", g.refine_levels);
      g.seed = uint64_t(option(j, "seed", 1.0));
      g.check_intersections = option(j, "checkIntersections", g.check_intersections);
      formwerk::Mesh m = sim_.cracked_surface(g, &magnification_, &crack_depth_);
      return new MeshHandle(std::move(m));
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
  formwerk::growth::GrowthSimulator sim_;
  std::vector<uint32_t> ids_;
  std::vector<float> magnification_;
  std::vector<float> vectors_;
  std::vector<float> crack_depth_;
  std::vector<float> lines_;
};

GrowthHandle* growth_session(const MeshHandle& m, val obstacles, const std::string& options_json) {
  return guarded([&] {
    const nlohmann::json j = parse_options(options_json);
    formwerk::growth::GrowthOptions o;
    o.speed = option(j, "speed", o.speed);
    o.subdivision = option(j, "subdivision", o.subdivision);
    o.c = option(j, "c", o.c);
    o.allometric = option(j, "allometric", o.allometric);
    o.age_start = option(j, "ageStart", o.age_start);
    o.age_step = option(j, "ageStep", o.age_step);
    o.eccentricity = option(j, "eccentricity", o.eccentricity);
    o.reverse = option(j, "reverse", o.reverse);
    o.curvature = option(j, "curvature", o.curvature);
    o.tangential_smoothing = option(j, "tangentialSmoothing", o.tangential_smoothing);
    o.edge_length = option(j, "edgeLength", o.edge_length);
    o.padding = option(j, "padding", o.padding);
    std::vector<formwerk::Mesh> obs;
    const unsigned n = obstacles["length"].as<unsigned>();
    for (unsigned i = 0; i < n; ++i) obs.push_back(obstacles[i].as<MeshHandle&>().mesh());
    return new GrowthHandle(m.mesh(), obs, o);
  });
}

}  // namespace

EMSCRIPTEN_BINDINGS(formwerk) {
  class_<MeshHandle>("Mesh")
      .function("info", &MeshHandle::info)
      .function("vertexCount", &MeshHandle::vertex_count)
      .function("triangleCount", &MeshHandle::triangle_count)
      .function("positions", &MeshHandle::positions)
      .function("triangles", &MeshHandle::triangles)
      .function("normals", &MeshHandle::normals)
      .function("uvs", &MeshHandle::uvs)
      .function("elementIds", &MeshHandle::element_ids)
      .function("materialIds", &MeshHandle::material_ids)
      .function("elementCount", &MeshHandle::element_count)
      .function("elementName", &MeshHandle::element_name)
      .function("materialsJson", &MeshHandle::materials_json)
      .function("textureCount", &MeshHandle::texture_count)
      .function("textureWidth", &MeshHandle::texture_width)
      .function("textureHeight", &MeshHandle::texture_height)
      .function("textureRgba", &MeshHandle::texture_rgba)
      .function("toGLB", &MeshHandle::to_glb)
      .function("toFormat", &MeshHandle::to_format)
      .function("withTriangles", &MeshHandle::with_triangles, allow_raw_pointers());
  class_<TetResultHandle>("TetResult")
      .function("stats", &TetResultHandle::stats)
      .function("takeBoundary", &TetResultHandle::take_boundary, allow_raw_pointers());
  function("loadMesh", &load_mesh, allow_raw_pointers());
  function("threads", &formwerk::default_threads);
  function("makeSample", &make_sample, allow_raw_pointers());
  function("sampleNames", &sample_names);
  function("tetrahedralize", &tetrahedralize, allow_raw_pointers());
  class_<LodResultHandle>("LodResult")
      .function("stats", &LodResultHandle::stats)
      .function("takeMesh", &LodResultHandle::take_mesh, allow_raw_pointers());
  function("buildLod", &build_lod, allow_raw_pointers());
  function("evaluateLod", &evaluate_lod);
  function("lodChainGlb", &lod_chain_glb);
  function("zipStored", &zip_stored);
  function("lodOverlay", &lod_overlay);
  function("groupElements", &group_elements);
  class_<GestaltHandle>("GestaltSession")
      .function("json", &GestaltHandle::json)
      .function("abstractSketch", &GestaltHandle::abstract_sketch, allow_raw_pointers())
      .function("autoAbstract", &GestaltHandle::auto_abstract, allow_raw_pointers())
      .function("transfer", &GestaltHandle::transfer, allow_raw_pointers())
      .function("cut", &GestaltHandle::cut)
      .function("join", &GestaltHandle::join);
  class_<SketchResultHandle>("SketchResult")
      .function("report", &SketchResultHandle::report_json)
      .function("count", &SketchResultHandle::count)
      .function("takeMesh", &SketchResultHandle::take_mesh, allow_raw_pointers());
  function("gestaltSession", &gestalt_session, allow_raw_pointers());
  class_<StylizeHandle>("StylizeSession")
      .function("segmentCount", &StylizeHandle::segment_count)
      .function("merge", &StylizeHandle::merge)
      .function("analysis", &StylizeHandle::analysis)
      .function("triangleSegments", &StylizeHandle::triangle_segments)
      .function("apply", &StylizeHandle::apply, allow_raw_pointers())
      .function("printable", &StylizeHandle::printable, allow_raw_pointers())
      .function("printReport", &StylizeHandle::print_report)
      .function("repetition", &StylizeHandle::repetition);
  function("stylizeSession", &stylize_session, allow_raw_pointers());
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
