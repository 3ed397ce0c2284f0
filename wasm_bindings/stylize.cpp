// Embind registration of the stylization module (thesis chapter 4): a session keeps a model's
// segments and analyses, patterns are applied as often as the user changes them.
#include <nlohmann/json.hpp>

#include "common.h"
#include "formwerk/stylize/options.h"

using namespace emscripten;

namespace formwerk::bindings {
namespace {

std::vector<uint32_t> segment_ids(const std::string& ids_json) {
  const nlohmann::json j = nlohmann::json::parse(ids_json, nullptr, false);
  if (j.is_discarded() || !j.is_array()) throw Error("segment ids must be an array");
  std::vector<uint32_t> ids;
  for (const auto& x : j) {
    if (!x.is_number_unsigned()) throw Error("segment ids must be whole numbers >= 0");
    ids.push_back(x.get<uint32_t>());
  }
  return ids;
}

class StylizeHandle {
 public:
  StylizeHandle(const Mesh& model, const stylize::SegmentOptions& so, const stylize::AnalysisOptions& ao) : stylizer_(model, so, ao) {}
  size_t segment_count() const { return stylizer_.segments().size(); }
  // Several segments (an array of ids) as one; returns its id. Styles' ids shift after it.
  int merge(const std::string& ids_json) {
    return guarded([&] { return int(stylizer_.merge(segment_ids(ids_json))); });
  }
  // The analyses of the segments listed (an array of ids; empty = all).
  std::string analysis(const std::string& ids_json) {
    return guarded([&] {
      std::vector<size_t> ids;
      for (uint32_t i : segment_ids(ids_json)) ids.push_back(i);
      if (ids.empty())
        for (size_t i = 0; i < stylizer_.segments().size(); ++i) ids.push_back(i);
      return stylize::segments_json(stylizer_, ids);
    });
  }
  val triangle_segments() {
    scratch_ = stylizer_.triangle_segments();
    return val(typed_memory_view(scratch_.size(), scratch_.data()));
  }
  // styles: [{segment, pattern, families?, <pattern parameters>}], or "auto" (the JSON string):
  // every segment's first suggestion.
  MeshHandle* apply(const std::string& styles_json) {
    return guarded([&] { return new MeshHandle(stylizer_.apply(styles(styles_json))); });
  }
  // The assembly for 3D printing (one watertight union); its report is read with printReport().
  MeshHandle* printable(const std::string& styles_json, const std::string& print_json) {
    return guarded([&] {
      const stylize::PrintOptions po = stylize::print_options(options(stylize::print_schema(), print_json));
      Mesh solid = stylizer_.printable(styles(styles_json));
      report_ = stylize::print_report_json(stylize::print_report(solid, po));
      return new MeshHandle(std::move(solid));
    });
  }
  std::string print_report() const { return report_; }
  // The repetition a stroke on the model marks (Sec. 4.4.2): stroke_json [[x,y,z], ...]. The
  // sharp edges are found once per angle.
  std::string repetition(const std::string& stroke_json, const std::string& options_json) {
    return guarded([&] {
      const stylize::RepetitionOptions ro = stylize::repetition_options(options(stylize::features_schema(), options_json));
      const nlohmann::json s = nlohmann::json::parse(stroke_json, nullptr, false);
      if (s.is_discarded() || !s.is_array()) throw Error("a stroke must be an array of [x, y, z] points");
      std::vector<std::array<double, 3>> stroke;
      for (const auto& p : s) {
        if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
          throw Error("a stroke's points must be [x, y, z] numbers");
        stroke.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
      }
      if (!sharp_ || sharp_angle_ != ro.sharp.angle) {
        sharp_ = std::make_unique<stylize::SharpEdges>(stylize::sharp_edges(stylizer_.model(), ro.sharp));
        sharp_angle_ = ro.sharp.angle;
      }
      return stylize::repetition_json(stylize::detect_repetition(stylizer_.model(), *sharp_, stroke, ro), *sharp_);
    });
  }

 private:
  std::vector<stylize::SegmentStyle> styles(const std::string& styles_json) {
    if (styles_json == "\"auto\"") return stylizer_.automatic_styles();
    return stylize::styles_from_json(styles_json);
  }
  stylize::Stylizer stylizer_;
  std::vector<int32_t> scratch_;
  std::string report_;
  std::unique_ptr<stylize::SharpEdges> sharp_;
  double sharp_angle_ = 0;
};

StylizeHandle* stylize_session(const MeshHandle& m, const std::string& options_json) {
  return guarded([&] {
    const OptionValues v = options(stylize::stylize_schema(), options_json);
    return new StylizeHandle(m.mesh(), stylize::segment_options(v), stylize::analysis_options(v));
  });
}

}  // namespace
}  // namespace formwerk::bindings

EMSCRIPTEN_BINDINGS(formwerk_stylize) {
  using namespace formwerk::bindings;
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
}
