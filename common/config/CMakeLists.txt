# The estimation modes (swarm::Mode): no dependencies, so the pure agent libraries use it too.
add_library(swarm_mode STATIC mode.cpp)
target_include_directories(swarm_mode PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_mode PRIVATE swarm_warnings)

# Scenario files: the protobuf schema lives in idl/ (scenario.proto and one file per component);
# each component's block is validated by its Create...Options here, as the loader reads it.
add_library(swarm_config STATIC scenario_loader.cpp field_locator.cpp comms_options.cpp
                                estimator_options.cpp mapper_options.cpp sensors_options.cpp
                                timing_options.cpp)
target_include_directories(swarm_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_config PUBLIC swarm_scenario_proto swarm_mode PRIVATE swarm_warnings)
