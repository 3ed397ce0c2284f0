add_subdirectory(third_party/tetgen)
add_subdirectory(core)
add_subdirectory(lod)
add_subdirectory(gestalt)
add_subdirectory(stylize)
# Later issues add: growth (depends on core only).
