add_subdirectory(third_party/tetgen)
add_subdirectory(core)
# Later issues add: lod, stylize, gestalt, growth (each depends on core only).
