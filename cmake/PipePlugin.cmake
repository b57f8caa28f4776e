# pipe_add_plugin(NAME SOURCES file... [LIBRARIES lib...] [NO_INSTALL])
#
# Builds a plugin as one shared object, pipe-NAME.so, that `pipe` loads with dlopen. Inside the
# pipe build it lands in the build's plugin directory, which `pipe` finds without any
# environment variable; in a plugin's own project (after find_package(pipe)) it lands in that
# build directory, to be found through PIPE_PLUGIN_PATH or --plugin-path. Plugins link the SDK
# and the shared vocabulary, never each other.
function(pipe_add_plugin NAME)
  cmake_parse_arguments(ARG "NO_INSTALL" "" "SOURCES;LIBRARIES" ${ARGN})
  set(target pipe_plugin_${NAME})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE pipe::sdk pipe::vocab ${ARG_LIBRARIES})
  target_compile_features(${target} PRIVATE cxx_std_17)
  if(DEFINED PIPE_PLUGIN_SUBDIR AND TARGET pipe_cli)
    set(output_dir ${PROJECT_BINARY_DIR}/${PIPE_PLUGIN_SUBDIR})
  else()
    set(output_dir ${CMAKE_CURRENT_BINARY_DIR}/plugins)
  endif()
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME pipe-${NAME}
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${output_dir}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    INSTALL_RPATH "$ORIGIN/../..")
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION lib/pipe/plugins)
  endif()
endfunction()
