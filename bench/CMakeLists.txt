# Benchmarks (Google Benchmark): figures for docs/results.md, never pass/fail.

# The agent's per-step budget (deploy/, bench/agent_budget.sh): the pipeline on simulated
# frames, no DDS. A plain executable so callgrind can count exactly the measured steps.
add_executable(agent_step_bench agent_step_bench.cpp ${PROJECT_SOURCE_DIR}/agent/scenario_options.cpp
               ${PROJECT_SOURCE_DIR}/world/scenario_options.cpp)
target_link_libraries(agent_step_bench PRIVATE swarm_agent_pipeline swarm_comms swarm_world_files swarm_config
                      swarm_process swarm_warnings)
target_compile_definitions(agent_step_bench PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Cost of the greedy correction for k = 0, 1, 5, 20 peers (bench/results.sh correction).
add_executable(fused_correction_bench fused_correction_bench.cpp)
target_link_libraries(fused_correction_bench PRIVATE swarm_estimation benchmark::benchmark swarm_warnings)

# One world step at N = 6, 24, 100 robots and 1 or 2 threads (the world's spatial index and
# thread pool): the WorldSim alone, swarm scenario sensors.
add_executable(world_step_bench world_step_bench.cpp ${PROJECT_SOURCE_DIR}/world/scenario_options.cpp)
target_link_libraries(world_step_bench PRIVATE swarm_world_core swarm_config benchmark::benchmark
                      swarm_warnings)
target_compile_definitions(world_step_bench PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
