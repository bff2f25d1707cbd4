# Cross-compiles greedy-swarm's agent for 64-bit ARM Linux robots (Raspberry Pi 4/5, Jetson,
# i.MX 8) with Debian's cross compiler and multiarch :arm64 dev packages installed on the host
# (scripts/install-cross-deps.sh). Used by the `aarch64` preset in CMakePresets.json.
#
# Multiarch, not a sysroot: the target's headers and libraries live in the host's / under
# */aarch64-linux-gnu, so CMake needs the library architecture (to find the :arm64 CMake
# configs of Cyclone DDS, spdlog and fmt, and libprotobuf) but no CMAKE_FIND_ROOT_PATH.
# Generators (idlc, protoc) are the host's: programs are never looked up as target binaries.
#
# SWARM_CROSS_STATIC_PROTOBUF=ON (below) makes a mostly-static agent (see docs/deployment.md).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# Host generators; target libraries and headers (multiarch paths sort them apart).
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)

# Emulation for anything CMake or CTest would run on the host (try_run, tests).
find_program(SWARM_QEMU_AARCH64 qemu-aarch64)
if(SWARM_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${SWARM_QEMU_AARCH64})
endif()

# A mostly-static agent: SWARM_CROSS_STATIC_PROTOBUF=ON links Debian's libprotobuf.a, so the
# robot needs no libprotobuf (the largest dependency). libstdc++ stays shared on purpose: the
# shared libspdlog (a C++ library) needs it anyway, and two copies of libstdc++ in one process
# (-static-libstdc++ next to a shared C++ library) is unsafe. Debian ships no static libddsc,
# libspdlog or libfmt: a fully static agent needs Cyclone built from source and spdlog's
# header-only target (see docs/deployment.md).
option(SWARM_CROSS_STATIC_PROTOBUF "Link libprotobuf statically into the agent" OFF)
if(SWARM_CROSS_STATIC_PROTOBUF)
  set(Protobuf_USE_STATIC_LIBS ON)
endif()
