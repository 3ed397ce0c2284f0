find_package(GTest REQUIRED)
add_executable(core_tests
  core/io_test.cpp core/zip_test.cpp core/repair_test.cpp core/geometry_test.cpp core/rasterizer_test.cpp
  core/aabb_tree_test.cpp core/tetrahedralize_test.cpp core/samples_test.cpp core/tree_generator_test.cpp
  core/real_models_test.cpp core/io_hostile_test.cpp core/options_test.cpp)
target_include_directories(core_tests PRIVATE .)
target_link_libraries(core_tests PRIVATE core formwerk_warnings GTest::gtest GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE FORMWERK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(lod_tests lod/evaluation_test.cpp lod/tree_parts_test.cpp lod/billboard_test.cpp lod/skeleton_test.cpp lod/billboard_cloud_test.cpp lod/baselines_test.cpp)
target_include_directories(lod_tests PRIVATE .)
target_link_libraries(lod_tests PRIVATE lod formwerk_warnings GTest::gtest GTest::gtest_main)
add_executable(gestalt_tests gestalt/label_costs_test.cpp gestalt/elements_test.cpp gestalt/grouping_test.cpp gestalt/scenes_test.cpp gestalt/operators_test.cpp gestalt/sketch_test.cpp gestalt/abstraction_test.cpp gestalt/transfer_test.cpp)
target_include_directories(gestalt_tests PRIVATE .)
target_link_libraries(gestalt_tests PRIVATE gestalt formwerk_warnings GTest::gtest GTest::gtest_main)
add_executable(stylize_tests stylize/analysis_test.cpp stylize/patterns_test.cpp stylize/growth_patterns_test.cpp
  stylize/repetition_test.cpp)
target_include_directories(stylize_tests PRIVATE .)
target_link_libraries(stylize_tests PRIVATE stylize formwerk_warnings GTest::gtest GTest::gtest_main)
add_executable(growth_tests growth/growth_test.cpp growth/cracks_test.cpp)
target_include_directories(growth_tests PRIVATE .)
target_link_libraries(growth_tests PRIVATE growth formwerk_warnings GTest::gtest GTest::gtest_main)

# The growth benchmark is a plain program (JSON on stdout), run by scripts/bench.
add_executable(growth_bench bench/growth_bench.cpp)
target_link_libraries(growth_bench PRIVATE growth)

include(GoogleTest)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(lod_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(gestalt_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(stylize_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(growth_tests DISCOVERY_TIMEOUT 60)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(core_bench bench/core_bench.cpp)
  target_link_libraries(core_bench PRIVATE core benchmark::benchmark)
endif()
