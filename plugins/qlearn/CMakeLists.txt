# Force-state association for the mirroring paper (section 3.1, eq. 4-5): the decision problem of
# quantized object states and force types, Q-learning and value iteration, hoi unit inference.
add_library(pipe_qlearn_lib STATIC
  src/problem_builder.cpp
  src/environment.cpp
  src/q_learning.cpp
  src/value_iteration.cpp
  src/hoi_extraction.cpp
  src/hoi_diagram.cpp
  src/learner_outputs.cpp
  src/stages/build_problem_stage.cpp
  src/stages/q_learning_stage.cpp
  src/stages/value_iteration_stage.cpp
  src/stages/hoi_units_stage.cpp)
target_include_directories(pipe_qlearn_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pipe_qlearn_lib PUBLIC pipe::sdk pipe::vocab)
set_target_properties(pipe_qlearn_lib PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

pipe_add_plugin(qlearn SOURCES src/plugin.cpp LIBRARIES pipe_qlearn_lib)

if(PIPE_BUILD_TESTS)
  pipe_add_test(test_qlearn SOURCES tests/test_problem.cpp tests/test_learners.cpp LIBRARIES pipe_qlearn_lib)
  pipe_add_test(test_qlearn_stages SOURCES tests/test_stages.cpp LIBRARIES pipe_qlearn_lib pipe::testing)
endif()
