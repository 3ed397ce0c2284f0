add_subdirectory(third_party/tetgen)
add_subdirectory(core)
add_subdirectory(lod)
add_subdirectory(gestalt)
# Later issues add: stylize, growth (each depends on core only).
