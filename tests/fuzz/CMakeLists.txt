# libFuzzer targets for the text/binary readers. Configure with clang and FORMWERK_FUZZ=ON:
#   CC=clang CXX=clang++ cmake -S . -B build/fuzz -DFORMWERK_FUZZ=ON
# (scripts/test does this and runs each target for a bounded time).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer)")
endif()
set(_core ${CMAKE_SOURCE_DIR}/cpp/core)
foreach(_format obj ply stl off)
  add_executable(fuzz_${_format} fuzz_${_format}.cpp ${_core}/src/io_${_format}.cpp ${_core}/src/mesh.cpp
    ${_core}/src/repair.cpp ${_core}/src/references.cpp ${_core}/src/stb_image.cpp)
  target_include_directories(fuzz_${_format} PRIVATE ${_core}/include ${_core}/src)
  target_include_directories(fuzz_${_format} SYSTEM PRIVATE /usr/include/stb)
  target_compile_options(fuzz_${_format} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(fuzz_${_format} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${_format} PRIVATE formwerk_warnings)
endforeach()

# The glTF/GLB reader with everything it calls: the other readers (through read_mesh), tinygltf,
# stb_image, and Debian's Draco and meshoptimizer decoders.
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)
add_executable(fuzz_gltf fuzz_gltf.cpp ${_core}/src/io.cpp ${_core}/src/io_obj.cpp ${_core}/src/io_ply.cpp
  ${_core}/src/io_stl.cpp ${_core}/src/io_off.cpp ${_core}/src/io_gltf.cpp ${_core}/src/gltf_codecs.cpp
  ${_core}/src/mesh.cpp ${_core}/src/repair.cpp ${_core}/src/parallel.cpp ${_core}/src/transform.cpp
  ${_core}/src/references.cpp ${_core}/src/stb_image.cpp)
target_include_directories(fuzz_gltf PRIVATE ${_core}/include ${_core}/src)
target_include_directories(fuzz_gltf SYSTEM PRIVATE /usr/include/stb)
target_compile_options(fuzz_gltf PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(fuzz_gltf PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_gltf PRIVATE formwerk_warnings draco::draco_static meshoptimizer::meshoptimizer)
set_source_files_properties(${_core}/src/io_gltf.cpp ${_core}/src/gltf_codecs.cpp PROPERTIES COMPILE_OPTIONS "-Wno-pedantic")
