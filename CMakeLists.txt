cmake_minimum_required(VERSION 3.22)
# The default build (RelWithDebInfo) keeps line tables only (-g1): backtraces, profilers and
# sanitizer reports still name every function, file and line, and a translation unit compiles in
# about two thirds of the time -g takes, into an eighth of the object size. For gdb's local variables,
# configure with -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g -DNDEBUG" (or build type Debug).
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "Compiler flags of the RelWithDebInfo build")
project(pipe VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(PIPE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PIPE_BUILD_TESTS "Build the test suite" ON)
option(PIPE_BUILD_BENCH "Build the benchmarks" ON)
option(PIPE_BUILD_PLUGINS "Build the plugins under plugins/ (OFF: the core and its tests only)" ON)
set(PIPE_PLUGINS "" CACHE STRING
    "The plugins to build, by folder name under plugins/, ;-separated (empty: all of them)")
option(PIPE_FUZZ "Build only the libFuzzer targets of fuzz/ and what they need (clang; fuzz/README.md)" OFF)

# One output layout for the build tree and the install tree, so `pipe` finds its plugins
# relative to its own executable in both.
set(PIPE_PLUGIN_SUBDIR lib/pipe/plugins)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib;$ORIGIN/../..")

add_compile_options(-Wall -Wextra -Wpedantic)
if(PIPE_SANITIZE)
  # float-cast-overflow (a float cast to an integer type beyond its range) is in clang's
  # "undefined" group, which the fuzz build uses, but not in GCC's.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

if(PIPE_FUZZ)
  # Everything is instrumented for libFuzzer's coverage and checked by ASan and UBSan; only the
  # fuzz targets link libFuzzer's main. The core is built only as far as the targets need it.
  # -O1 and line tables only, whatever the build type (libFuzzer's advice): fast enough instrumented
  # code, stack traces with lines, a much faster compile than -O2 -g, and assertions kept.
  foreach(_config DEBUG RELEASE RELWITHDEBINFO MINSIZEREL)
    set(CMAKE_CXX_FLAGS_${_config} "-O1 -gline-tables-only")
  endforeach()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  set(PIPE_BUILD_TESTS OFF)
  set(PIPE_BUILD_PLUGINS OFF)
  set(PIPE_BUILD_BENCH OFF)
  set(_pipe_core_exclude EXCLUDE_FROM_ALL)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(PipeDependencies)
include(PipePlugin)
if(PIPE_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  include(PipeTesting)
endif()

add_subdirectory(core ${_pipe_core_exclude})
if(PIPE_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
if(PIPE_BUILD_TESTS)
  add_subdirectory(tests/support)
endif()

# Every folder under plugins/ with a CMakeLists.txt is a plugin; adding one needs no edit here.
# PIPE_PLUGINS picks some of them, for a first run that builds only what one pipeline uses
# (scripts/demo.sh); the tests and benchmarks need them all.
if(PIPE_BUILD_PLUGINS)
  file(GLOB _plugin_dirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/plugins/*)
  set(_known_plugins "")
  foreach(_dir IN LISTS _plugin_dirs)
    if(EXISTS ${_dir}/CMakeLists.txt)
      get_filename_component(_name ${_dir} NAME)
      list(APPEND _known_plugins ${_name})
    endif()
  endforeach()
  foreach(_name IN LISTS PIPE_PLUGINS)
    if(NOT _name IN_LIST _known_plugins)
      message(FATAL_ERROR "PIPE_PLUGINS names '${_name}', which is not a folder under plugins/ "
                          "(there are: ${_known_plugins})")
    endif()
  endforeach()
  if(PIPE_PLUGINS AND (PIPE_BUILD_TESTS OR PIPE_BUILD_BENCH))
    message(FATAL_ERROR "PIPE_PLUGINS='${PIPE_PLUGINS}' builds only some plugins, but the tests and "
                        "benchmarks need all of them: add -DPIPE_BUILD_TESTS=OFF -DPIPE_BUILD_BENCH=OFF, "
                        "or build every plugin with -DPIPE_PLUGINS=")
  endif()
  foreach(_name IN LISTS _known_plugins)
    if(NOT PIPE_PLUGINS OR _name IN_LIST PIPE_PLUGINS)
      add_subdirectory(${PROJECT_SOURCE_DIR}/plugins/${_name})
    else()
      # An earlier configuration's build of it would still be found and loaded by `pipe`.
      file(REMOVE ${PROJECT_BINARY_DIR}/${PIPE_PLUGIN_SUBDIR}/pipe-${_name}.so)
    endif()
  endforeach()
endif()

# The example plugin of docs/writing-a-plugin.md is in every build tree, so the README's first
# graph file (pipelines/hello.yaml) runs after the quick start; it is not installed (an
# installed pipe finds it through PIPE_PLUGIN_PATH once built out of tree, as the guide shows).
if(NOT PIPE_FUZZ AND EXISTS ${PROJECT_SOURCE_DIR}/docs/example-plugin/CMakeLists.txt)
  add_subdirectory(docs/example-plugin)
endif()
if(PIPE_BUILD_TESTS)
  if(EXISTS ${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt)
    add_subdirectory(tests)
  endif()
endif()
if(PIPE_BUILD_BENCH)
  if(EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()

if(EXISTS ${PROJECT_SOURCE_DIR}/cmake/PipeInstall.cmake)
  include(PipeInstall)
endif()
