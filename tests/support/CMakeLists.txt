add_library(pipe_test_support STATIC test_env.cpp chromium.cpp browser_check.cpp)
target_include_directories(pipe_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pipe_test_support PUBLIC pipe::sdk GTest::gtest)
target_compile_definitions(pipe_test_support PRIVATE
  PIPE_DEFAULT_SHARED_DIR="${PIPE_SHARED_DIR}"
  PIPE_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PIPE_DEFAULT_BINARY="$<TARGET_FILE:pipe_cli>")
