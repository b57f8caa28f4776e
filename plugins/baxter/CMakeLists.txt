# The Baxter plugin: robot model, primitives, planners, simulated bottle world, evaluation.
# The algorithms live in pipe_baxter_lib, linked by the plugin and by the tests.
add_library(pipe_baxter_lib STATIC
  src/kinematics.cpp
  src/ik.cpp
  src/spline.cpp
  src/primitives.cpp
  src/trajectory_builder.cpp
  src/world_config.cpp
  src/bottle_sim.cpp
  src/gripper_reading.cpp
  src/action_runner.cpp
  src/recordings.cpp
  src/recorded_wrench.cpp
  src/wrench_figure.cpp
  src/mirror_planner.cpp
  src/compat_planner.cpp
  src/episodes.cpp
  src/evaluation.cpp
  src/paper_tables.cpp
  src/trajectory_baseline.cpp
  src/trial_runner.cpp
  src/trial_scene.cpp)
target_include_directories(pipe_baxter_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/stages)
target_link_libraries(pipe_baxter_lib PUBLIC pipe::sdk pipe::vocab yaml-cpp)

set(BAXTER_STAGES
  stages/primitives_stage.cpp
  stages/world_stage.cpp
  stages/mirror_plan_stage.cpp
  stages/trajectory_stage.cpp
  stages/trajectory_baseline_stage.cpp
  stages/execute_stage.cpp
  stages/evaluate_stage.cpp
  stages/trial_viewer_stage.cpp
  stages/recorded_wrench_stage.cpp)
pipe_add_plugin(baxter SOURCES stages/plugin.cpp ${BAXTER_STAGES} LIBRARIES pipe_baxter_lib)

if(PIPE_BUILD_TESTS)
  pipe_add_test(test_baxter_robot SOURCES tests/test_kinematics.cpp tests/test_trajectory.cpp LIBRARIES pipe_baxter_lib)
  pipe_add_test(test_baxter_world SOURCES tests/test_world.cpp tests/test_sensor.cpp tests/test_gripper_reading.cpp tests/test_sensor_noise.cpp tests/test_failure_modes.cpp LIBRARIES pipe_baxter_lib)
  pipe_add_test(test_baxter_planning
    SOURCES tests/test_mirror.cpp tests/test_compat.cpp tests/test_evaluation.cpp tests/test_episodes.cpp
    LIBRARIES pipe_baxter_lib)
  pipe_add_test(test_baxter_stages SOURCES tests/test_stages.cpp ${BAXTER_STAGES} LIBRARIES pipe_baxter_lib pipe::testing)
endif()
