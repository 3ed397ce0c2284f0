add_executable(formwerk main.cpp)
target_link_libraries(formwerk PRIVATE core lod gestalt stylize growth formwerk_warnings)
