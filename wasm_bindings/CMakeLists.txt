# formwerk.mjs + formwerk.wasm (Embind, ES module) and the JS wrapper with its declarations.
# The bindings, one file and one EMSCRIPTEN_BINDINGS block per module, as an object library: every
# block is linked (a static library would drop the unreferenced ones).
add_library(formwerk_bindings OBJECT core.cpp lod.cpp gestalt.cpp stylize.cpp growth.cpp)
target_link_libraries(formwerk_bindings PRIVATE core lod gestalt stylize growth formwerk_warnings)
add_executable(formwerk_wasm $<TARGET_OBJECTS:formwerk_bindings>)
target_link_libraries(formwerk_wasm PRIVATE core lod gestalt stylize growth formwerk_warnings)
set_target_properties(formwerk_wasm PROPERTIES OUTPUT_NAME formwerk SUFFIX ".mjs"
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_options(formwerk_wasm PRIVATE
  -lembind -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createFormwerkModule
  -sENVIRONMENT=web,worker,node -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB
  -sINITIAL_MEMORY=64MB -sTOTAL_STACK=5MB)
if(FORMWERK_WASM_THREADS)
  # One worker per hardware thread but the caller's (at most 15), started with the module:
  # parallel_for never asks for more (formwerk::default_threads), so a blocked caller never waits
  # for a worker to load. The workers' script is CommonJS; as .cjs it also loads under a
  # package.json that declares ES modules (formwerk.js asks for it by that name).
  target_link_options(formwerk_wasm PRIVATE
    "-sPTHREAD_POOL_SIZE=Math.min(15,Math.max(1,((typeof navigator=='object'&&navigator.hardwareConcurrency)||require('os').cpus().length)-1))"
    -sDEFAULT_PTHREAD_STACK_SIZE=2MB -Wno-pthreads-mem-growth)
  add_custom_command(TARGET formwerk_wasm POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_BINARY_DIR}/formwerk.worker.js ${CMAKE_BINARY_DIR}/formwerk.worker.cjs)
endif()

if(NOT FORMWERK_WASM_THREADS)
  # A test variant with a 64 MB heap (tests/wasm/exports.test.mjs): near the limit, every export is
  # whole or an Error, never cut short.
  add_executable(formwerk_wasm_small_heap $<TARGET_OBJECTS:formwerk_bindings>)
  target_link_libraries(formwerk_wasm_small_heap PRIVATE core lod gestalt stylize growth formwerk_warnings)
  set_target_properties(formwerk_wasm_small_heap PROPERTIES OUTPUT_NAME formwerk-small-heap SUFFIX ".mjs"
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_link_options(formwerk_wasm_small_heap PRIVATE
    -lembind -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createFormwerkModule -sENVIRONMENT=node
    -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=64MB -sINITIAL_MEMORY=16MB -sTOTAL_STACK=5MB)
endif()

# The wrapper and its .d.ts sit beside the module so that `import ... from "build/wasm/formwerk.js"` works.
foreach(_f formwerk.js formwerk.d.ts js/common.js js/mesh.js js/mesh.d.ts js/lod.js js/lod.d.ts js/gestalt.js js/gestalt.d.ts
    js/stylize.js js/stylize.d.ts js/growth.js js/growth.d.ts)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/${_f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${_f} ${CMAKE_BINARY_DIR}/${_f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_f})
  list(APPEND _wrapper_outputs ${CMAKE_BINARY_DIR}/${_f})
endforeach()
add_custom_target(formwerk_js ALL DEPENDS ${_wrapper_outputs})
