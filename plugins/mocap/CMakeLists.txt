# The mocap plugin: Vicon rigid-body recordings, gap filling, alignment with the glove, and the
# bottle's object state.
add_library(pipe_mocap_lib STATIC
  src/vicon_sections.cpp
  src/marker_fit.cpp
  src/vicon_csv.cpp
  src/clock_sync.cpp
  src/tracks.cpp
  src/align.cpp
  src/wrist_trajectory.cpp
  src/stages/mocap_stages.cpp)
target_include_directories(pipe_mocap_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pipe_mocap_lib PUBLIC pipe::sdk pipe::vocab)

pipe_add_plugin(mocap SOURCES src/stages/plugin.cpp LIBRARIES pipe_mocap_lib)

if(PIPE_BUILD_TESTS)
  pipe_add_test(test_mocap SOURCES tests/test_vicon.cpp tests/test_clock_sync.cpp tests/test_tracks.cpp tests/test_wrist_trajectory.cpp LIBRARIES pipe_mocap_lib pipe::testing)
endif()
