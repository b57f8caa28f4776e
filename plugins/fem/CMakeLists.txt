# The FEM plugin: TetGen meshing, Neo-Hookean quasi-statics with frictional level-set contact,
# and the robot primitives simulated with it.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

add_library(pipe_fem_lib STATIC
  src/posix_process.cpp
  src/subprocess.cpp
  src/tetgen_files.cpp
  src/surface_check.cpp
  src/shapes.cpp
  src/tetgen_mesher.cpp
  src/neo_hookean.cpp
  src/elastic_body.cpp
  src/sparse_system.cpp
  src/linear_solver.cpp
  src/static_solver.cpp
  src/boundary.cpp)
target_include_directories(pipe_fem_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(pipe_fem_lib PUBLIC pipe::sdk pipe::vocab PkgConfig::XXHASH ${CHOLMOD_LIBRARY})

if(PIPE_BUILD_TESTS)
  pipe_add_test(test_fem_meshing SOURCES tests/test_meshing.cpp LIBRARIES pipe_fem_lib)
  pipe_add_test(test_fem_mechanics SOURCES tests/test_mechanics.cpp LIBRARIES pipe_fem_lib)
endif()
