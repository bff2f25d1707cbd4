#!/usr/bin/env bash
# Installs what the aarch64 cross build and its emulated test need: Debian's cross
# compiler, qemu user-mode emulation and the agent's dependencies as multiarch :arm64 packages.
# Separate from install-deps.sh on purpose: the native build never needs any of this.
# Note: installing the :arm64 dev packages may upgrade some amd64 libraries to the same version
# (multiarch packages of one source must match). Skips apt when everything is present.
set -euo pipefail

packages=(
  g++-aarch64-linux-gnu                     # cross compiler (GCC 12) and aarch64 libc/libstdc++
  qemu-user                                 # qemu-aarch64 user-mode emulation (the cross test)
  cyclonedds-dev:arm64                      # libddsc for the robot (idlc stays the host's)
  libspdlog-dev:arm64 libfmt-dev:arm64      # process logs
  libprotobuf-dev:arm64                     # scenario file (text protobuf), read on the robot too
  libsystemd-dev:arm64                      # sd_notify (the robot's Type=notify unit)
  libcli11-dev                              # flags; header-only, architecture all
  libeigen3-dev                             # header-only, architecture all
  nlohmann-json3-dev                        # header-only (the top-level CMakeLists finds it)
  file binutils                             # `file`, readelf for the budget report
)

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)

if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "install-cross-deps: adding the arm64 architecture"
  "${sudo_cmd[@]}" dpkg --add-architecture arm64
fi

source "$(dirname "$0")/apt-install-missing.sh"
apt_install_missing install-cross-deps "${packages[@]}"
