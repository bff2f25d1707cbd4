add_library(swarm_launcher_lib STATIC scenario_resolver.cpp process_group.cpp summary.cpp
            trial_runner.cpp report.cpp sweep.cpp sweep_table.cpp)
target_include_directories(swarm_launcher_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(swarm_launcher_lib PRIVATE
                           SWARM_SOURCE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
target_link_libraries(swarm_launcher_lib PUBLIC swarm_config swarm_world_files swarm_replay_config swarm_process
                      nlohmann_json::nlohmann_json PRIVATE swarm_warnings)

add_executable(swarm main.cpp)
target_link_libraries(swarm PRIVATE swarm_launcher_lib swarm_warnings)
