// Embind registration of the core: meshes, reading, samples, tetrahedralisation, zips, the option
// schemas of every module.
#include <nlohmann/json.hpp>

#include "common.h"
#include "formwerk/core/core_options.h"
#include "formwerk/core/describe.h"
#include "formwerk/core/parallel.h"
#include "formwerk/core/repair.h"
#include "formwerk/core/samples.h"
#include "formwerk/core/tetrahedralize.h"
#include "formwerk/core/zip.h"
#include "formwerk/gestalt/options.h"
#include "formwerk/growth/options.h"
#include "formwerk/lod/options.h"
#include "formwerk/stylize/options.h"

using namespace emscripten;

namespace formwerk::bindings {

std::string MeshHandle::info() const {
  return guarded([&] { return mesh_info_json(mesh_, -1, &source_); });
}
val MeshHandle::positions() const { return val(typed_memory_view(mesh_.positions.size(), mesh_.positions.data())); }
val MeshHandle::triangles() const { return val(typed_memory_view(mesh_.triangles.size(), mesh_.triangles.data())); }
val MeshHandle::normals() {
  if (mesh_.normals.empty()) scratch_normals_ = compute_vertex_normals(mesh_);
  const auto& n = mesh_.normals.empty() ? scratch_normals_ : mesh_.normals;
  return val(typed_memory_view(n.size(), n.data()));
}
val MeshHandle::uvs() const { return val(typed_memory_view(mesh_.uvs.size(), mesh_.uvs.data())); }
val MeshHandle::element_ids() {
  if (mesh_.element_ids.empty()) scratch_ids_.assign(mesh_.triangle_count(), 0);
  const auto& e = mesh_.element_ids.empty() ? scratch_ids_ : mesh_.element_ids;
  return val(typed_memory_view(e.size(), e.data()));
}
val MeshHandle::material_ids() {
  if (mesh_.material_ids.empty()) scratch_mat_.assign(mesh_.triangle_count(), 0);
  const auto& m = mesh_.material_ids.empty() ? scratch_mat_ : mesh_.material_ids;
  return val(typed_memory_view(m.size(), m.data()));
}
std::string MeshHandle::element_name(size_t i) const {
  return i < mesh_.element_names.size() ? mesh_.element_names[i] : (i == 0 ? "mesh" : "");
}
std::string MeshHandle::materials_json() const {
  return guarded([&] { return formwerk::materials_json(mesh_); });
}
int MeshHandle::texture_width(size_t i) const { return i < mesh_.textures.size() ? mesh_.textures[i].width : 0; }
int MeshHandle::texture_height(size_t i) const { return i < mesh_.textures.size() ? mesh_.textures[i].height : 0; }
val MeshHandle::texture_rgba(size_t i) const {
  static const std::vector<uint8_t> none;
  const auto& t = i < mesh_.textures.size() ? mesh_.textures[i].rgba : none;
  return val(typed_memory_view(t.size(), t.data()));
}
val MeshHandle::to_glb() {
  guarded([&] {
    scratch_bytes_ = write_mesh(mesh_, MeshFormat::glb);
    return 0;
  });
  return val(typed_memory_view(scratch_bytes_.size(), scratch_bytes_.data()));
}
val MeshHandle::to_format(const std::string& filename) {
  guarded([&] {
    scratch_bytes_ = write_mesh(mesh_, format_from_filename(filename));
    return 0;
  });
  return val(typed_memory_view(scratch_bytes_.size(), scratch_bytes_.data()));
}
MeshHandle* MeshHandle::with_triangles(const val& indices) const {
  const std::vector<uint32_t> t = convertJSArrayToNumberVector<uint32_t>(indices);
  return guarded([&] { return new MeshHandle(formwerk::with_triangles(mesh_, t)); });
}

std::vector<Mesh> meshes_of(const val& handles) {
  std::vector<Mesh> out;
  const unsigned n = handles["length"].as<unsigned>();
  for (unsigned i = 0; i < n; ++i) out.push_back(handles[i].as<MeshHandle&>().mesh());
  return out;
}

namespace {

// Bytes arrive as std::string: Embind copies a Uint8Array or ArrayBuffer straight into it.
// `options_json` holds {elements}; `files` is an object of the files that came with the model
// ({"Duck0.bin": Uint8Array, ...}), which its references resolve among.
MeshHandle* load_mesh(const std::string& bytes, const std::string& filename, const std::string& options_json, val files) {
  return guarded([&] {
    ReadOptions o;
    o.elements = element_mode_from_name(options(read_schema(), options_json).text("elements"));
    if (!files.isUndefined() && !files.isNull()) {
      const val names = val::global("Object").call<val>("keys", files);
      const size_t n = names["length"].as<size_t>();
      for (size_t i = 0; i < n; ++i) {
        const std::string name = names[i].as<std::string>();
        const std::string data = files[name].as<std::string>();
        o.side_files[name] = std::vector<uint8_t>(data.begin(), data.end());
      }
    }
    ReadReport source;
    Mesh m = read_mesh(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), filename, o, &source);
    return new MeshHandle(std::move(m), std::move(source));
  });
}

MeshHandle* sample(const std::string& name) {
  return guarded([&] { return new MeshHandle(make_sample(name)); });
}

std::string samples() {
  std::string s;
  for (const auto& n : sample_names()) s += (s.empty() ? "" : ",") + n;
  return s;
}

ResultHandle* tetrahedralize_mesh(const MeshHandle& m, const std::string& options_json) {
  return guarded([&] {
    const TetMesh t = tetrahedralize(m.mesh(), tetrahedralize_options(options(tetrahedralize_schema(), options_json)));
    return result(tet_stats_json(t, -1), boundary_mesh(t));
  });
}

// A stored zip of [{name, data: Uint8Array}] (e.g. a growth animation's frames).
val zip_stored(val entries) {
  static std::vector<uint8_t> bytes;
  guarded([&] {
    const unsigned n = entries["length"].as<unsigned>();
    std::vector<ZipEntry> list;
    for (unsigned i = 0; i < n; ++i) {
      const std::string data = entries[i]["data"].as<std::string>();
      list.push_back({entries[i]["name"].as<std::string>(), std::vector<uint8_t>(data.begin(), data.end())});
    }
    bytes = write_zip(list);
    return 0;
  });
  return val(typed_memory_view(bytes.size(), bytes.data()));
}

// Every option schema of the core and the modules that the JS API reads.
const std::vector<const OptionSchema*>& api_schemas() {
  static const std::vector<const OptionSchema*> all = {
      &read_schema(),          &tetrahedralize_schema(),        &tree_schema(),
      &lod::lod_options_schema(), &lod::lod_chain_schema(),     &lod::lod_evaluate_schema(),
      &gestalt::grouping_schema(), &gestalt::sketch_schema(),   &gestalt::auto_abstraction_schema(),
      &stylize::stylize_schema(), &stylize::pattern_schema(),   &stylize::print_schema(),
      &stylize::features_schema(), &growth::growth_schema(),    &growth::growth_run_schema(),
      &growth::crack_schema(),  &growth::crack_geometry_schema()};
  return all;
}

// The schemas by name (the web app's forms, the .d.ts test).
std::string options_schema() {
  return guarded([&] { return schemas_json(api_schemas()); });
}

// Checks an options object against the schema `name` (as the call that takes it would), without
// doing the work: a page refuses a bad value before it starts a long job.
void check_options(const std::string& name, const std::string& options_json) {
  guarded([&] {
    for (const OptionSchema* s : api_schemas())
      if (s->name() == name) return (void)options(*s, options_json), 0;
    throw Error("there is no option schema '" + name + "'");
  });
}

}  // namespace
}  // namespace formwerk::bindings

EMSCRIPTEN_BINDINGS(formwerk_core) {
  using namespace formwerk::bindings;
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
  class_<ResultHandle>("Result")
      .function("report", &ResultHandle::report)
      .function("count", &ResultHandle::count)
      .function("takeMesh", &ResultHandle::take_mesh, allow_raw_pointers());
  function("loadMesh", &load_mesh, allow_raw_pointers());
  function("threads", &formwerk::default_threads);
  function("makeSample", &sample, allow_raw_pointers());
  function("sampleNames", &samples);
  function("tetrahedralize", &tetrahedralize_mesh, allow_raw_pointers());
  function("zipStored", &zip_stored);
  function("optionsSchema", &options_schema);
  function("checkOptions", &check_options);
}
