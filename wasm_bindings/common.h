// What every module's bindings share: JS errors for C++ exceptions, the mesh handle and the
// option codecs' entry. Thin by design: raw calls and handles; the JS wrapper (formwerk.js) copies
// results out of the heap and owns lifetimes.
#pragma once

#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "formwerk/core/error.h"
#include "formwerk/core/io.h"
#include "formwerk/core/options.h"

namespace formwerk::bindings {

// C++ exceptions reach JS as bare pointers; every entry point turns them into a JS Error instead.
[[noreturn]] inline void throw_js_error(const std::string& message) {
  emscripten::val::global("Error").new_(emscripten::val(message)).throw_();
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

// A JS API options object (JSON text from the wrapper), checked against its schema.
inline OptionValues options(const OptionSchema& schema, const std::string& json) { return schema.parse(json, OptionFace::api); }

class MeshHandle {
 public:
  explicit MeshHandle(Mesh m, ReadReport source = {}) : mesh_(std::move(m)), source_(std::move(source)) {}

  // Work a module keeps per mesh (the LoD module's tree analysis): made on first use, shared by
  // later calls (the mesh of a handle never changes).
  template <typename T, typename Make>
  T& cached(const std::string& key, Make make) {
    auto& slot = cache_[key];
    if (!slot) slot = std::shared_ptr<void>(make().release(), [](void* p) { delete static_cast<T*>(p); });
    return *static_cast<T*>(slot.get());
  }

  std::string info() const;
  size_t vertex_count() const { return mesh_.vertex_count(); }
  size_t triangle_count() const { return mesh_.triangle_count(); }
  // Views into memory owned by this handle; valid until the next call into the module.
  emscripten::val positions() const;
  emscripten::val triangles() const;
  emscripten::val normals();
  emscripten::val uvs() const;
  emscripten::val element_ids();
  emscripten::val material_ids();
  size_t element_count() const { return mesh_.element_count(); }
  std::string element_name(size_t i) const;
  std::string materials_json() const;
  size_t texture_count() const { return mesh_.textures.size(); }
  int texture_width(size_t i) const;
  int texture_height(size_t i) const;
  emscripten::val texture_rgba(size_t i) const;
  emscripten::val to_glb();
  emscripten::val to_format(const std::string& filename);
  // A new handle: this mesh's vertices with the given index buffer (a Uint32Array).
  MeshHandle* with_triangles(const emscripten::val& indices) const;

  const Mesh& mesh() const { return mesh_; }

 private:
  Mesh mesh_;
  ReadReport source_;  // where each element came from in the file, the reader's warnings
  std::map<std::string, std::shared_ptr<void>> cache_;
  std::vector<float> scratch_normals_;
  std::vector<uint32_t> scratch_ids_, scratch_mat_;
  std::vector<uint8_t> scratch_bytes_;
};

// A result of stats (JSON) and meshes that JS takes (and must delete()).
class ResultHandle {
 public:
  ResultHandle(std::string report, std::vector<std::unique_ptr<MeshHandle>> meshes)
      : report_(std::move(report)), meshes_(std::move(meshes)) {}
  std::string report() const { return report_; }
  size_t count() const { return meshes_.size(); }
  // Hands mesh i to JS; null after the first call.
  MeshHandle* take_mesh(size_t i) {
    if (i >= meshes_.size()) throw_js_error("no such result mesh");
    return meshes_[i].release();
  }

 private:
  std::string report_;
  std::vector<std::unique_ptr<MeshHandle>> meshes_;
};

inline ResultHandle* result(std::string report, Mesh mesh) {
  std::vector<std::unique_ptr<MeshHandle>> meshes;
  meshes.push_back(std::make_unique<MeshHandle>(std::move(mesh)));
  return new ResultHandle(std::move(report), std::move(meshes));
}

// The handles of a JS array of Mesh handles, as meshes.
std::vector<Mesh> meshes_of(const emscripten::val& handles);

}  // namespace formwerk::bindings
