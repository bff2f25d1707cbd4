# probe: bring-up tool. Joins a run's DDS partition for a bounded time and lists the live
# agents with their estimate rates, last estimates and lifecycle states (docs/deployment.md).
add_library(swarm_probe_census STATIC agent_census.cpp)
target_include_directories(swarm_probe_census PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_probe_census PRIVATE swarm_warnings)

add_executable(probe main.cpp)
target_link_libraries(probe PRIVATE swarm_probe_census swarm_dds swarm_process swarm_warnings)
