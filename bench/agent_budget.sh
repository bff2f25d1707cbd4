#!/usr/bin/env bash
# The agent's budget on a robot, measured on this host:
#   1. per-step CPU of the pipeline (EKF + mapper, one URG-04LX scan): time per step, and the
#      instruction count under callgrind (stable across machines), from bench/agent_step_bench;
#   2. the agent process's peak RSS on a full paper trial (15 m map, lockstep), /usr/bin/time -v;
#   3. binary size (stripped), `file` and the NEEDED list, native and aarch64 (when built).
# usage: bench/agent_budget.sh [--bin DIR] [--aarch64-bin DIR] [--steps N] [--duration S]
#   --bin          native build's bin folder (default build/release/bin: needs agent_step_bench,
#                  swarm, world, monitor, agent)
#   --aarch64-bin  aarch64 build's bin folder (default build/aarch64/bin)
# Bounded: every run is under `timeout -s KILL`. Prints a summary block (its figures are in docs/results.md).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
bin=$repo/build/release/bin
a64_bin=$repo/build/aarch64/bin
steps=1875
duration_s=600
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin=$2; shift ;;
    --aarch64-bin) a64_bin=$2; shift ;;
    --steps) steps=$2; shift ;;
    --duration) duration_s=$2; shift ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "agent_budget: unknown argument '$1'" >&2; exit 1 ;;
  esac
  shift
done
for exe in agent_step_bench agent swarm world monitor; do
  [ -x "$bin/$exe" ] || { echo "agent_budget: $bin/$exe missing (build the release preset; bench needs libbenchmark-dev)"; exit 1; }
done
work=$(mktemp -d /tmp/greedy-swarm-budget.XXXXXX)

echo "== host: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) cores"
echo "== 1. pipeline per step, native ($steps steps of robot 1, paper scenario, greedy)"
timeout -s KILL 120 "$bin/agent_step_bench" --steps "$steps" | tee "$work/time.txt"
median_us=$(sed -n 's/.*median \([0-9.]*\) us.*/\1/p' "$work/time.txt")
p99_us=$(sed -n 's/.*p99 \([0-9.]*\) us.*/\1/p' "$work/time.txt")

ir_per_step=""
if command -v valgrind >/dev/null; then
  # Only AgentPipeline::Process is counted: generating the frames (the world's ray casting) is not.
  timeout -s KILL 600 valgrind --tool=callgrind --callgrind-out-file="$work/callgrind.out" \
    --toggle-collect='swarm::agent::AgentPipeline::Process*' \
    "$bin/agent_step_bench" --steps "$steps" >/dev/null 2>"$work/callgrind.txt"
  ir=$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' "$work/callgrind.txt")
  ir_per_step=$(( ir / steps ))
  echo "callgrind: $ir instructions in $steps steps: $ir_per_step per step"
  callgrind_annotate "$work/callgrind.out" 2>/dev/null | grep -E '^ *[0-9,]+ \(' | sed -n '2,7p' |
    sed -E 's/\(Eigen::Matrix[^)]*\)|\[[^]]*\]//g; s/^/  top: /'
else
  echo "callgrind: SKIPPED (apt-get install valgrind)"
fi

echo "== 2. agent peak RSS, full paper trial ($duration_s s simulated, 15 m map, lockstep)"
timeout -s KILL $(( 120 + duration_s )) "$bin/swarm" run --scenario paper --mode greedy \
  --duration "$duration_s" --out "$work/trial" --quiet --agent-binary "$bin/agent" \
  --agent-wrapper "/usr/bin/time -v" >/dev/null
rss_max=0
for log in "$work"/trial/greedy/logs/agent_*.log; do
  rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$log")
  cpu=$(awk -F': ' '/User time|System time/ { s += $2 } END { printf "%.2f", s }' "$log")
  echo "$(basename "$log" .log): peak RSS $rss kB, CPU (user+sys) $cpu s"
  [ "$rss" -gt "$rss_max" ] && rss_max=$rss
done

echo "== 3. binaries"
size_line() {  # label, binary, strip tool
  local stripped=$work/$(basename "$2").$1.stripped
  "$3" -o "$stripped" "$2"
  echo "$1: $(stat -c %s "$2") B, stripped $(stat -c %s "$stripped") B"
  echo "  $(file -b "$2" | cut -d, -f1-2)"
  echo "  NEEDED: $(readelf -d "$2" | sed -n 's/.*Shared library: \[\(.*\)\]/\1/p' | tr '\n' ' ')"
}
size_line native "$bin/agent" strip
if [ -x "$a64_bin/agent" ] && command -v aarch64-linux-gnu-strip >/dev/null; then
  size_line aarch64 "$a64_bin/agent" aarch64-linux-gnu-strip
else
  echo "aarch64: not built (cmake --preset aarch64 && cmake --build --preset aarch64)"
fi

# Cortex-A53 conversion, stated: in-order dual issue at 1.2 GHz (Raspberry Pi 3 class; Pi 4/5
# and Jetson cores are faster), IPC 0.5 for this scalar double code with a 0.5 MB grid, and
# 1.2x as many aarch64 instructions as x86-64 ones: 0.5 G x86 instructions per second.
if [ -n "$ir_per_step" ]; then
  awk -v ir="$ir_per_step" -v median="$median_us" -v p99="$p99_us" -v rss="$rss_max" 'BEGIN {
    a53_us = ir / 0.5e9 * 1e6
    # The mean cost from the count; the slow steps (mapped scans) scaled by p99/median of this host.
    p99_a53_us = a53_us * p99 / median
    printf "== budget: %d instructions per step (callgrind, x86-64, mean); %.1f us median, %.1f us p99 on this host\n", ir, median, p99
    printf "== Cortex-A53 estimate: %.0f us mean, %.0f us p99 per step; 32 ms step / 10 = 3200 us: margin %.0fx (mean), %.0fx (p99)\n", a53_us, p99_a53_us, 3200 / a53_us, 3200 / p99_a53_us
    printf "== peak RSS %.1f MB (target <= 32 MB)\n", rss / 1024
  }'
fi
echo "(work files in $work)"
