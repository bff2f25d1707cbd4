#!/usr/bin/env bash
# Installs greedy-swarm's build and test dependencies from Debian 12's archive.
# Skips apt entirely when everything is already installed (fast re-runs, no network).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  cyclonedds-dev cyclonedds-tools          # DDS C API and idlc
  libeigen3-dev                            # estimation and geometry
  libprotobuf-dev protobuf-compiler        # scenario files (text format)
  libspdlog-dev                            # process logs
  libcli11-dev                             # command-line flags (header-only)
  libsystemd-dev                           # sd_notify for the robot's systemd unit
  libpng-dev zlib1g-dev                    # the monitor's map PNGs, MCAP's CRC-32
  nlohmann-json3-dev                       # summary.json / metrics.json (header-only)
  libgtest-dev libgmock-dev                # tests
  libbenchmark-dev                         # benchmarks
  nodejs                                   # MCAP validator, Foxglove schemas (install-npm.sh)
  chromium                                 # the report's browser test (headless)
  iproute2 nftables                        # the namespaced-network trial (deploy/netns/)
  universal-ctags                          # tools/long-functions.sh (function lengths)
)

# npm: Debian's package, unless the installed nodejs bundles it (NodeSource builds do).
command -v npm >/dev/null || packages+=(npm)

source "$(dirname "$0")/apt-install-missing.sh"
apt_install_missing install-deps "${packages[@]}"
