# pipe_add_plugin(NAME SOURCES file... [LIBRARIES lib...])
#
# Builds plugins/<NAME> as one shared object that `pipe` loads with dlopen. The file lands in the
# build's plugin directory (found by `pipe` without any environment variable) and is installed
# beside the core library. Plugins link the SDK and the shared vocabulary, never each other.
function(pipe_add_plugin NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  set(target pipe_plugin_${NAME})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE pipe::sdk pipe::vocab ${ARG_LIBRARIES})
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME pipe-${NAME}
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${PIPE_PLUGIN_SUBDIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    INSTALL_RPATH "$ORIGIN/../..")
  target_compile_definitions(${target} PRIVATE PIPE_PLUGIN_NAME="${NAME}")
  install(TARGETS ${target} LIBRARY DESTINATION ${PIPE_PLUGIN_SUBDIR})
endfunction()
