// Embind registration of the LoD module (thesis chapter 3): billboard clouds, their evaluation,
// the MSFT_lod chain.
#include <nlohmann/json.hpp>

#include "common.h"
#include "formwerk/core/rasterizer.h"
#include "formwerk/lod/options.h"

using namespace emscripten;

namespace formwerk::bindings {
namespace {

ResultHandle* build_lod(MeshHandle& m, const std::string& options_json) {
  return guarded([&] {
    const lod::LodOptions o = lod::lod_options(options(lod::lod_options_schema(), options_json));
    lod::BillboardCloudBuilder& builder =
        m.cached<lod::BillboardCloudBuilder>("lod", [&] { return std::make_unique<lod::BillboardCloudBuilder>(m.mesh()); });
    lod::LodResult r = builder.build(o);
    return result(lod::lod_stats_json(r.stats, -1), std::move(r.mesh));
  });
}

std::string evaluate_lod(const MeshHandle& reference, const MeshHandle& test, const std::string& options_json) {
  return guarded([&] {
    const lod::SilhouetteOptions o = lod::silhouette_options(options(lod::lod_evaluate_schema(), options_json));
    return lod::report_json(lod::evaluate_silhouettes(reference.mesh(), test.mesh(), o), true, -1);
  });
}

// The screen-coverage hints of a chain of `levels` levels (finest first), as a JSON array.
std::string screen_coverage(int levels) {
  return guarded([&] {
    const OptionSpec& chain = *lod::lod_chain_schema().find("levels");
    if (levels < int(chain.min_count) || levels > int(chain.max_count)) 
      throw Error("a chain has " + std::to_string(chain.min_count) + " to " + std::to_string(chain.max_count) + " levels, got " + std::to_string(levels));
    nlohmann::json j = nlohmann::json::array();
    for (int i = 0; i < levels; ++i) j.push_back(lod::lod_screen_coverage(size_t(i)));
    return j.dump();
  });
}

// RGBA8 precision/recall picture (resolution x resolution) from the view direction (dx, dy, dz).
val lod_overlay(const MeshHandle& reference, const MeshHandle& test, double dx, double dy, double dz, int resolution, bool alpha) {
  static std::vector<uint8_t> image;
  guarded([&] {
    RasterOptions ro;
    if (resolution < 8 || resolution > 2048) throw Error("overlay resolution must be between 8 and 2048");
    ro.width = ro.height = resolution;
    ro.alpha_test = alpha;
    image = lod::precision_recall_image(reference.mesh(), test.mesh(), lod::evaluation_camera(reference.mesh(), {dx, dy, dz}), ro);
    return 0;
  });
  return val(typed_memory_view(image.size(), image.data()));
}

// The levels as one GLB with MSFT_lod; `levels` is a JS array of Mesh handles (finest first).
val lod_chain_glb(val levels, const std::string& coverage_json) {
  static std::vector<uint8_t> bytes;
  guarded([&] {
    const std::vector<Mesh> meshes = meshes_of(levels);
    const nlohmann::json c = nlohmann::json::parse(coverage_json, nullptr, false);
    if (c.is_discarded() || !c.is_array()) throw Error("screen coverage must be an array of numbers");
    std::vector<double> coverage;
    for (const auto& x : c) {
      if (!x.is_number()) throw Error("screen coverage must be an array of numbers");
      coverage.push_back(x.get<double>());
    }
    bytes = write_glb_lod_chain(meshes, coverage);
    return 0;
  });
  return val(typed_memory_view(bytes.size(), bytes.data()));
}

}  // namespace
}  // namespace formwerk::bindings

EMSCRIPTEN_BINDINGS(formwerk_lod) {
  using namespace formwerk::bindings;
  function("buildLod", &build_lod, allow_raw_pointers());
  function("evaluateLod", &evaluate_lod);
  function("lodScreenCoverage", &screen_coverage);
  function("lodChainGlb", &lod_chain_glb);
  function("lodOverlay", &lod_overlay);
}
