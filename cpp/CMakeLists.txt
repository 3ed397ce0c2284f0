add_subdirectory(third_party/tetgen)
add_subdirectory(core)
add_subdirectory(lod)
# Later issues add: stylize, gestalt, growth (each depends on core only).
