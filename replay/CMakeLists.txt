# The replay's pure part: a recorded dataset cut into lockstep steps (std and Eigen only).
add_library(swarm_replay_core STATIC core/replay_timeline.cpp)
target_include_directories(swarm_replay_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_replay_core PUBLIC swarm_datasets swarm_geometry PRIVATE swarm_warnings)

# The process: publishes the dataset over DDS in place of the simulated world.
add_library(swarm_replay_config STATIC scenario_options.cpp)
target_include_directories(swarm_replay_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_replay_config PUBLIC swarm_replay_core swarm_config PRIVATE swarm_warnings)

add_executable(replay main.cpp replay_node.cpp)
target_link_libraries(replay PRIVATE swarm_replay_config swarm_dds swarm_lockstep swarm_config swarm_process
                      spdlog::spdlog swarm_warnings)
