// libFuzzer target: the OFF reader must either return a consistent mesh or throw formwerk::Error.
#include <cstddef>
#include <cstdint>

#include "formwerk/core/error.h"
#include "formwerk/core/io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    formwerk::Mesh m = formwerk::read_off(data, size, "fuzz.off");
    formwerk::check_consistent(m);  // a returned mesh is always consistent
  } catch (const formwerk::Error&) {
  }
  return 0;
}
