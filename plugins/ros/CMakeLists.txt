# The ROS 1 plugin: bags in and out, and a Baxter execution backend over ROS topics. Built only
# when Debian's ROS 1 packages (packages.txt) are installed; otherwise skipped with a note.
find_package(roscpp CONFIG QUIET)
# rosbag_storage's CMake config pulls in pluginlib and ament (for its encryption plugins), which
# need more than a plain CMake build has; the library and its headers are found directly.
find_library(PIPE_ROSBAG_STORAGE_LIBRARY rosbag_storage)
find_path(PIPE_ROSBAG_STORAGE_INCLUDE rosbag/bag.h)
find_library(PIPE_CONSOLE_BRIDGE_LIBRARY console_bridge)
# rosbag/bag.h includes Debian's pluginlib, whose headers live one level down per package.
set(PIPE_ROSBAG_HEADER_DIRS)
foreach(_header pluginlib/class_loader.hpp class_loader/class_loader.hpp ament_index_cpp/get_resource.hpp
        rcpputils/shared_library.hpp rcutils/logging_macros.h)
  string(REPLACE "/" "_" _var "PIPE_INC_${_header}")
  string(REPLACE "." "_" _var "${_var}")
  get_filename_component(_pkg ${_header} DIRECTORY)
  find_path(${_var} ${_header} PATHS /usr/include/${_pkg} NO_DEFAULT_PATH)
  if(NOT ${_var})
    set(PIPE_ROSBAG_STORAGE_INCLUDE ${_var}-NOTFOUND)
  endif()
  list(APPEND PIPE_ROSBAG_HEADER_DIRS ${${_var}})
endforeach()
find_package(std_msgs CONFIG QUIET)
find_package(geometry_msgs CONFIG QUIET)
find_package(sensor_msgs CONFIG QUIET)
# gencpp's own CMake config needs catkin; its generator script and templates are used directly.
find_file(PIPE_GENCPP_BIN gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH)
find_path(PIPE_GENCPP_TEMPLATE_DIR msg.h.template PATHS /usr/share/gencpp NO_DEFAULT_PATH)
find_program(PIPE_ROS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, which has genmsg
set(_ros_msg_dirs /usr/share/std_msgs/msg /usr/share/geometry_msgs/msg)
foreach(_dir ${_ros_msg_dirs})
  if(NOT EXISTS ${_dir})
    set(_ros_missing_msgs ${_dir})
  endif()
endforeach()
if(NOT (roscpp_FOUND AND PIPE_ROSBAG_STORAGE_LIBRARY AND PIPE_ROSBAG_STORAGE_INCLUDE AND PIPE_CONSOLE_BRIDGE_LIBRARY AND std_msgs_FOUND AND geometry_msgs_FOUND AND sensor_msgs_FOUND
        AND PIPE_GENCPP_BIN AND PIPE_GENCPP_TEMPLATE_DIR AND PIPE_ROS_PYTHON) OR _ros_missing_msgs)
  message(STATUS "ros plugin: skipped (ROS 1 packages of plugins/ros/packages.txt missing; scripts/setup.sh installs them)")
  return()
endif()

# The glove driver's and Baxter's messages (not in Debian) and tf2's TFMessage (Debian's
# libtf2-msgs-dev would be one more package for one line), generated from msg/ by Debian's
# gencpp: the headers carry the md5 sums a ROS peer checks, so nothing is serialised by hand.
set(PIPE_ROS_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/msg_gen)
set(_ros_iflags
  -Ifsr_glove:${CMAKE_CURRENT_SOURCE_DIR}/msg/fsr_glove
  -Ibaxter_core_msgs:${CMAKE_CURRENT_SOURCE_DIR}/msg/baxter_core_msgs
  -Itf2_msgs:${CMAKE_CURRENT_SOURCE_DIR}/msg/tf2_msgs
  -Istd_msgs:/usr/share/std_msgs/msg
  -Igeometry_msgs:/usr/share/geometry_msgs/msg)
set(_ros_headers)
foreach(_msg fsr_glove/glove_segment fsr_glove/glove baxter_core_msgs/JointCommand baxter_core_msgs/EndEffectorCommand
        baxter_core_msgs/EndpointState tf2_msgs/TFMessage)
  get_filename_component(_pkg ${_msg} DIRECTORY)
  set(_out ${PIPE_ROS_GEN_DIR}/${_msg}.h)
  file(GLOB _pkg_msgs ${CMAKE_CURRENT_SOURCE_DIR}/msg/${_pkg}/*.msg)
  add_custom_command(OUTPUT ${_out}
    COMMAND ${PIPE_ROS_PYTHON} ${PIPE_GENCPP_BIN} ${CMAKE_CURRENT_SOURCE_DIR}/msg/${_msg}.msg ${_ros_iflags}
            -p ${_pkg} -o ${PIPE_ROS_GEN_DIR}/${_pkg} -e ${PIPE_GENCPP_TEMPLATE_DIR}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msg/${_msg}.msg ${_pkg_msgs} ${PIPE_GENCPP_BIN}
    COMMENT "gencpp ${_msg}")
  list(APPEND _ros_headers ${_out})
endforeach()
add_custom_target(pipe_ros_messages DEPENDS ${_ros_headers})

add_library(pipe_ros_lib STATIC
  src/bag_io.cpp
  src/resample.cpp
  src/glove_bag.cpp
  src/vicon_bag.cpp
  src/robot_bag.cpp
  src/ros_node.cpp
  src/baxter_executor.cpp)
add_dependencies(pipe_ros_lib pipe_ros_messages)
target_include_directories(pipe_ros_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/stages)
target_include_directories(pipe_ros_lib SYSTEM PUBLIC ${PIPE_ROS_GEN_DIR} ${roscpp_INCLUDE_DIRS}
  ${PIPE_ROSBAG_STORAGE_INCLUDE} ${PIPE_ROSBAG_HEADER_DIRS} ${std_msgs_INCLUDE_DIRS} ${geometry_msgs_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS})
target_link_libraries(pipe_ros_lib PUBLIC pipe::sdk pipe::vocab ${roscpp_LIBRARIES} ${PIPE_ROSBAG_STORAGE_LIBRARY}
  ${PIPE_CONSOLE_BRIDGE_LIBRARY})

set(ROS_STAGES stages/bag_stages.cpp stages/backend_stage.cpp)
pipe_add_plugin(ros SOURCES stages/plugin.cpp ${ROS_STAGES} LIBRARIES pipe_ros_lib)

if(PIPE_BUILD_TESTS)
  # Bags of our writer, of Python's rosbag in the drivers' layouts (tests/driver_bag.py), resampling.
  pipe_add_test(test_ros_bags SOURCES tests/test_bags.cpp tests/test_driver_bags.cpp tests/test_resample.cpp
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
