swarm_add_test(comms_ledger_test SOURCES comms_ledger_test.cpp
               LIBS swarm_monitor_outputs nlohmann_json::nlohmann_json)
swarm_add_test(rigid_alignment_test SOURCES core/rigid_alignment_test.cpp LIBS swarm_monitor_core)
swarm_add_test(error_tracker_test SOURCES core/error_tracker_test.cpp LIBS swarm_monitor_core)
swarm_add_test(recorder_test SOURCES recorder_test.cpp LIBS swarm_monitor_recorder)
