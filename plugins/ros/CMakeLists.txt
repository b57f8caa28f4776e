# The ROS 1 plugin: bags in and out, and a Baxter execution backend over ROS topics. Built only
# when Debian's ROS 1 packages (packages.txt) are installed; otherwise skipped with a note.
include(${CMAKE_CURRENT_SOURCE_DIR}/ros_packages.cmake)
if(NOT PIPE_ROS_FOUND)
  message(STATUS "ros plugin: skipped (ROS 1 packages of plugins/ros/packages.txt missing; scripts/setup.sh installs them)")
  return()
endif()

add_library(pipe_ros_lib STATIC
  src/bag_io.cpp
  src/bag_check.cpp
  src/resample.cpp
  src/glove_bag.cpp
  src/vicon_bag.cpp
  src/robot_bag.cpp
  src/ros_node.cpp
  src/baxter_executor.cpp)
add_dependencies(pipe_ros_lib pipe_ros_messages)
target_include_directories(pipe_ros_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/stages)
target_include_directories(pipe_ros_lib SYSTEM PUBLIC ${PIPE_ROS_INCLUDE_DIRS})
target_link_libraries(pipe_ros_lib PUBLIC pipe::sdk pipe::vocab ${PIPE_ROS_LIBRARIES})

set(ROS_STAGES stages/bag_stages.cpp stages/backend_stage.cpp)
pipe_add_plugin(ros SOURCES stages/plugin.cpp ${ROS_STAGES} LIBRARIES pipe_ros_lib)

if(PIPE_BUILD_TESTS)
  # Bags of our writer, of Python's rosbag in the drivers' layouts (tests/driver_bag.py), resampling.
  pipe_add_test(test_ros_bags SOURCES tests/test_bags.cpp tests/test_bag_check.cpp tests/test_driver_bags.cpp tests/test_resample.cpp
    tests/ros_master.cpp ${ROS_STAGES} LIBRARIES pipe_ros_lib pipe::testing)
  # The robot the integration test drives: a node that follows the joint commands.
  add_executable(pipe_ros_fake_baxter tests/fake_baxter.cpp)
  target_link_libraries(pipe_ros_fake_baxter PRIVATE pipe_ros_lib)
  set_target_properties(pipe_ros_fake_baxter PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  pipe_add_test(test_ros_executor SOURCES tests/test_executor.cpp tests/ros_master.cpp ${ROS_STAGES}
    LIBRARIES pipe_ros_lib pipe::testing)
  # One test runs `pipe` with the baxter plugin on this backend.
  add_dependencies(test_ros_executor pipe_ros_fake_baxter pipe_cli pipe_plugin_ros)
  if(TARGET pipe_plugin_baxter)
    add_dependencies(test_ros_executor pipe_plugin_baxter)
  endif()
  # pipelines/examples/ros.yaml end to end: the simulated demonstrator and trial through bags.
  pipe_add_test(test_ros_example SOURCES tests/test_example.cpp tests/ros_master.cpp LIBRARIES pipe::vocab)
  target_include_directories(test_ros_example PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  add_dependencies(test_ros_example pipe_cli pipe_plugin_ros)
  foreach(_plugin glove mocap baxter)
    if(TARGET pipe_plugin_${_plugin})
      add_dependencies(test_ros_example pipe_plugin_${_plugin})
    endif()
  endforeach()
  # Issue 17's acceptance: mirroring-bags.yaml and compatibility-bags.yaml on driver-style bags.
  pipe_add_test(test_ros_pipelines SOURCES tests/test_bag_pipelines.cpp tests/ros_master.cpp LIBRARIES pipe_ros_lib)
  target_include_directories(test_ros_pipelines PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  add_dependencies(test_ros_pipelines pipe_cli pipe_plugin_ros)
  foreach(_plugin glove mocap baxter cluster qlearn grammar fem nn)
    if(TARGET pipe_plugin_${_plugin})
      add_dependencies(test_ros_pipelines pipe_plugin_${_plugin})
    endif()
  endforeach()
  target_compile_definitions(test_ros_executor PRIVATE
    PIPE_ROS_FAKE_BAXTER="$<TARGET_FILE:pipe_ros_fake_baxter>")
endif()
