# growth: cambial growth on a deformable simplicial complex (thesis chapter 6.3-6.4). Depends on core only.
add_library(growth STATIC src/complex.cpp src/operations.cpp src/growth.cpp src/cracks.cpp src/crack_stress.cpp src/crack_insertion.cpp src/crack_transfer.cpp
  src/crack_polylines.cpp src/crack_geometry.cpp src/options.cpp)
add_library(formwerk::growth ALIAS growth)
target_include_directories(growth PUBLIC include)
target_link_libraries(growth PUBLIC core PRIVATE formwerk_warnings)
set_target_properties(growth PROPERTIES POSITION_INDEPENDENT_CODE ON)
