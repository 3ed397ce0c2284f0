# libFuzzer targets for the text/binary readers. Configure with clang and FORMWERK_FUZZ=ON:
#   CC=clang CXX=clang++ cmake -S . -B build/fuzz -DFORMWERK_FUZZ=ON
# (scripts/test does this and runs each target for a bounded time).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer)")
endif()
set(_core ${CMAKE_SOURCE_DIR}/cpp/core)
foreach(_format obj ply stl off)
  add_executable(fuzz_${_format} fuzz_${_format}.cpp ${_core}/src/io_${_format}.cpp ${_core}/src/mesh.cpp
    ${_core}/src/repair.cpp)
  target_include_directories(fuzz_${_format} PRIVATE ${_core}/include ${_core}/src)
  target_compile_options(fuzz_${_format} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(fuzz_${_format} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${_format} PRIVATE formwerk_warnings)
endforeach()
