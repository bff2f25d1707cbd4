# Scenario files: the protobuf schema lives in idl/ (scenario.proto and one file per component);
# each component's block is validated by its Create...Options here, as the loader reads it.
add_library(swarm_config STATIC scenario_loader.cpp field_locator.cpp comms_options.cpp
                                estimator_options.cpp mapper_options.cpp sensors_options.cpp
                                timing_options.cpp)
target_include_directories(swarm_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_config PUBLIC swarm_scenario_proto PRIVATE swarm_warnings)
