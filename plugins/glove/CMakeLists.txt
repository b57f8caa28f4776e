# The glove plugin: tactile-glove recordings to calibrated hand forces on object meshes, and a
# simulated demonstrator.
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(assimp REQUIRED)

add_library(pipe_glove_lib STATIC
  src/mat_windows.cpp
  src/calibration.cpp
  src/hand_model.cpp
  src/mesh_tools.cpp
  src/projection.cpp
  src/stream_format.cpp
  src/vicon_writer.cpp
  src/simulator.cpp
  src/svg_plot.cpp
  src/recording_lookup.cpp
  src/stream_windows.cpp
  src/pose_param.cpp
  src/demo_scene.cpp
  src/stages/glove_stages.cpp
  src/stages/viewer_stage.cpp)
target_include_directories(pipe_glove_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pipe_glove_lib PUBLIC pipe::sdk pipe::vocab yaml-cpp PkgConfig::MATIO assimp::assimp)

pipe_add_plugin(glove SOURCES src/stages/plugin.cpp LIBRARIES pipe_glove_lib)

if(PIPE_BUILD_TESTS)
  pipe_add_test(test_glove_windows SOURCES tests/test_windows.cpp LIBRARIES pipe_glove_lib)
  pipe_add_test(test_glove_stream_windows SOURCES tests/test_stream_windows.cpp LIBRARIES pipe_glove_lib pipe::testing)
  pipe_add_test(test_glove_calibration SOURCES tests/test_calibration.cpp LIBRARIES pipe_glove_lib)
  pipe_add_test(test_glove_hand_model SOURCES tests/test_hand_model.cpp LIBRARIES pipe_glove_lib)
  pipe_add_test(test_glove_mesh SOURCES tests/test_mesh.cpp LIBRARIES pipe_glove_lib)
  pipe_add_test(test_glove_simulator SOURCES tests/test_simulator.cpp LIBRARIES pipe_glove_lib)
  pipe_add_test(test_glove_stages SOURCES tests/test_stages.cpp LIBRARIES pipe_glove_lib pipe::testing)
  pipe_add_test(test_glove_viewer SOURCES tests/test_viewer.cpp LIBRARIES pipe_glove_lib pipe::testing)
  pipe_add_test(test_glove_codecs SOURCES tests/test_codecs.cpp LIBRARIES pipe::vocab pipe::testing)
endif()
