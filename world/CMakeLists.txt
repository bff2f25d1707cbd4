add_subdirectory(core)

# The arena's files: the core parses streams, this library opens the files the scenario names.
add_library(swarm_world_files STATIC arena_file.cpp)
target_include_directories(swarm_world_files PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_world_files PUBLIC swarm_world_core swarm_config PRIVATE swarm_warnings)

# The process: DDS adapters around the simulator.
add_executable(world main.cpp world_node.cpp scenario_options.cpp)
target_link_libraries(world PRIVATE swarm_world_files swarm_dds swarm_lockstep swarm_config swarm_process
                      spdlog::spdlog swarm_warnings)
