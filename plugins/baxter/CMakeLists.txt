# The Baxter plugin: robot model, primitives, planners, simulated bottle world, evaluation.
add_library(pipe_baxter_lib STATIC
  src/kinematics.cpp
  src/ik.cpp
  src/spline.cpp
  src/primitives.cpp
  src/trajectory_builder.cpp
  src/world_config.cpp
  src/bottle_sim.cpp
  src/action_runner.cpp
  src/recordings.cpp)
target_include_directories(pipe_baxter_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pipe_baxter_lib PUBLIC pipe::sdk pipe::vocab yaml-cpp)

if(PIPE_BUILD_TESTS)
  pipe_add_test(test_baxter_robot SOURCES tests/test_kinematics.cpp tests/test_trajectory.cpp LIBRARIES pipe_baxter_lib)
  pipe_add_test(test_baxter_world SOURCES tests/test_world.cpp tests/test_sensor.cpp LIBRARIES pipe_baxter_lib)
endif()
