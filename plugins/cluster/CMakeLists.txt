# Force categorisation for the mirroring paper (section 3.1, eq. 2-3): K-means and mini-batch
# K-means over per-vertex force frames, segments and per-type mean forces, model selection.
find_package(BLAS REQUIRED)

# The algorithms (K-means and friends, independent of the engine) ...
add_library(pipe_cluster_kmeans STATIC
  src/kmeans.cpp
  src/distance_kernels.cpp
  src/kmeans_common.cpp
  src/kmeans_seeding.cpp
  src/kmeans_seeding_blocks.cpp
  src/kmeans_lloyd.cpp
  src/kmeans_hamerly.cpp
  src/kmeans_kdtree.cpp
  src/minibatch_kmeans.cpp
  src/silhouette.cpp)
target_include_directories(pipe_cluster_kmeans PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pipe_cluster_kmeans PUBLIC pipe::sdk PRIVATE ${BLAS_LIBRARIES} Threads::Threads)

# ... the force categorisation and the stages on top of them.
add_library(pipe_cluster_lib STATIC
  src/force_frames.cpp
  src/force_categorization.cpp
  src/stages/kmeans_stage.cpp
  src/stages/minibatch_stage.cpp
  src/stages/force_types_stage.cpp
  src/stages/select_k_stage.cpp)
target_link_libraries(pipe_cluster_lib PUBLIC pipe_cluster_kmeans pipe::sdk pipe::vocab)
set_target_properties(pipe_cluster_kmeans pipe_cluster_lib PROPERTIES CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON)

pipe_add_plugin(cluster SOURCES src/plugin.cpp LIBRARIES pipe_cluster_lib)

if(PIPE_BUILD_TESTS)
  pipe_add_test(test_cluster_kmeans SOURCES tests/test_kmeans.cpp LIBRARIES pipe_cluster_kmeans)
  pipe_add_test(test_cluster_force_types SOURCES tests/test_force_types.cpp LIBRARIES pipe_cluster_lib)
  pipe_add_test(test_cluster_stages SOURCES tests/test_stages.cpp LIBRARIES pipe_cluster_lib pipe::testing)
  pipe_add_test(test_cluster_vocab_codecs SOURCES tests/test_vocab_codecs.cpp LIBRARIES pipe::vocab pipe::testing)
endif()
