# Scenario tests: the real processes over DDS (loopback), headless, fixed seed.
swarm_add_test(paper_trial_test SOURCES paper_trial_test.cpp
               LIBS nlohmann_json::nlohmann_json LABELS integration WHOLE)
target_compile_definitions(paper_trial_test PRIVATE
                           SWARM_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           SWARM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(paper_trial_test swarm world agent monitor)
# Timing-sensitive only in speed, not in results; serial keeps the 2 cores for it.
set_tests_properties(paper_trial_test PROPERTIES RUN_SERIAL TRUE TIMEOUT 400)

swarm_add_test(bad_input_test SOURCES bad_input_test.cpp LABELS integration)
target_compile_definitions(bad_input_test PRIVATE
                           SWARM_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           SWARM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(bad_input_test swarm world agent monitor)

swarm_add_test(swarm_trial_test SOURCES swarm_trial_test.cpp
               LIBS nlohmann_json::nlohmann_json LABELS integration WHOLE)
target_compile_definitions(swarm_trial_test PRIVATE SWARM_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(swarm_trial_test swarm world agent monitor centralized)
set_tests_properties(swarm_trial_test PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)

swarm_add_test(comms_trial_test SOURCES comms_trial_test.cpp
               LIBS nlohmann_json::nlohmann_json LABELS integration WHOLE)
target_compile_definitions(comms_trial_test PRIVATE SWARM_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(comms_trial_test swarm world agent monitor)
set_tests_properties(comms_trial_test PROPERTIES RUN_SERIAL TRUE TIMEOUT 900)

# The trial on a namespaced test network with kernel-made loss (deploy/netns/). Needs
# root, iproute2 and nftables; skips (77, reason printed) without them. About 2 minutes here.
# The script bounds each trial (150 s + its duration), so it ends and cleans up before CTest's
# timeout could kill it. Serial: the lossy lockstep trial wants both cores.
add_test(NAME netns_lossy_trial_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_test.sh ${CMAKE_BINARY_DIR}/bin
                 ${CMAKE_CURRENT_BINARY_DIR}/netns_trial)
set_tests_properties(netns_lossy_trial_test PROPERTIES
                     LABELS "integration;netns" SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 900)

# Robot mode against a real-time stream this test publishes (with a gap and bad frames).
# Serial: it paces to the wall clock, and the stall limit is judged on it.
swarm_add_test(robot_mode_test SOURCES robot_mode_test.cpp LIBS swarm_dds LABELS integration WHOLE)
target_compile_definitions(robot_mode_test PRIVATE
                           SWARM_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           SWARM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(robot_mode_test agent)
set_tests_properties(robot_mode_test PROPERTIES RUN_SERIAL TRUE TIMEOUT 120)

# The MR.CLAM replay on the committed 120 s excerpt of dataset 6, every mode.
set(SWARM_EXCERPT_DIR "${PROJECT_SOURCE_DIR}/tests/data/mrclam6-excerpt")
swarm_add_test(replay_trial_test SOURCES replay_trial_test.cpp
               LIBS nlohmann_json::nlohmann_json LABELS integration WHOLE)
target_compile_definitions(replay_trial_test PRIVATE SWARM_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           SWARM_EXCERPT_DIR="${SWARM_EXCERPT_DIR}")
add_dependencies(replay_trial_test swarm replay agent monitor centralized)
set_tests_properties(replay_trial_test PROPERTIES RUN_SERIAL TRUE TIMEOUT 700)

swarm_add_test(replay_bad_input_test SOURCES replay_bad_input_test.cpp LABELS integration)
target_compile_definitions(replay_bad_input_test PRIVATE SWARM_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           SWARM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
                           SWARM_EXCERPT_DIR="${SWARM_EXCERPT_DIR}")
add_dependencies(replay_bad_input_test swarm replay)
