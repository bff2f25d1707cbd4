#!/usr/bin/env bash
# The test command: installs dependencies, builds the release preset and runs every test,
# including the emulated aarch64 trial (label cross: the robot's agent cross-built and run
# under qemu-aarch64 against the native world and monitor). Measured on the 2-core VM: the
# cross test adds about 25 s plus the agent-only aarch64 build (about 2 min cold), and the
# cross packages install in under a minute, well inside CI's 30 min. SWARM_TEST_CROSS=0 leaves
# it out (no cross packages installed, nothing aarch64 built).
# Usage: scripts/test.sh [extra ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/install-npm.sh
if [ "${SWARM_TEST_CROSS:-1}" != "0" ]; then
  scripts/install-cross-deps.sh
fi
scripts/build.sh release
if [ "${SWARM_TEST_CROSS:-1}" != "0" ]; then
  ctest --preset release -j "$(nproc)" "$@"
else
  ctest --preset release -j "$(nproc)" -LE cross "$@"
fi
