add_library(pipe_test_support STATIC test_env.cpp)
target_include_directories(pipe_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pipe_test_support PUBLIC pipe::sdk GTest::gtest)
