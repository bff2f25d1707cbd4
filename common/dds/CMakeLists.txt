# Thin RAII layer over Cyclone DDS's C API, plus the project's topics and their QoS.
file(READ ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml SWARM_LOOPBACK_XML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml)
configure_file(loopback_config.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/common/dds/loopback_config.h @ONLY)

add_library(swarm_dds STATIC match_wait.cpp participant.cpp qos.cpp waitset.cpp)
target_include_directories(swarm_dds PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(swarm_dds PUBLIC CycloneDDS::ddsc swarm_msgs PRIVATE swarm_warnings)

# The stepping process's DDS side and lockstep, shared by the world and the dataset replay.
add_library(swarm_lockstep STATIC lockstep_gate.cpp stepping_io.cpp)
target_include_directories(swarm_lockstep PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_lockstep PUBLIC swarm_dds PRIVATE swarm_process spdlog::spdlog
                      swarm_warnings)
