# The world's physics and sensors as a pure library: Eigen and the standard library only (no
# middleware, no logging, no files: parsers take streams), so the same code runs headless in
# tests and inside the world process. Refused at configure time, before anyone links it in.
file(GLOB_RECURSE _swarm_world_core_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.h ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_source IN LISTS _swarm_world_core_sources)
  file(STRINGS ${_source} _forbidden
    REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](dds/|common/dds/|spdlog/|google/protobuf/|fstream|filesystem)")
  if(_forbidden)
    message(FATAL_ERROR "${_source} includes '${_forbidden}': world/core must stay free of DDS, "
      "logging, protobuf and files. Move that code to the world process side (world/).")
  endif()
endforeach()
add_library(swarm_world_core STATIC
  arena.cpp
  autopilot.cpp
  grid_index.cpp
  random_streams.cpp
  ray_cast.cpp
  sensors.cpp
  thread_pool.cpp
  world_sim.cpp)
target_include_directories(swarm_world_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_world_core PUBLIC Eigen3::Eigen swarm_geometry Threads::Threads
                      PRIVATE swarm_warnings)
