# Debian's ROS 1 packages (packages.txt) and the generated message headers, for the ros plugin and
# for the fuzz build's rosbag target (fuzz/CMakeLists.txt), which compiles the bag readers without
# the plugin. Sets PIPE_ROS_FOUND; when found, PIPE_ROS_INCLUDE_DIRS, PIPE_ROS_LIBRARIES and the
# target pipe_ros_messages, which generates the headers into PIPE_ROS_GEN_DIR.
set(_ros_plugin_dir ${CMAKE_CURRENT_LIST_DIR})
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
set(PIPE_ROS_FOUND FALSE)
if(NOT (roscpp_FOUND AND PIPE_ROSBAG_STORAGE_LIBRARY AND PIPE_ROSBAG_STORAGE_INCLUDE AND PIPE_CONSOLE_BRIDGE_LIBRARY AND std_msgs_FOUND AND geometry_msgs_FOUND AND sensor_msgs_FOUND
        AND PIPE_GENCPP_BIN AND PIPE_GENCPP_TEMPLATE_DIR AND PIPE_ROS_PYTHON) OR _ros_missing_msgs)
  return()
endif()
set(PIPE_ROS_FOUND TRUE)

# The glove driver's and Baxter's messages (not in Debian) and tf2's TFMessage (Debian's
# libtf2-msgs-dev would be one more package for one line), generated from msg/ by Debian's
# gencpp: the headers carry the md5 sums a ROS peer checks, so nothing is serialised by hand.
set(PIPE_ROS_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/msg_gen)
set(_ros_iflags
  -Ifsr_glove:${_ros_plugin_dir}/msg/fsr_glove
  -Ibaxter_core_msgs:${_ros_plugin_dir}/msg/baxter_core_msgs
  -Itf2_msgs:${_ros_plugin_dir}/msg/tf2_msgs
  -Istd_msgs:/usr/share/std_msgs/msg
  -Igeometry_msgs:/usr/share/geometry_msgs/msg)
set(_ros_headers)
foreach(_msg fsr_glove/glove_segment fsr_glove/glove baxter_core_msgs/JointCommand baxter_core_msgs/EndEffectorCommand
        baxter_core_msgs/EndpointState tf2_msgs/TFMessage)
  get_filename_component(_pkg ${_msg} DIRECTORY)
  set(_out ${PIPE_ROS_GEN_DIR}/${_msg}.h)
  file(GLOB _pkg_msgs ${_ros_plugin_dir}/msg/${_pkg}/*.msg)
  add_custom_command(OUTPUT ${_out}
    COMMAND ${PIPE_ROS_PYTHON} ${PIPE_GENCPP_BIN} ${_ros_plugin_dir}/msg/${_msg}.msg ${_ros_iflags}
            -p ${_pkg} -o ${PIPE_ROS_GEN_DIR}/${_pkg} -e ${PIPE_GENCPP_TEMPLATE_DIR}
    DEPENDS ${_ros_plugin_dir}/msg/${_msg}.msg ${_pkg_msgs} ${PIPE_GENCPP_BIN}
    COMMENT "gencpp ${_msg}")
  list(APPEND _ros_headers ${_out})
endforeach()
add_custom_target(pipe_ros_messages DEPENDS ${_ros_headers})


set(PIPE_ROS_INCLUDE_DIRS ${PIPE_ROS_GEN_DIR} ${roscpp_INCLUDE_DIRS} ${PIPE_ROSBAG_STORAGE_INCLUDE} ${PIPE_ROSBAG_HEADER_DIRS}
  ${std_msgs_INCLUDE_DIRS} ${geometry_msgs_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS})
set(PIPE_ROS_LIBRARIES ${roscpp_LIBRARIES} ${PIPE_ROSBAG_STORAGE_LIBRARY} ${PIPE_CONSOLE_BRIDGE_LIBRARY})
