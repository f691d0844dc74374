cmake_minimum_required(VERSION 3.16)
# C is needed too: VTK's CMake config looks for MPI's C target.
project(DOR VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(DOR_BUILD_GUI "Build the Qt/VTK inspection tool" ON)
option(DOR_BUILD_TESTS "Build the tests" ON)
option(DOR_BUILD_BENCH "Build the benchmarks" ON)
option(DOR_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
set(DOR_SANITIZE "" CACHE STRING "Sanitizers for every target, as -fsanitize= takes them: address,undefined or thread")

if(DOR_SANITIZE)
  # Any report fails the program; frame pointers give whole stacks.
  add_compile_options(-fsanitize=${DOR_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${DOR_SANITIZE})
  if(DOR_SANITIZE MATCHES undefined)
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  if(DOR_SANITIZE MATCHES thread)
    # TBB's headers report their waits to a profiling tool: tests/sanitizers passes those on to
    # ThreadSanitizer.
    add_compile_definitions(TBB_USE_PROFILING_TOOLS=2)
  endif()
endif()
if(DOR_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES Clang)
    message(FATAL_ERROR "DOR_BUILD_FUZZERS needs clang (CXX=clang++-14)")
  endif()
  # Coverage feedback from the code that reads inputs (core/ and core/bag/ set it on those files),
  # so that the same sanitizer build also runs every test at ASan's speed.
  set(DOR_FUZZ_COVERAGE -fsanitize=fuzzer-no-link)
endif()
function(dor_fuzz_coverage)
  if(DOR_BUILD_FUZZERS)
    set_source_files_properties(${ARGN} PROPERTIES
      COMPILE_OPTIONS "${DOR_FUZZ_COVERAGE}" SKIP_PRECOMPILE_HEADERS ON)
  endif()
endfunction()

# Our own targets get warnings; third-party headers are included as SYSTEM.
set(DOR_WARNINGS -Wall -Wextra)

# Build speed: the heavy third-party headers most files include (PCL's point types alone take
# seconds per file), compiled once per target. Off under a compiler launcher such as ccache, which
# caches whole files but leaves the ones using a precompiled header uncached.
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(DOR_PRECOMPILED_HEADERS_DEFAULT OFF)
else()
  set(DOR_PRECOMPILED_HEADERS_DEFAULT ON)
endif()
option(DOR_PRECOMPILED_HEADERS "Precompile the third-party headers most files include"
  ${DOR_PRECOMPILED_HEADERS_DEFAULT})
function(dor_precompile_headers target)
  if(DOR_PRECOMPILED_HEADERS AND TARGET ${target})
    target_precompile_headers(${target} PRIVATE <algorithm> <functional> <memory> <string> <vector>
      <Eigen/Core> <Eigen/Geometry> <pcl/point_cloud.h> <pcl/point_types.h> ${ARGN})
  endif()
endfunction()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PCL 1.10 REQUIRED COMPONENTS common io kdtree search octree filters sample_consensus segmentation)
# Debian's PCLConfig appends all of VTK to its aggregate list of PCL libraries, and the targets
# of pcl_io and pcl_segmentation (through pcl_features) carry VTK, OpenNI and their include
# paths. The core links PCL component by component, those two by their library files alone, so
# that neither VTK nor Qt reaches it or the CLI.
add_library(dor_pcl INTERFACE)
target_link_libraries(dor_pcl INTERFACE pcl_common pcl_kdtree pcl_search pcl_octree pcl_filters
  pcl_sample_consensus ${PCL_SEGMENTATION_LIBRARY} ${PCL_IO_LIBRARY})
target_compile_definitions(dor_pcl INTERFACE ${PCL_DEFINITIONS})
find_package(nlohmann_json 3 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)

add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/core/sim/CMakeLists.txt)
  add_subdirectory(core/sim)
endif()
add_subdirectory(core/bag)
if(DOR_BUILD_GUI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ui/CMakeLists.txt)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
add_subdirectory(resources)

if(DOR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DOR_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(DOR_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# The targets with many files; each adds the heavy headers of its own.
dor_precompile_headers(dor_core <nlohmann/json.hpp> <tbb/parallel_for.h> <pcl/common/transforms.h>)
dor_precompile_headers(dor_sim)
dor_precompile_headers(dor_ui)
dor_precompile_headers(dor <CLI/CLI.hpp> <nlohmann/json.hpp>)
foreach(tests dor_core_tests dor_sim_tests dor_ui_tests dor_ui_gl_tests dor_cli_tests)
  dor_precompile_headers(${tests} <gtest/gtest.h>)
endforeach()
