# lod: adaptive billboard clouds for botanical trees (thesis chapter 3). Depends on core only.
add_library(lod STATIC src/evaluation.cpp src/tree_parts.cpp src/billboard.cpp src/skeleton.cpp src/billboard_cloud.cpp src/billboard_atlas.cpp src/baselines.cpp src/options.cpp)
add_library(formwerk::lod ALIAS lod)
target_include_directories(lod PUBLIC include)
target_link_libraries(lod PUBLIC core PRIVATE formwerk_warnings)
set_target_properties(lod PROPERTIES POSITION_INDEPENDENT_CODE ON)
