# Geometry shared by the world's kinematics and the agent's motion model: Eigen only.
add_library(swarm_geometry STATIC geometry/diff_drive.cpp)
target_include_directories(swarm_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_geometry PUBLIC Eigen3::Eigen PRIVATE swarm_warnings)

add_subdirectory(datasets)
add_subdirectory(dds)
add_subdirectory(config)
# PNG maps and MCAP recordings are the monitor's: a robot's agent-only build needs neither
# (nor libpng and zlib for the target).
if(NOT SWARM_AGENT_ONLY)
  add_subdirectory(io)
  add_subdirectory(mcap)
endif()

# Process plumbing shared by every executable: flags (CLI11, header-only), signals, exit codes,
# systemd notify (libsystemd). libsystemd is found with find_library, which follows
# CMAKE_LIBRARY_ARCHITECTURE to the :arm64 copy in the aarch64 build (no cross pkg-config).
find_path(SWARM_SYSTEMD_INCLUDE_DIR systemd/sd-daemon.h)
find_library(SWARM_SYSTEMD_LIBRARY systemd)
if(NOT SWARM_SYSTEMD_INCLUDE_DIR OR NOT SWARM_SYSTEMD_LIBRARY)
  message(FATAL_ERROR "libsystemd not found: install libsystemd-dev (scripts/install-deps.sh; "
                      "the aarch64 build: libsystemd-dev:arm64, scripts/install-cross-deps.sh)")
endif()
add_library(swarm_process STATIC process/flags.cpp process/stop_signal.cpp process/sd_notify.cpp)
target_include_directories(swarm_process PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(swarm_process SYSTEM PRIVATE ${SWARM_SYSTEMD_INCLUDE_DIR})
target_link_libraries(swarm_process PRIVATE CLI11::CLI11 ${SWARM_SYSTEMD_LIBRARY} swarm_warnings)
