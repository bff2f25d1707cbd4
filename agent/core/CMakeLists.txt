# The agent's pure core: estimation and mapping on Eigen and std only. No middleware, no I/O:
# the same code runs from the DDS process, a recorded log or a unit test.

# Refuse at configure time what the style guide forbids here, before anyone links it in.
file(GLOB_RECURSE _swarm_core_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.h ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_source IN LISTS _swarm_core_sources)
  file(STRINGS ${_source} _forbidden
    REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](dds/|common/dds/|spdlog/|google/protobuf/|idl/)")
  if(_forbidden)
    message(FATAL_ERROR "${_source} includes '${_forbidden}': agent/core must stay free of "
      "DDS, logging and protobuf. Move that code to the agent process (agent/).")
  endif()
endforeach()

add_library(swarm_estimation STATIC
  estimation/measurement.cpp
  estimation/motion_model.cpp
  estimation/range_bearing.cpp
  estimation/joint_pose_ekf.cpp
  estimation/pose_ekf.cpp
  estimation/stacked_update.cpp)
target_include_directories(swarm_estimation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_estimation PUBLIC Eigen3::Eigen swarm_geometry PRIVATE swarm_warnings)

add_library(swarm_mapping STATIC
  mapping/occupancy_grid.cpp
  mapping/scan_mapper.cpp)
target_include_directories(swarm_mapping PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_mapping PUBLIC Eigen3::Eigen swarm_geometry PRIVATE swarm_warnings)
