add_executable(formwerk main.cpp args.cpp cmd_core.cpp cmd_lod.cpp cmd_gestalt.cpp cmd_stylize.cpp cmd_growth.cpp)
target_link_libraries(formwerk PRIVATE core lod gestalt stylize growth formwerk_warnings)
