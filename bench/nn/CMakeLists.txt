# One nn.bottom_up decision, and the training time of each network on the real data.
if(TARGET pipe_nn_lib AND TARGET pipe_nn_test_data)
  find_package(Torch REQUIRED)  # imported targets are visible per directory
  pipe_add_benchmark(bench_nn SOURCES bench_nn.cpp LIBRARIES pipe_nn_lib pipe_nn_test_data)
  target_compile_definitions(bench_nn PRIVATE PIPE_NN_SHARED_DIR="${PIPE_SHARED_DIR}")
endif()
