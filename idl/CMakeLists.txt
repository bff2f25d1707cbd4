# DDS types: idlc generates C; one static library so executables don't recompile it.
idlc_generate(TARGET swarm_topics_idl FILES swarm_topics.idl)
add_library(swarm_msgs STATIC ${CMAKE_CURRENT_LIST_DIR}/../common/dds/msgs_anchor.c)
target_link_libraries(swarm_msgs PRIVATE swarm_topics_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(swarm_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

# Scenario schema: Protocol Buffers, read in text format so errors carry line and column. One
# file per component's options; scenario.proto holds the run and its robots and imports them.
add_library(swarm_scenario_proto STATIC scenario.proto comms.proto estimator.proto mapper.proto
                                        sensors.proto timing.proto)
protobuf_generate(TARGET swarm_scenario_proto LANGUAGE cpp)
target_include_directories(swarm_scenario_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(swarm_scenario_proto PUBLIC protobuf::libprotobuf)
