# libFuzzer targets (fuzz/README.md), built only with -DPIPE_FUZZ=ON and clang. Each target
# compiles the reader sources it fuzzes rather than linking its plugin's library, so this build
# compiles the readers and the core, not the simulators, solvers and networks around them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PIPE_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(PIPE_FUZZ_SECONDS 6 CACHE STRING "How long the test suite runs each fuzz target")

add_library(pipe_fuzz_input STATIC fuzz_input.cpp)
target_include_directories(pipe_fuzz_input PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

set(_plugins ${PROJECT_SOURCE_DIR}/plugins)

# pipe_add_fuzz_target(NAME SOURCES file... [LIBRARIES lib...] [INCLUDES dir...])
# Builds fuzz_NAME from targets/NAME.cpp and the given reader sources, and a test that runs it
# for PIPE_FUZZ_SECONDS from its seeds in seeds/NAME (fuzz/run_target.sh).
function(pipe_add_fuzz_target NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;INCLUDES" ${ARGN})
  add_executable(fuzz_${NAME} targets/${NAME}.cpp ${ARG_SOURCES})
  target_include_directories(fuzz_${NAME} PRIVATE ${ARG_INCLUDES})
  target_link_libraries(fuzz_${NAME} PRIVATE pipe_fuzz_input pipe::sdk pipe::vocab ${ARG_LIBRARIES})
  target_link_options(fuzz_${NAME} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_test(NAME fuzz_${NAME} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_target.sh $<TARGET_FILE:fuzz_${NAME}> ${PIPE_FUZZ_SECONDS})
  set_tests_properties(fuzz_${NAME} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

# The engine's graph files, validation, value types and value files; not its runner, cache and
# report, which the whole engine library would compile too.
set(_engine ${PROJECT_SOURCE_DIR}/core/src/engine)
add_library(pipe_fuzz_engine STATIC
  ${_engine}/pipeline_file.cpp ${_engine}/identifier.cpp ${_engine}/params.cpp ${_engine}/diagnostics.cpp ${_engine}/graph.cpp
  ${_engine}/matrix.cpp   ${_engine}/host_registry.cpp ${_engine}/core_types.cpp ${_engine}/implementation_codec.cpp ${_engine}/value_files.cpp
  ${_engine}/stage_limits.cpp ${_engine}/data_root.cpp ${_engine}/seed_sweep.cpp)
target_include_directories(pipe_fuzz_engine PUBLIC ${_engine})
target_link_libraries(pipe_fuzz_engine PUBLIC pipe::sdk pipe::vocab yaml-cpp PkgConfig::XXHASH)
target_compile_definitions(pipe_fuzz_engine PUBLIC PIPE_VERSION="${PROJECT_VERSION}")
pipe_add_fuzz_target(graph_file LIBRARIES pipe_fuzz_engine)
pipe_add_fuzz_target(value_codecs LIBRARIES pipe_fuzz_engine)
pipe_add_fuzz_target(npy)

pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(assimp REQUIRED)
pipe_add_fuzz_target(glove_stream SOURCES ${_plugins}/glove/src/stream_format.cpp INCLUDES ${_plugins}/glove/src)
pipe_add_fuzz_target(mat_windows SOURCES ${_plugins}/glove/src/mat_windows.cpp INCLUDES ${_plugins}/glove/src
  LIBRARIES PkgConfig::MATIO)
pipe_add_fuzz_target(mesh_files SOURCES ${_plugins}/glove/src/mesh_tools.cpp INCLUDES ${_plugins}/glove/src
  LIBRARIES assimp::assimp yaml-cpp)

pipe_add_fuzz_target(vicon_csv
  SOURCES ${_plugins}/mocap/src/vicon_csv.cpp ${_plugins}/mocap/src/vicon_sections.cpp ${_plugins}/mocap/src/marker_fit.cpp
  INCLUDES ${_plugins}/mocap/src)

pipe_add_fuzz_target(tetgen_files SOURCES ${_plugins}/fem/src/tetgen_files.cpp INCLUDES ${_plugins}/fem/src)

pipe_add_fuzz_target(robot_recording SOURCES ${_plugins}/baxter/src/recordings.cpp INCLUDES ${_plugins}/baxter/src)
pipe_add_fuzz_target(robot_trial_csv SOURCES ${_plugins}/nn/src/robot_csv.cpp ${_plugins}/nn/src/actions.cpp
  INCLUDES ${_plugins}/nn/src)

set(_grammar_readers ${_plugins}/grammar/lib/pipe_grammar/jaog_format.cpp ${_plugins}/grammar/lib/pipe_grammar/pcfg_format.cpp
  ${_plugins}/grammar/lib/pipe_grammar/text_lines.cpp)
add_library(pipe_fuzz_grammar_readers STATIC ${_grammar_readers})
target_include_directories(pipe_fuzz_grammar_readers PUBLIC ${_plugins}/grammar/lib)
target_link_libraries(pipe_fuzz_grammar_readers PUBLIC pipe::sdk pipe::vocab)
pipe_add_fuzz_target(jaog_grammar LIBRARIES pipe_fuzz_grammar_readers)
pipe_add_fuzz_target(jaog_corpus LIBRARIES pipe_fuzz_grammar_readers)
pipe_add_fuzz_target(pcfg LIBRARIES pipe_fuzz_grammar_readers)

# The bag readers need Debian's ROS 1 (the ros plugin's packages and generated message headers);
# those libraries are linked as Debian built them, uninstrumented. Without ROS the target is left
# out, as the plugin is.
include(${_plugins}/ros/ros_packages.cmake)
if(PIPE_ROS_FOUND)
  set(_ros ${_plugins}/ros/src)
  pipe_add_fuzz_target(rosbag
    SOURCES ${_ros}/bag_io.cpp ${_ros}/bag_check.cpp ${_ros}/resample.cpp ${_ros}/glove_bag.cpp ${_ros}/vicon_bag.cpp ${_ros}/robot_bag.cpp
    INCLUDES ${_ros} LIBRARIES ${PIPE_ROS_LIBRARIES})
  target_include_directories(fuzz_rosbag SYSTEM PRIVATE ${PIPE_ROS_INCLUDE_DIRS})
  add_dependencies(fuzz_rosbag pipe_ros_messages)
else()
  message(STATUS "fuzz: rosbag target skipped (ROS 1 packages of plugins/ros/packages.txt missing)")
endif()
