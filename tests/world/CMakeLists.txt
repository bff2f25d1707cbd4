# Unit tests of the world core; sources mirror world/core/.
set(SWARM_WORLD_TEST_ARENA "${CMAKE_CURRENT_SOURCE_DIR}/../../scenarios/paper_arena.csv")

swarm_add_test(world_core_arena_test SOURCES core/arena_test.cpp LIBS swarm_world_core)
target_compile_definitions(world_core_arena_test PRIVATE
  SWARM_PAPER_ARENA_CSV="${SWARM_WORLD_TEST_ARENA}")
swarm_add_test(world_core_ray_cast_test SOURCES core/ray_cast_test.cpp LIBS swarm_world_core)
target_compile_definitions(world_core_ray_cast_test PRIVATE
  SWARM_PAPER_ARENA_CSV="${SWARM_WORLD_TEST_ARENA}")
swarm_add_test(world_core_random_streams_test SOURCES core/random_streams_test.cpp
  LIBS swarm_world_core)
swarm_add_test(world_core_sensors_test SOURCES core/sensors_test.cpp LIBS swarm_world_core)
swarm_add_test(world_core_autopilot_test SOURCES core/autopilot_test.cpp LIBS swarm_world_core)
swarm_add_test(world_core_world_sim_test SOURCES core/world_sim_test.cpp LIBS swarm_world_core)
target_compile_definitions(world_core_world_sim_test PRIVATE
  SWARM_PAPER_ARENA_CSV="${SWARM_WORLD_TEST_ARENA}")
swarm_add_test(world_core_grid_index_test SOURCES core/grid_index_test.cpp LIBS swarm_world_core)
swarm_add_test(world_core_thread_pool_test SOURCES core/thread_pool_test.cpp LIBS swarm_world_core)
# The process side: the files the scenario names.
swarm_add_test(world_arena_file_test SOURCES arena_file_test.cpp LIBS swarm_world_files)
