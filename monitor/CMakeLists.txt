# Scoring core: pure (Eigen in, numbers out).
add_library(swarm_monitor_core STATIC core/error_tracker.cpp core/rigid_alignment.cpp)
target_include_directories(swarm_monitor_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_monitor_core PUBLIC swarm_geometry PRIVATE swarm_warnings)

add_library(swarm_monitor_outputs STATIC run_outputs.cpp comms_ledger.cpp)
target_link_libraries(swarm_monitor_outputs PUBLIC swarm_monitor_core swarm_msgs nlohmann_json::nlohmann_json
                      PRIVATE swarm_io swarm_warnings)

# Recording schemas: Foxglove's well-known .proto files come from the npm package
# @foxglove/schemas (1.6.6 ships them), installed into node_modules by scripts/install-npm.sh;
# they are compiled here with Debian's protoc, never copied into the tree. Only the files the
# recorder uses (and their imports) are compiled; Log.proto, whose enum value ERROR clashes
# with a `#define ERROR`, is not among them.
set(SWARM_FOXGLOVE_PROTO_DIR "${PROJECT_SOURCE_DIR}/node_modules/@foxglove/schemas/schemas/proto"
    CACHE PATH "Folder holding foxglove/*.proto (from the npm package @foxglove/schemas 1.6.6)")
if(NOT EXISTS "${SWARM_FOXGLOVE_PROTO_DIR}/foxglove/SceneUpdate.proto")
  message(FATAL_ERROR "Missing ${SWARM_FOXGLOVE_PROTO_DIR}/foxglove: run scripts/install-npm.sh")
endif()
set(foxglove_messages
  ArrowPrimitive Color CubePrimitive CylinderPrimitive Grid KeyValuePair LaserScan LinePrimitive
  ModelPrimitive PackedElementField Point3 Pose Quaternion SceneEntity SceneEntityDeletion
  SceneUpdate SpherePrimitive TextPrimitive TriangleListPrimitive Vector2 Vector3)
set(proto_out "${CMAKE_CURRENT_BINARY_DIR}/proto_gen")
file(MAKE_DIRECTORY "${proto_out}")
set(proto_sources "")
set(proto_inputs "")
foreach(name IN LISTS foxglove_messages)
  list(APPEND proto_inputs "${SWARM_FOXGLOVE_PROTO_DIR}/foxglove/${name}.proto")
  list(APPEND proto_sources "${proto_out}/foxglove/${name}.pb.cc")
  list(APPEND proto_headers "${proto_out}/foxglove/${name}.pb.h")
endforeach()
add_custom_command(
  OUTPUT ${proto_sources} ${proto_headers}
  COMMAND protobuf::protoc --cpp_out=${proto_out} -I${SWARM_FOXGLOVE_PROTO_DIR}
          ${proto_inputs}
  DEPENDS ${proto_inputs} protobuf::protoc
  COMMENT "protoc: Foxglove schemas from node_modules/@foxglove/schemas"
  VERBATIM)
add_custom_command(
  OUTPUT ${proto_out}/pose_error.pb.cc ${proto_out}/pose_error.pb.h
  COMMAND protobuf::protoc --cpp_out=${proto_out} -I${CMAKE_CURRENT_SOURCE_DIR}/proto
          ${CMAKE_CURRENT_SOURCE_DIR}/proto/pose_error.proto
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/proto/pose_error.proto protobuf::protoc
  COMMENT "protoc: swarm.record.PoseError"
  VERBATIM)
add_library(swarm_recording_proto STATIC ${proto_sources} ${proto_out}/pose_error.pb.cc)
target_include_directories(swarm_recording_proto SYSTEM PUBLIC ${proto_out})
target_link_libraries(swarm_recording_proto PUBLIC protobuf::libprotobuf)

# The MCAP recorder: the monitor's own sample types in (core/samples.h), Foxglove messages out
# (recorder.h). It does not see the wire format: the monitor converts at its DDS boundary.
add_library(swarm_monitor_recorder STATIC recorder.cpp)
target_include_directories(swarm_monitor_recorder PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_monitor_recorder PUBLIC swarm_monitor_core
                      PRIVATE swarm_recording_proto swarm_mcap swarm_warnings)

add_executable(monitor main.cpp monitor_node.cpp sample_adapters.cpp)
target_link_libraries(monitor PRIVATE swarm_monitor_outputs swarm_monitor_recorder swarm_dds
                      swarm_config swarm_world_files swarm_process spdlog::spdlog swarm_warnings)
