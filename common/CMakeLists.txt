# Geometry shared by the world's kinematics and the agent's motion model: Eigen only.
add_library(swarm_geometry STATIC geometry/diff_drive.cpp)
target_include_directories(swarm_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_geometry PUBLIC Eigen3::Eigen PRIVATE swarm_warnings)

add_subdirectory(io)
add_subdirectory(datasets)
add_subdirectory(dds)
add_subdirectory(config)
add_subdirectory(mcap)

# Process plumbing shared by every executable: flags, signals, exit codes, systemd notify.
add_library(swarm_process STATIC process/flags.cpp process/stop_signal.cpp process/sd_notify.cpp)
target_include_directories(swarm_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_process PRIVATE swarm_warnings)
