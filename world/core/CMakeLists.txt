# The world's physics and sensors as a pure library: Eigen and the standard library only (no
# middleware, no logging), so the same code runs headless in tests and inside the world process.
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
