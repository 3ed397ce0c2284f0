# gestalt: Gestalt-space grouping and sketch-driven abstraction (thesis chapter 5). Depends on core only.
add_library(gestalt STATIC src/label_costs.cpp src/elements.cpp src/proximity_graph.cpp src/candidates.cpp src/grouping.cpp src/visibility.cpp src/evaluation.cpp src/scenes.cpp src/operators.cpp src/sketch.cpp src/abstraction.cpp src/transfer.cpp src/options.cpp)
add_library(formwerk::gestalt ALIAS gestalt)
target_include_directories(gestalt PUBLIC include)
target_link_libraries(gestalt PUBLIC core PRIVATE formwerk_warnings)
set_target_properties(gestalt PROPERTIES POSITION_INDEPENDENT_CODE ON)
# GCC reports a false maybe-uninitialized inside Boost.Graph's max-flow.
set_source_files_properties(src/label_costs.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
