swarm_add_test(motion_model_test SOURCES estimation/motion_model_test.cpp LIBS swarm_estimation)
swarm_add_test(measurement_test SOURCES estimation/measurement_test.cpp LIBS swarm_estimation)
swarm_add_test(pose_ekf_test SOURCES estimation/pose_ekf_test.cpp LIBS swarm_estimation)
swarm_add_test(covariance_intersection_test
  SOURCES estimation/covariance_intersection_test.cpp LIBS swarm_estimation)
swarm_add_test(occupancy_grid_test SOURCES mapping/occupancy_grid_test.cpp LIBS swarm_mapping)
swarm_add_test(scan_mapper_test SOURCES mapping/scan_mapper_test.cpp LIBS swarm_mapping)
swarm_add_test(range_bearing_test SOURCES estimation/range_bearing_test.cpp LIBS swarm_estimation)
swarm_add_test(joint_pose_ekf_test SOURCES estimation/joint_pose_ekf_test.cpp LIBS swarm_estimation)
swarm_add_test(peer_book_test SOURCES peer_book_test.cpp ${PROJECT_SOURCE_DIR}/agent/peer_book.cpp
               LIBS swarm_estimation)
swarm_add_test(stall_monitor_test SOURCES stall_monitor_test.cpp LIBS swarm_robot_mode)
swarm_add_test(dead_reckoning_test SOURCES dead_reckoning_test.cpp LIBS swarm_robot_mode)
swarm_add_test(frame_screen_test SOURCES frame_screen_test.cpp LIBS swarm_robot_mode)
