# pipe_add_test(NAME SOURCES file... [LIBRARIES lib...])
#
# A GoogleTest executable registered with ctest. Tests find the real data through
# PIPE_SHARED_DIR (the `shared` folder beside the checkout), the built `pipe` through
# PIPE_BINARY, and the repository through PIPE_SOURCE_DIR: environment variables of those
# names, or the values this build was configured with; see tests/support/test_env.h.
set(PIPE_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared CACHE PATH "The shared data folder beside the checkout")
function(pipe_add_test NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  target_link_libraries(${NAME} PRIVATE GTest::gtest GTest::gtest_main pipe_test_support ${ARG_LIBRARIES})
  set_target_properties(${NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(${NAME}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 900)
endfunction()
