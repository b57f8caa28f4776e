# The algorithms live in a static library that the plugin, its tests and its benchmark link.
file(GLOB PIPE_GRAMMAR_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/pipe_grammar/*.cpp)
add_library(pipe_grammar_lib STATIC ${PIPE_GRAMMAR_LIB_SOURCES})
target_include_directories(pipe_grammar_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(pipe_grammar_lib PUBLIC pipe::sdk pipe::vocab)

pipe_add_plugin(grammar SOURCES stages/plugin.cpp LIBRARIES pipe_grammar_lib)

if(PIPE_BUILD_TESTS)
  file(GLOB PIPE_GRAMMAR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  foreach(_src IN LISTS PIPE_GRAMMAR_TEST_SOURCES)
    get_filename_component(_name ${_src} NAME_WE)
    pipe_add_test(test_grammar_${_name} SOURCES ${_src} LIBRARIES pipe_grammar_lib pipe::testing)
  endforeach()
endif()
