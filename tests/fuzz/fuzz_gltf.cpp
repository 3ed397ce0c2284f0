// libFuzzer target: the glTF/GLB reader (tinygltf, the checks before it, the meshopt and Draco
// decoders after it) must either return a consistent mesh or throw formwerk::Error. Inputs that
// start with the GLB magic are read as GLB, others as .gltf text; references to other files
// resolve among two side files only (no disk access).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "formwerk/core/error.h"
#include "formwerk/core/io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  formwerk::ReadOptions options;
  options.side_files["buffer.bin"] = std::vector<uint8_t>(64, 0);
  options.side_files["image.png"] = std::vector<uint8_t>(data, data + (size < 256 ? size : 256));
  for (formwerk::ElementMode mode : {formwerk::ElementMode::node, formwerk::ElementMode::component}) {
    options.elements = mode;
    try {
      formwerk::ReadReport report;
      formwerk::Mesh m = formwerk::read_mesh(data, size, binary ? "fuzz.glb" : "fuzz.gltf", options, &report);
      formwerk::check_consistent(m);  // a returned mesh is always consistent
      if (report.element_paths.size() != m.element_count()) __builtin_trap();
    } catch (const formwerk::Error&) {
      return 0;  // a file refused in one mode is refused in every mode
    }
  }
  return 0;
}
