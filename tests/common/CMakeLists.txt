swarm_add_test(diff_drive_test SOURCES geometry/diff_drive_test.cpp LIBS swarm_geometry)
swarm_add_test(png_writer_test SOURCES io/png_writer_test.cpp LIBS swarm_io ZLIB::ZLIB)
swarm_add_test(sd_notify_test SOURCES process/sd_notify_test.cpp LIBS swarm_process)
swarm_add_test(flags_test SOURCES process/flags_test.cpp LIBS swarm_process)
swarm_add_test(scenario_loader_test SOURCES config/scenario_loader_test.cpp LIBS swarm_config)
target_compile_definitions(scenario_loader_test PRIVATE
                           SWARM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
swarm_add_test(mrclam_dataset_test SOURCES datasets/mrclam_dataset_test.cpp LIBS swarm_datasets)
swarm_add_test(match_wait_test SOURCES dds/match_wait_test.cpp LIBS swarm_dds)
