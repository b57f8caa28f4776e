# The FEM plugin: TetGen meshing, Neo-Hookean quasi-statics with frictional level-set contact,
# and the robot primitives simulated with it.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h REQUIRED)
find_library(OPENVDB_LIBRARY openvdb REQUIRED)
find_package(TBB REQUIRED)
find_package(Imath REQUIRED)

add_library(pipe_fem_lib STATIC
  src/tetgen_files.cpp
  src/surface_check.cpp
  src/shapes.cpp
  src/tetgen_mesher.cpp
  src/neo_hookean.cpp
  src/elastic_body.cpp
  src/sparse_system.cpp
  src/linear_solver.cpp
  src/static_solver.cpp
  src/boundary.cpp
  src/level_set.cpp
  src/contact.cpp
  src/contact_points.cpp
  src/contact_simulation.cpp
  src/series_spring.cpp
  src/lid_mount.cpp
  src/primitives.cpp
  src/load_case.cpp)
target_include_directories(pipe_fem_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CHOLMOD_INCLUDE_DIR})
target_include_directories(pipe_fem_lib SYSTEM PRIVATE ${OPENVDB_INCLUDE_DIR})
target_link_libraries(pipe_fem_lib PUBLIC pipe::sdk pipe::vocab PkgConfig::XXHASH ${CHOLMOD_LIBRARY}
  PRIVATE ${OPENVDB_LIBRARY} TBB::tbb Imath::Imath ${CMAKE_DL_LIBS})

pipe_add_plugin(fem
  SOURCES stages/plugin.cpp stages/meshing_stages.cpp stages/solve_stage.cpp stages/primitives_stage.cpp
  LIBRARIES pipe_fem_lib yaml-cpp)
target_include_directories(pipe_plugin_fem PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/stages)

if(PIPE_BUILD_TESTS)
  pipe_add_test(test_fem_meshing SOURCES tests/test_meshing.cpp LIBRARIES pipe_fem_lib)
  pipe_add_test(test_fem_mechanics SOURCES tests/test_mechanics.cpp LIBRARIES pipe_fem_lib)
  pipe_add_test(test_fem_contact SOURCES tests/test_contact.cpp LIBRARIES pipe_fem_lib)
  pipe_add_test(test_fem_primitives SOURCES tests/test_primitives.cpp LIBRARIES pipe_fem_lib)
  pipe_add_test(test_fem_lid_mount SOURCES tests/test_lid_mount.cpp LIBRARIES pipe_fem_lib)
  pipe_add_test(test_fem_stages
    SOURCES tests/test_stages.cpp stages/meshing_stages.cpp stages/solve_stage.cpp stages/primitives_stage.cpp
    LIBRARIES pipe_fem_lib pipe::testing yaml-cpp)
  target_include_directories(test_fem_stages PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/stages)
endif()
