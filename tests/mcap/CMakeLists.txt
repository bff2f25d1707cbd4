# MCAP recording and HTML report tests (labels `mcap`, `report`). The validators are node
# scripts under tools/ using npm packages nobody here wrote (scripts/install-npm.sh installs
# them); a short paper run made once (fixture) supplies the recordings and the report.
swarm_add_test(mcap_writer_test SOURCES mcap_writer_test.cpp LIBS swarm_mcap LABELS mcap)

find_program(SWARM_NODE node)
find_program(SWARM_CHROMIUM chromium)
set(run_dir ${CMAKE_CURRENT_BINARY_DIR}/paper_run)
set(validator ${PROJECT_SOURCE_DIR}/tools/mcap-check/validate.cjs)
if(NOT SWARM_NODE OR NOT EXISTS ${PROJECT_SOURCE_DIR}/node_modules/@mcap/core)
  add_test(NAME mcap_tools_missing COMMAND ${CMAKE_COMMAND} -E false)
  set_tests_properties(mcap_tools_missing PROPERTIES LABELS "mcap;report")
  message(WARNING "node or node_modules missing: run scripts/install-deps.sh and scripts/install-npm.sh")
  return()
endif()

add_test(NAME mcap_paper_run
         COMMAND ${CMAKE_COMMAND} -E env $<TARGET_FILE:swarm> run --scenario paper --duration 40
                 --out ${run_dir} --quiet)
set_tests_properties(mcap_paper_run PROPERTIES FIXTURES_SETUP mcap_run LABELS "mcap;report"
                     TIMEOUT 180 RUN_SERIAL TRUE)

foreach(mode odometry imu greedy)
  add_test(NAME mcap_validate_${mode}
           COMMAND ${SWARM_NODE} ${validator} ${run_dir}/${mode}/recording.mcap
                   --expect-topic /arena/walls --expect-topic /robot_3/estimate
                   --expect-topic /robot_3/truth --expect-topic /robot_3/error
                   --expect-topic /robot_3/map --expect-topic /robot_1/scan)
  set_tests_properties(mcap_validate_${mode} PROPERTIES FIXTURES_REQUIRED mcap_run LABELS mcap
                       TIMEOUT 120)
endforeach()
# The swarm scenario's peer detections are drawn between the robots (/peer_detections).
set(swarm_run_dir ${CMAKE_CURRENT_BINARY_DIR}/swarm_run)
add_test(NAME mcap_swarm_run
         COMMAND $<TARGET_FILE:swarm> run --scenario swarm --mode greedy-ci --duration 20
                 --out ${swarm_run_dir} --quiet)
set_tests_properties(mcap_swarm_run PROPERTIES FIXTURES_SETUP mcap_swarm LABELS mcap TIMEOUT 180
                     RUN_SERIAL TRUE)
add_test(NAME mcap_validate_swarm
         COMMAND ${SWARM_NODE} ${validator} ${swarm_run_dir}/greedy-ci/recording.mcap
                 --expect-topic /peer_detections --expect-topic /robot_6/estimate)
set_tests_properties(mcap_validate_swarm PROPERTIES FIXTURES_REQUIRED mcap_swarm LABELS mcap
                     TIMEOUT 120)
add_test(NAME mcap_truncated_reported
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/truncated_test.sh ${SWARM_NODE} ${validator}
                 ${run_dir}/greedy/recording.mcap ${CMAKE_CURRENT_BINARY_DIR}/truncated)
set_tests_properties(mcap_truncated_reported PROPERTIES FIXTURES_REQUIRED mcap_run LABELS mcap
                     TIMEOUT 120)

if(SWARM_CHROMIUM)
  add_test(NAME report_chromium
           COMMAND ${SWARM_NODE} ${PROJECT_SOURCE_DIR}/tools/report-check/check_report.cjs
                   ${run_dir} --chromium ${SWARM_CHROMIUM})
else()
  add_test(NAME report_chromium COMMAND ${CMAKE_COMMAND} -E echo
           "chromium not found: run scripts/install-deps.sh" COMMAND ${CMAKE_COMMAND} -E false)
endif()
set_tests_properties(report_chromium PROPERTIES FIXTURES_REQUIRED mcap_run LABELS report
                     TIMEOUT 360)
