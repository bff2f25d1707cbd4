swarm_add_test(diff_drive_test SOURCES geometry/diff_drive_test.cpp LIBS swarm_geometry)
swarm_add_test(png_writer_test SOURCES io/png_writer_test.cpp LIBS swarm_io)
swarm_add_test(sd_notify_test SOURCES process/sd_notify_test.cpp LIBS swarm_process)
swarm_add_test(match_wait_test SOURCES dds/match_wait_test.cpp LIBS swarm_dds)
