add_subdirectory(core)

# One agent step (predict, greedy correction, mapping): pure, no DDS, no I/O.
add_library(swarm_agent_pipeline STATIC pipeline/agent_pipeline.cpp)
target_include_directories(swarm_agent_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_agent_pipeline PUBLIC swarm_estimation swarm_mapping swarm_mode PRIVATE swarm_warnings)

# The agents' side of the virtual network (loss, latency, partitions): pure, seeded.
add_library(swarm_comms STATIC comms/link_faults.cpp comms/virtual_channel.cpp)
target_include_directories(swarm_comms PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_comms PRIVATE swarm_warnings)

# Robot mode's pure parts (stream screening, stall decisions, dead reckoning), tested alone.
add_library(swarm_robot_mode STATIC frame_screen.cpp stall_monitor.cpp dead_reckoning.cpp)
target_include_directories(swarm_robot_mode PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_robot_mode PUBLIC swarm_estimation swarm_msgs PRIVATE swarm_warnings)

# The step logic both agent loops drive (peer bookkeeping, channel admission, the lockstep rule,
# what is published after a step): no DDS entity, only the IDL's plain C types at its edge.
add_library(swarm_agent_step STATIC agent_step.cpp agent_messages.cpp peer_book.cpp)
target_include_directories(swarm_agent_step PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_agent_step PUBLIC swarm_agent_pipeline swarm_comms swarm_msgs
                      PRIVATE spdlog::spdlog swarm_warnings)

# The process: the DDS adapter (agent_io) and the two loops around the step logic (the
# lockstep trial and robot mode).
add_executable(agent main.cpp agent_node.cpp robot_node.cpp agent_io.cpp agent_step_options.cpp
               scenario_options.cpp)
target_link_libraries(agent PRIVATE swarm_agent_step swarm_robot_mode swarm_dds swarm_config
                      swarm_process spdlog::spdlog swarm_warnings)

# The centralized reference (one joint EKF over all robots), a process of its own.
add_executable(centralized centralized/centralized_main.cpp scenario_options.cpp)
target_link_libraries(centralized PRIVATE swarm_agent_pipeline swarm_comms swarm_dds swarm_config swarm_process
                      spdlog::spdlog swarm_warnings)
