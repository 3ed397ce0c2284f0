// Embind registration of the Gestalt module (thesis chapter 5): grouping and a session kept for
// the sketches, cuts, joins and automatic abstraction that follow it.
#include <chrono>

#include <nlohmann/json.hpp>

#include "common.h"
#include "formwerk/gestalt/options.h"

using namespace emscripten;

namespace formwerk::bindings {
namespace {

std::string grouping_json(const gestalt::GroupingResult& r, size_t triangles, bool triangle_groups) {
  std::string json = gestalt::grouping_json(r, -1);
  if (triangle_groups) {
    json.pop_back();  // the closing brace
    json += ",\"triangle_groups\":" + nlohmann::json(gestalt::triangle_groups(r, triangles)).dump() + "}";
  }
  return json;
}

// Gestalt grouping of a mesh's elements: the JSON of `formwerk gestalt`.
std::string group_elements(const MeshHandle& m, const std::string& options_json) {
  return guarded([&] {
    const OptionValues v = options(gestalt::grouping_schema(), options_json);
    const gestalt::GroupingResult r = gestalt::group_elements(m.mesh(), gestalt::grouping_options(v));
    return grouping_json(r, m.mesh().triangle_count(), v.boolean("triangleGroups"));
  });
}

// A grouping kept for the interactions that follow it (sketches), over a copy of the scene.
class GestaltHandle {
 public:
  GestaltHandle(const Mesh& scene, const gestalt::GroupingOptions& o)
      : scene_(scene), options_(o), result_(gestalt::group_elements(scene_, options_)) {}
  std::string json(bool triangle_groups) const {
    return guarded([&] { return grouping_json(result_, scene_.triangle_count(), triangle_groups); });
  }
  // The cut and join tools: edit the kept grouping; returns how many groups were cut / joined.
  size_t cut(const std::string& sketch_json) {
    return guarded([&] { return gestalt::cut_groups(result_, gestalt::parse_sketch(sketch_json), options_); });
  }
  size_t join(const std::string& sketch_json) {
    return guarded([&] { return gestalt::join_lassoed(result_, gestalt::parse_sketch(sketch_json), options_).size(); });
  }
  // Automatic abstraction of the elements a lasso encloses (all without one) until the target.
  ResultHandle* auto_abstract(const std::string& options_json) const {
    return guarded([&] {
      const OptionValues v = options(gestalt::auto_abstraction_schema(), options_json);
      gestalt::AutoAbstractionOptions o = gestalt::auto_abstraction_options(v);
      if (v.given("lasso")) {
        o.region = gestalt::elements_in_lasso(result_.elements, gestalt::parse_sketch(v.text("lasso")));
        if (o.region.empty()) throw Error("the lasso encloses no element");
      }
      if (v.given("degree")) {  // remove this fraction of the region's elements
        const size_t n = result_.elements.size(), region = o.region.empty() ? n : o.region.size();
        o.target_elements = std::max<size_t>(1, n - size_t(std::lround(v.number("degree") * double(region))));
      } else if (!v.given("targetElements")) {
        throw Error("autoAbstract needs targetElements or degree");
      }
      gestalt::AutoAbstractionResult r = gestalt::auto_abstract(scene_, options_, o, {}, &result_);
      nlohmann::json rep = nlohmann::json::parse(gestalt::auto_abstraction_json(r, -1));
      rep["region"] = o.region.size();
      return result(rep.dump(), std::move(r.mesh));
    });
  }
  ResultHandle* abstract_sketch(const std::string& sketch_json, const std::string& options_json) {
    return guarded([&] {
      const gestalt::SketchOptions o = gestalt::sketch_options(options(gestalt::sketch_schema(), options_json));
      const auto t0 = std::chrono::steady_clock::now();
      const gestalt::Sketch sketch = gestalt::parse_sketch(sketch_json);
      const gestalt::SketchReading reading = gestalt::read_sketch(scene_, result_, sketch, o);
      std::vector<gestalt::SketchAbstraction> alts = gestalt::abstract_by_sketch(scene_, result_, sketch, options_, o, &reading);
      nlohmann::json report = nlohmann::json::parse(gestalt::sketch_json(reading, alts, result_));
      report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::vector<std::unique_ptr<MeshHandle>> meshes;
      for (auto& a : alts) meshes.push_back(std::make_unique<MeshHandle>(std::move(a.mesh)));
      last_sketch_ = sketch;
      last_options_ = o;
      last_ = std::move(alts);  // meshes moved out: what remains says how each was made
      return new ResultHandle(report.dump(), std::move(meshes));
    });
  }
  // Alternative `index` of the last sketch, repeated on every copy of its group.
  ResultHandle* transfer(size_t index) const {
    return guarded([&] {
      if (index >= last_.size()) throw Error("there is no such alternative to transfer; sketch first");
      gestalt::TransferredAbstraction t = gestalt::transfer_sketch_abstraction(scene_, result_, last_sketch_, last_[index], last_options_);
      const std::string report = nlohmann::json{{"copies", t.matches.size()}, {"elements", t.mesh.element_names.size()}}.dump();
      return result(report, std::move(t.mesh));
    });
  }

 private:
  Mesh scene_;
  gestalt::GroupingOptions options_;
  gestalt::GroupingResult result_;
  gestalt::Sketch last_sketch_;
  gestalt::SketchOptions last_options_;
  std::vector<gestalt::SketchAbstraction> last_;
};

GestaltHandle* gestalt_session(const MeshHandle& m, const std::string& options_json) {
  return guarded([&] {
    const OptionValues v = options(gestalt::grouping_schema(), options_json);
    return new GestaltHandle(m.mesh(), gestalt::grouping_options(v));
  });
}

}  // namespace
}  // namespace formwerk::bindings

EMSCRIPTEN_BINDINGS(formwerk_gestalt) {
  using namespace formwerk::bindings;
  function("groupElements", &group_elements);
  class_<GestaltHandle>("GestaltSession")
      .function("json", &GestaltHandle::json)
      .function("abstractSketch", &GestaltHandle::abstract_sketch, allow_raw_pointers())
      .function("autoAbstract", &GestaltHandle::auto_abstract, allow_raw_pointers())
      .function("transfer", &GestaltHandle::transfer, allow_raw_pointers())
      .function("cut", &GestaltHandle::cut)
      .function("join", &GestaltHandle::join);
  function("gestaltSession", &gestalt_session, allow_raw_pointers());
}
