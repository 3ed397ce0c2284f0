# core: the mesh struct, file formats, repair, normalisation, PCA, spatial queries, rasterisation,
# direction sampling, tetrahedralisation and sample models. Every module depends on it alone.
add_library(core STATIC
  src/mesh.cpp src/random.cpp
  src/io.cpp src/references.cpp src/stb_image.cpp src/io_obj.cpp src/io_ply.cpp src/io_stl.cpp src/io_off.cpp src/io_gltf.cpp src/gltf_codecs.cpp
  src/repair.cpp src/normalize.cpp src/pca.cpp src/sphere_sampling.cpp src/samples.cpp src/samples_growth.cpp
  src/rasterizer.cpp src/aabb_tree.cpp src/tetrahedralize.cpp src/describe.cpp
  src/transform.cpp src/tree_generator.cpp src/parallel.cpp src/surface_sampling.cpp src/zip.cpp src/self_intersection.cpp src/remesh.cpp src/decimate.cpp src/options.cpp src/core_options.cpp)
add_library(formwerk::core ALIAS core)
target_include_directories(core PUBLIC include)
target_link_libraries(core PUBLIC formwerk_thirdparty PRIVATE formwerk_warnings tetgen formwerk_codecs)
set_target_properties(core PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(NOT EMSCRIPTEN)
  find_package(Threads REQUIRED)
  target_link_libraries(core PUBLIC Threads::Threads)
endif()
# Third-party headers with many warnings compile in their own translation units.
set_source_files_properties(src/io_gltf.cpp src/gltf_codecs.cpp PROPERTIES COMPILE_OPTIONS "-Wno-pedantic")
# Eigen 4x4 quadric matrices inside CGAL's Garland-Heckbert policies trip GCC's flow analysis.
set_source_files_properties(src/decimate.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
