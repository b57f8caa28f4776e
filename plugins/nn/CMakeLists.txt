# nn: the neural compatibility model of the feeling-the-force paper (autoencoder, bottom-up
# planner, embodiment mapping) on libtorch's C++ API.
find_package(Torch REQUIRED)

# Data handling and reports, free of libtorch.
add_library(pipe_nn_data STATIC
  src/actions.cpp
  src/samples.cpp
  src/robot_csv.cpp
  src/baselines.cpp
  src/report.cpp)
target_include_directories(pipe_nn_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pipe_nn_data PUBLIC pipe::sdk pipe::vocab)

# The networks. libtorch's headers dominate build time: they are parsed once (precompiled
# header) and the sources are compiled in unity batches.
add_library(pipe_nn_lib STATIC
  src/mlp.cpp
  src/training.cpp
  src/compute_threads.cpp
  src/normalisation.cpp
  src/torchscript.cpp
  src/autoencoder.cpp
  src/planner.cpp
  src/embodiment.cpp
  src/workflow.cpp
  src/bottom_up_term.cpp
  src/term_codec.cpp)
target_link_libraries(pipe_nn_lib PUBLIC pipe_nn_data torch)
target_precompile_headers(pipe_nn_lib PRIVATE <torch/torch.h> <torch/script.h>)
set_target_properties(pipe_nn_lib PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)

set(_windows_header ${PROJECT_SOURCE_DIR}/core/vocab/include/pipe/vocab/windows.h)
if(EXISTS ${_windows_header})
  add_library(pipe_nn_stages STATIC
    src/stages/common.cpp
    src/stages/read_robot.cpp
    src/stages/train_autoencoder.cpp
    src/stages/train_planner.cpp
    src/stages/train_embodiment.cpp
    src/stages/fold_report.cpp
    src/stages/load.cpp
    src/stages/bottom_up.cpp
    src/stages/apply.cpp)
  target_link_libraries(pipe_nn_stages PUBLIC pipe_nn_lib)
  set_target_properties(pipe_nn_stages PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  pipe_add_plugin(nn SOURCES src/plugin.cpp LIBRARIES pipe_nn_stages)
else()
  # The stages read the glove plugin's HumanWindows type; until its header is in the
  # vocabulary only the libraries and their tests build.
  message(STATUS "nn: ${_windows_header} not found yet, the nn plugin's stages are not built")
endif()

if(PIPE_BUILD_TESTS)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
  add_library(pipe_nn_test_data STATIC tests/human_windows_loader.cpp)
  target_include_directories(pipe_nn_test_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(pipe_nn_test_data PUBLIC pipe_nn_data PkgConfig::MATIO)

  pipe_add_test(test_nn_robot_csv SOURCES tests/test_robot_csv.cpp LIBRARIES pipe_nn_data GTest::gmock)
  pipe_add_test(test_nn_splits SOURCES tests/test_splits.cpp LIBRARIES pipe_nn_data GTest::gmock)
  pipe_add_test(test_nn_networks SOURCES tests/test_networks.cpp LIBRARIES pipe_nn_lib pipe::testing GTest::gmock)
  if(TARGET pipe_nn_stages)
    pipe_add_test(test_nn_stages SOURCES tests/test_stages.cpp LIBRARIES pipe_nn_stages pipe_nn_test_data pipe::testing)
  endif()
  pipe_add_test(test_nn_acceptance SOURCES tests/test_acceptance.cpp LIBRARIES pipe_nn_lib pipe_nn_test_data)
endif()
