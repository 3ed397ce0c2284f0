# stylize: non-realistic 3D stylization with fill patterns (thesis chapter 4). Depends on core only.
add_library(stylize STATIC src/segments.cpp src/analysis.cpp src/patterns.cpp src/stylizer.cpp src/evaluation.cpp src/options.cpp
  src/distance_field.cpp src/growth_patterns.cpp src/printing.cpp src/repetition.cpp)
add_library(formwerk::stylize ALIAS stylize)
target_include_directories(stylize PUBLIC include)
target_link_libraries(stylize PUBLIC core PRIVATE formwerk_warnings)
set_target_properties(stylize PROPERTIES POSITION_INDEPENDENT_CODE ON)
