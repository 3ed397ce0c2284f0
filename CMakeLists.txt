# Formwerk: one C++17 core built natively (build/native) and to WebAssembly (build/wasm, via emcmake).
cmake_minimum_required(VERSION 3.20)
project(formwerk VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FORMWERK_WERROR "Treat warnings in Formwerk's own code as errors (CI)" OFF)
option(FORMWERK_TESTS "Build the GoogleTest suites (native only)" ON)
option(FORMWERK_FUZZ "Build only the libFuzzer targets (configure with clang)" OFF)
set(FORMWERK_TETGEN_DIR "${CMAKE_SOURCE_DIR}/.deps/tetgen" CACHE PATH
    "TetGen 1.5 source folder (fetched by scripts/setup from Debian's source archive)")

set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Warnings for Formwerk's own targets (third-party code is compiled without them).
add_library(formwerk_warnings INTERFACE)
target_compile_options(formwerk_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
  $<$<BOOL:${FORMWERK_WERROR}>:-Werror>)

# ---- Third-party headers -------------------------------------------------------------------------
# Under Emscripten, find_package cannot see /usr/include, and adding /usr/include itself would pull
# the host's libc headers into the wasm build. A folder of symlinks exposes only the header-only
# libraries we use.
add_library(formwerk_thirdparty INTERFACE)
if(EMSCRIPTEN)
  set(_sysinc ${CMAKE_BINARY_DIR}/sysinc)
  file(MAKE_DIRECTORY ${_sysinc})
  foreach(_item CGAL boost nlohmann tiny_gltf.h)
    if(NOT EXISTS ${_sysinc}/${_item})
      file(CREATE_LINK /usr/include/${_item} ${_sysinc}/${_item} SYMBOLIC)
    endif()
  endforeach()
  if(NOT EXISTS ${_sysinc}/Eigen)
    file(CREATE_LINK /usr/include/eigen3/Eigen ${_sysinc}/Eigen SYMBOLIC)
  endif()
  foreach(_stb stb_image.h stb_image_write.h)
    if(NOT EXISTS ${_sysinc}/${_stb})
      file(CREATE_LINK /usr/include/stb/${_stb} ${_sysinc}/${_stb} SYMBOLIC)
    endif()
  endforeach()
  target_include_directories(formwerk_thirdparty SYSTEM INTERFACE ${_sysinc})
  target_compile_definitions(formwerk_thirdparty INTERFACE CGAL_ALWAYS_ROUND_TO_NEAREST CGAL_EIGEN3_ENABLED)
  # GMP and MPFR built for wasm (scripts/build-wasm-deps): CGAL's exact fallbacks use them, as
  # natively. Without them CGAL falls back to Boost's cpp_int, 50x slower than native and worse in
  # exact constructions.
  # Threads (pthreads on Web Workers and shared memory): the parallel loops run on every core, but
  # the page must be cross-origin isolated (COOP/COEP headers), so this is a second build
  # (build/wasm-threads) beside the single-threaded one, which runs anywhere.
  option(FORMWERK_WASM_THREADS "Build the wasm module with threads (needs a cross-origin isolated page)" OFF)
  if(FORMWERK_WASM_THREADS)
    add_compile_options(-pthread)
    add_link_options(-pthread)
    set(_wasm_deps_default ${CMAKE_SOURCE_DIR}/.deps/wasm-threads)
  else()
    set(_wasm_deps_default ${CMAKE_SOURCE_DIR}/.deps/wasm)
  endif()
  set(FORMWERK_WASM_DEPS ${_wasm_deps_default} CACHE PATH "GMP and MPFR built for wasm")
  if(EXISTS ${FORMWERK_WASM_DEPS}/lib/libgmp.a AND EXISTS ${FORMWERK_WASM_DEPS}/lib/libmpfr.a)
    target_include_directories(formwerk_thirdparty SYSTEM INTERFACE ${FORMWERK_WASM_DEPS}/include)
    target_link_libraries(formwerk_thirdparty INTERFACE ${FORMWERK_WASM_DEPS}/lib/libmpfr.a ${FORMWERK_WASM_DEPS}/lib/libgmp.a)
  else()
    message(WARNING "GMP/MPFR for wasm not found in ${FORMWERK_WASM_DEPS} (run scripts/build-wasm-deps): slow exact arithmetic")
    target_compile_definitions(formwerk_thirdparty INTERFACE CGAL_DISABLE_GMP)
  endif()
  # CGAL and TetGen need exceptions; Emscripten disables catching them by default. Native wasm
  # exceptions are smaller and faster than the JS-based ones (Chrome 95+, Firefox 100+, Safari 15.2+,
  # Node 17+).
  # 128-bit SIMD (Chrome 91+, Firefox 89+, Safari 16.4+, Node 16.4+): Eigen and the compiler's
  # auto-vectoriser use it.
  option(FORMWERK_WASM_SIMD "Compile with -msimd128" ON)
  if(FORMWERK_WASM_SIMD)
    add_compile_options(-msimd128)
    add_link_options(-msimd128)
  endif()
  option(FORMWERK_WASM_EXCEPTIONS "Use -fwasm-exceptions instead of -fexceptions" ON)
  if(FORMWERK_WASM_THREADS AND FORMWERK_WASM_EXCEPTIONS)
    # With -pthread, Emscripten 3.1.6 does not catch C++ exceptions thrown as wasm exceptions (every
    # error would reach JS as an opaque WebAssembly.Exception): the threaded build uses JS-based ones.
    message(STATUS "FORMWERK_WASM_THREADS: using -fexceptions (wasm exceptions are not caught with -pthread here)")
    set(FORMWERK_WASM_EXCEPTIONS OFF)
  endif()
  if(FORMWERK_WASM_EXCEPTIONS)
    add_compile_options(-fwasm-exceptions)
    add_link_options(-fwasm-exceptions)
  else()
    add_compile_options(-fexceptions)
    add_link_options(-fexceptions)
  endif()
else()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(CGAL REQUIRED)
  target_link_libraries(formwerk_thirdparty INTERFACE Eigen3::Eigen CGAL::CGAL)
  target_include_directories(formwerk_thirdparty SYSTEM INTERFACE /usr/include/stb)
  target_compile_definitions(formwerk_thirdparty INTERFACE CGAL_EIGEN3_ENABLED)
endif()

if(FORMWERK_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(cpp)
if(EMSCRIPTEN)
  add_subdirectory(wasm_bindings)
else()
  add_subdirectory(native_cli)
  if(FORMWERK_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
endif()
