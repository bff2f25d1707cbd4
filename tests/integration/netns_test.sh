#!/usr/bin/env bash
# The harsh-comms acceptance on a real (namespaced) network: with 20 % kernel-level loss on the
# robot-to-robot links (nftables on the test bridge) and the agents' own 50 ms latency,
# greedy-ci's mean RMSE (4 robots, one beacon, 120 s, seed 1) stays within 1.5x of a lossless
# run of the same trial on the same network, and no DDS packet leaves the test network.
# deploy/netns/run-netns-trial.sh does the work and the checks; this fixes the acceptance's
# parameters. Exits 77 (CTest's SKIP_RETURN_CODE) with the reason when the machine cannot make
# network namespaces (not root, no iproute2 or nftables).
#   usage: tests/integration/netns_test.sh BIN_DIR OUT_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:?usage: netns_test.sh BIN_DIR OUT_DIR}
out=${2:?usage: netns_test.sh BIN_DIR OUT_DIR}
rm -rf "${out:?}"
mkdir -p "$out"
exec bash "$here/../../deploy/netns/run-netns-trial.sh" --bin "$bin" --out "$out" \
  --scenario swarm --mode greedy-ci --robots 4 --duration 120 --seed 1 \
  --loss-percent 20 --loss-scope peers --latency-ms 50 \
  --baseline --max-rmse-ratio 1.5
