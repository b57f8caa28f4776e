# The shared vocabulary: domain types several plugins exchange. One header and one source per
# topic; a new topic file is picked up without editing this list.
file(GLOB PIPE_VOCAB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pipe_vocab SHARED ${PIPE_VOCAB_SOURCES})
add_library(pipe::vocab ALIAS pipe_vocab)
target_include_directories(pipe_vocab PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pipe_vocab PUBLIC pipe::sdk)
set_target_properties(pipe_vocab PROPERTIES OUTPUT_NAME pipe-vocab EXPORT_NAME vocab)
