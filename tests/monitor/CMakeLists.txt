swarm_add_test(comms_ledger_test SOURCES comms_ledger_test.cpp
               LIBS swarm_monitor_outputs nlohmann_json::nlohmann_json)
