# formwerk.mjs + formwerk.wasm (Embind, ES module) and the JS wrapper with its declarations.
add_executable(formwerk_wasm bindings.cpp)
target_link_libraries(formwerk_wasm PRIVATE core lod gestalt stylize growth formwerk_warnings)
set_target_properties(formwerk_wasm PROPERTIES OUTPUT_NAME formwerk SUFFIX ".mjs"
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_options(formwerk_wasm PRIVATE
  -lembind -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createFormwerkModule
  -sENVIRONMENT=web,worker,node -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB
  -sINITIAL_MEMORY=64MB -sTOTAL_STACK=5MB)

# The wrapper and its .d.ts sit beside the module so that `import ... from "build/wasm/formwerk.js"` works.
foreach(_f formwerk.js formwerk.d.ts)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/${_f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${_f} ${CMAKE_BINARY_DIR}/${_f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_f})
  list(APPEND _wrapper_outputs ${CMAKE_BINARY_DIR}/${_f})
endforeach()
add_custom_target(formwerk_js ALL DEPENDS ${_wrapper_outputs})
