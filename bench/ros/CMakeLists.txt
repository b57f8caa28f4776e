# Bag throughput of the ros plugin (only when the plugin is built, i.e. ROS 1 is installed).
if(TARGET pipe_ros_lib)
  pipe_add_benchmark(bench_ros SOURCES bench_bags.cpp LIBRARIES pipe_ros_lib)
endif()
