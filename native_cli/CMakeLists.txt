add_executable(formwerk main.cpp)
target_link_libraries(formwerk PRIVATE core lod formwerk_warnings)
