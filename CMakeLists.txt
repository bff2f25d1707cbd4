cmake_minimum_required(VERSION 3.22)
# C is enabled because idlc generates C sources for the DDS type descriptors.
project(greedy_swarm VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SWARM_BUILD_TESTS "Build unit and integration tests" ON)
option(SWARM_BUILD_BENCH "Build benchmarks (needs libbenchmark-dev)" ON)
# The agent alone is what a robot needs (see deploy/): no world, monitor or tests.
option(SWARM_AGENT_ONLY "Build only the agent and its libraries" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

add_library(swarm_warnings INTERFACE)
target_compile_options(swarm_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Woverloaded-virtual -Wnull-dereference>)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CycloneDDS REQUIRED)
find_package(spdlog REQUIRED)
find_package(Protobuf REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 2 REQUIRED)  # flags (header-only)
if(NOT SWARM_AGENT_ONLY)
  find_package(PNG REQUIRED)    # the monitor's map images
  find_package(ZLIB REQUIRED)   # MCAP's CRC-32
endif()

# Every executable lands in one folder: the launcher finds world, agent and monitor beside it.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(agent)
if(NOT SWARM_AGENT_ONLY)
  add_subdirectory(world)
  add_subdirectory(replay)
  add_subdirectory(monitor)
  add_subdirectory(launcher)
  add_subdirectory(probe)
  add_subdirectory(tools)
  if(SWARM_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    add_subdirectory(tests)
  endif()
  if(SWARM_BUILD_BENCH)
    find_package(benchmark QUIET)
    if(benchmark_FOUND)
      add_subdirectory(bench)
    endif()
  endif()
endif()
