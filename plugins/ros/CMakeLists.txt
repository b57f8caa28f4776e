# The ROS 1 plugin: bags in and out, and a Baxter execution backend over ROS topics. Built only
# when Debian's ROS 1 packages (packages.txt) are installed; otherwise skipped with a note.
find_package(roscpp CONFIG QUIET)
find_package(rosbag_storage CONFIG QUIET)
find_package(std_msgs CONFIG QUIET)
find_package(geometry_msgs CONFIG QUIET)
find_package(sensor_msgs CONFIG QUIET)
find_package(gencpp CONFIG QUIET)
find_program(PIPE_ROS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, which has genmsg
set(_ros_msg_dirs /usr/share/std_msgs/msg /usr/share/geometry_msgs/msg)
foreach(_dir ${_ros_msg_dirs})
  if(NOT EXISTS ${_dir})
    set(_ros_missing_msgs ${_dir})
  endif()
endforeach()
if(NOT (roscpp_FOUND AND rosbag_storage_FOUND AND std_msgs_FOUND AND geometry_msgs_FOUND AND sensor_msgs_FOUND
        AND gencpp_FOUND AND PIPE_ROS_PYTHON) OR _ros_missing_msgs)
  message(STATUS "ros plugin: skipped (ROS 1 packages of plugins/ros/packages.txt missing; scripts/setup.sh installs them)")
  return()
endif()

# Messages of our own (the glove) and Baxter's, generated from msg/ by Debian's gencpp: the
# headers carry the md5 sums a ROS peer checks, so nothing is serialised by hand.
set(PIPE_ROS_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/msg_gen)
set(_ros_iflags
  -Iglove_msgs:${CMAKE_CURRENT_SOURCE_DIR}/msg/glove_msgs
  -Ibaxter_core_msgs:${CMAKE_CURRENT_SOURCE_DIR}/msg/baxter_core_msgs
  -Istd_msgs:/usr/share/std_msgs/msg
  -Igeometry_msgs:/usr/share/geometry_msgs/msg)
set(_ros_headers)
foreach(_msg glove_msgs/Segment glove_msgs/Glove baxter_core_msgs/JointCommand baxter_core_msgs/EndEffectorCommand
        baxter_core_msgs/EndpointState)
  get_filename_component(_pkg ${_msg} DIRECTORY)
  set(_out ${PIPE_ROS_GEN_DIR}/${_msg}.h)
  file(GLOB _pkg_msgs ${CMAKE_CURRENT_SOURCE_DIR}/msg/${_pkg}/*.msg)
  add_custom_command(OUTPUT ${_out}
    COMMAND ${PIPE_ROS_PYTHON} ${GENCPP_BIN} ${CMAKE_CURRENT_SOURCE_DIR}/msg/${_msg}.msg ${_ros_iflags}
            -p ${_pkg} -o ${PIPE_ROS_GEN_DIR}/${_pkg} -e ${GENCPP_TEMPLATE_DIR}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msg/${_msg}.msg ${_pkg_msgs} ${GENCPP_BIN}
    COMMENT "gencpp ${_msg}")
  list(APPEND _ros_headers ${_out})
endforeach()
add_custom_target(pipe_ros_messages DEPENDS ${_ros_headers})

add_library(pipe_ros_lib STATIC
  src/bag_io.cpp
  src/glove_bag.cpp
  src/vicon_bag.cpp
  src/robot_bag.cpp
  src/ros_node.cpp
  src/baxter_executor.cpp)
add_dependencies(pipe_ros_lib pipe_ros_messages)
target_include_directories(pipe_ros_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(pipe_ros_lib SYSTEM PUBLIC ${PIPE_ROS_GEN_DIR} ${roscpp_INCLUDE_DIRS}
  ${rosbag_storage_INCLUDE_DIRS} ${std_msgs_INCLUDE_DIRS} ${geometry_msgs_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS})
target_link_libraries(pipe_ros_lib PUBLIC pipe::sdk pipe::vocab ${roscpp_LIBRARIES} ${rosbag_storage_LIBRARIES})

set(ROS_STAGES stages/bag_stages.cpp stages/backend_stage.cpp)
pipe_add_plugin(ros SOURCES stages/plugin.cpp ${ROS_STAGES} LIBRARIES pipe_ros_lib)

if(PIPE_BUILD_TESTS)
  pipe_add_test(test_ros_bags SOURCES tests/test_bags.cpp ${ROS_STAGES} LIBRARIES pipe_ros_lib pipe::testing)
  # The robot the integration test drives: a node that follows the joint commands.
  add_executable(pipe_ros_fake_baxter tests/fake_baxter.cpp)
  target_link_libraries(pipe_ros_fake_baxter PRIVATE pipe_ros_lib)
  set_target_properties(pipe_ros_fake_baxter PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  pipe_add_test(test_ros_executor SOURCES tests/test_executor.cpp tests/ros_master.cpp ${ROS_STAGES}
    LIBRARIES pipe_ros_lib pipe::testing)
  add_dependencies(test_ros_executor pipe_ros_fake_baxter)
  target_compile_definitions(test_ros_executor PRIVATE
    PIPE_ROS_FAKE_BAXTER="$<TARGET_FILE:pipe_ros_fake_baxter>")
endif()
