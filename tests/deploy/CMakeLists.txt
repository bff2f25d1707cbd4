# Deployment tests. Both are scripts in deploy/scripts/ that CI or a developer can also
# run by hand; both exit 77 (skipped, with the reason printed) when their tools are missing.

# The aarch64 agent (built here from the aarch64 preset) under qemu-aarch64 against this
# build's native world and monitor; the trial must match a native run of the same seed.
# Needs scripts/install-cross-deps.sh. Serial: three emulated agents want both cores.
add_test(NAME cross_aarch64_paper_trial
         COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/scripts/cross-trial.sh --build
                 --native-bin ${CMAKE_BINARY_DIR}/bin --duration 20
                 --out ${CMAKE_CURRENT_BINARY_DIR}/cross_trial)
set_tests_properties(cross_aarch64_paper_trial PROPERTIES
                     LABELS cross SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 900)

# The robot's systemd unit passes `systemd-analyze verify` (in a staged root, nothing installed).
add_test(NAME deploy_systemd_unit_verify
         COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/scripts/verify-unit.sh)
set_tests_properties(deploy_systemd_unit_verify PROPERTIES
                     LABELS "cross;deploy" SKIP_RETURN_CODE 77 TIMEOUT 60)
