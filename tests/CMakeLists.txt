# Core engine tests. Plugin tests live beside each plugin, in plugins/<name>/tests/.
add_subdirectory(plugins)

pipe_add_test(test_core
  SOURCES
    core/test_stages.cpp
    core/validation_test.cpp
    core/matrix_test.cpp
    core/seed_sweep_test.cpp
    core/plugin_loading_test.cpp
    core/registry_cache_test.cpp
    core/cached_specs_test.cpp
    core/scheduling_test.cpp
    core/cache_test.cpp
    core/values_test.cpp
    core/parallel_test.cpp
    core/implementation_test.cpp
    core/cli_test.cpp
    core/harness_test.cpp
    core/report_test.cpp
    core/report_browser_test.cpp
    core/scene_page_test.cpp
    core/scene_page_browser_test.cpp
    core/blas_threads_test.cpp
    core/plot_test.cpp
    core/progress_test.cpp
    core/hostile_graph_test.cpp
    core/process_test.cpp
    core/immutability_test.cpp
    core/limits_test.cpp
    core/plugin_build_test.cpp
  LIBRARIES pipe::engine pipe::testing)
target_link_libraries(test_core PRIVATE GTest::gmock)
target_compile_definitions(test_core PRIVATE
  PIPE_TEST_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugins"
  PIPE_BUILT_PLUGIN_DIR="${PROJECT_BINARY_DIR}/${PIPE_PLUGIN_SUBDIR}"
  PIPE_TEST_CMAKE="${CMAKE_COMMAND}")
add_dependencies(test_core pipe_cli pipe_plugin_example test_plugin_bad_abi test_plugin_no_symbol test_plugin_bad_build_id
                 test_plugin_dup_a test_plugin_dup_b test_plugin_artifacts test_plugin_null_build_id test_plugin_null_name
                 test_plugin_empty_version test_plugin_null_register test_plugin_example_changed test_plugin_threads
                 test_plugin_seed_tables)

# Installs pipe into a temporary prefix, builds docs/example-plugin against it with
# find_package(pipe), and runs it through PIPE_PLUGIN_PATH.
add_test(NAME out_of_tree_plugin
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_plugin.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(out_of_tree_plugin PROPERTIES TIMEOUT 600)

add_test(NAME example_plugin_in_every_build
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/example_plugin_in_every_build.sh ${PROJECT_SOURCE_DIR})

# The paper pipelines end to end through `pipe` (needs the plugins).
if(PIPE_BUILD_PLUGINS)
  pipe_add_test(test_pipelines SOURCES pipelines/pipelines_test.cpp pipelines/viewer_test.cpp LIBRARIES pipe::sdk)
  add_dependencies(test_pipelines pipe_cli)
endif()

# kill -9 at random moments, then a run to the end on the same cache: outputs byte-identical to
# an uninterrupted run, and every cache entry intact (issue 24, item 5). Needs the plugins.
if(PIPE_BUILD_PLUGINS)
  add_test(NAME kill_and_resume
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kill_and_resume.sh $<TARGET_FILE:pipe_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(kill_and_resume PROPERTIES TIMEOUT 900)
endif()
