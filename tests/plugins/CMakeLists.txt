# Deliberately broken plugins for the loader's tests; they live outside the plugin directory.
function(test_plugin NAME SOURCE)
  add_library(${NAME} MODULE ${SOURCE})
  target_link_libraries(${NAME} PRIVATE pipe::sdk)
  set_target_properties(${NAME} PROPERTIES PREFIX "" OUTPUT_NAME ${NAME} LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
test_plugin(test_plugin_bad_abi bad_abi.cpp)
test_plugin(test_plugin_bad_build_id bad_build_id.cpp)
test_plugin(test_plugin_no_symbol no_symbol.cpp)
# One bad descriptor field each (bad_descriptor.cpp's BAD_FIELD).
set(field 0)
foreach(bad IN ITEMS null_build_id null_name empty_version null_register)
  math(EXPR field "${field} + 1")
  test_plugin(test_plugin_${bad} bad_descriptor.cpp)
  target_compile_definitions(test_plugin_${bad} PRIVATE BAD_FIELD=${field})
endforeach()
test_plugin(test_plugin_dup_a duplicate.cpp)
test_plugin(test_plugin_dup_b duplicate.cpp)

# Stages that leave every kind of artifact the run report shows; in a folder of its own so
# `--plugin-path` loads it without the broken plugins above.
test_plugin(test_plugin_artifacts report_artifacts.cpp)
set_target_properties(test_plugin_artifacts PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/artifacts)

# A second version of the example plugin (another contract for example.scale), for the registry
# cache's test that a replaced plugin's cached specs are not used; in a folder of its own.
test_plugin(test_plugin_example_changed example_changed.cpp)
set_target_properties(test_plugin_example_changed PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/changed)

# A stage reporting ctx.threads(), for `pipe exec --threads`; in a folder of its own.
test_plugin(test_plugin_threads threads.cpp)
set_target_properties(test_plugin_threads PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/threads)

# A stage whose table changes with its seed, for `pipe run --seeds`; in a folder of its own.
test_plugin(test_plugin_seed_tables seed_tables.cpp)
set_target_properties(test_plugin_seed_tables PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/seed_tables)
