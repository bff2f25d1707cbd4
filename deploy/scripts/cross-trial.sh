#!/usr/bin/env bash
# The cross test: runs the aarch64 agent under qemu-aarch64 user-mode emulation
# against the native x86 world and monitor over loopback DDS, and compares the trial with a
# native run of the same scenario and seed.
#
#   deploy/scripts/cross-trial.sh [--build] [--native-bin DIR] [--agent PATH] [--duration S]
#                                 [--seed N] [--tolerance-m M] [--out DIR]
#
# --build        configure and build the aarch64 agent first (preset aarch64, build/aarch64)
# --native-bin   folder with the native swarm, world and monitor (default build/release/bin)
# --agent        the aarch64 agent (default build/aarch64/bin/agent)
# --tolerance-m  largest allowed difference between the two runs of any estimate (x or y, any
#                robot, any scored sample), of each robot's error metrics in summary.json
#                (peak, RMSE, final; heading as rad), default 0.001 m; the counts (fused,
#                gated, rejected, samples, last step) must be equal. Seen here: 3e-13 m.
#                (A robot's t = 0 sample may be missing from one run: see below.)
# Every robot's agent is emulated (the launcher's --agent-binary/--agent-wrapper). Exits 0 on a
# match, 1 on a mismatch or failure, 77 (CTest's SKIP_RETURN_CODE) when the cross compiler or
# qemu is missing: scripts/install-cross-deps.sh installs them.
# Every run is bounded: each trial is under `timeout -s KILL` (a hung qemu ignores SIGTERM).
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=0
native_bin=$repo/build/release/bin
agent=$repo/build/aarch64/bin/agent
duration_s=20
seed=1
tolerance_m=0.001
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=1 ;;
    --native-bin) native_bin=$2; shift ;;
    --agent) agent=$2; shift ;;
    --duration) duration_s=$2; shift ;;
    --seed) seed=$2; shift ;;
    --tolerance-m) tolerance_m=$2; shift ;;
    --out) out=$2; shift ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "cross-trial: unknown argument '$1' (see --help)" >&2; exit 1 ;;
  esac
  shift
done

skip() { echo "cross-trial: SKIP: $*"; exit 77; }
qemu=$(command -v qemu-aarch64 || true)
[ -n "$qemu" ] || skip "qemu-aarch64 not installed (run scripts/install-cross-deps.sh)"
command -v aarch64-linux-gnu-gcc >/dev/null ||
  skip "aarch64-linux-gnu-gcc not installed (run scripts/install-cross-deps.sh)"
dpkg-query -W -f='${Status}' cyclonedds-dev:arm64 2>/dev/null | grep -q "install ok installed" ||
  skip "cyclonedds-dev:arm64 not installed (run scripts/install-cross-deps.sh)"
for exe in swarm world monitor; do
  [ -x "$native_bin/$exe" ] || { echo "cross-trial: $native_bin/$exe missing (build the release preset)"; exit 1; }
done

if [ $build -eq 1 ]; then
  echo "cross-trial: building the aarch64 agent (preset aarch64)"
  (cd "$repo" && cmake --preset aarch64 >/dev/null && cmake --build --preset aarch64 --target agent) ||
    { echo "cross-trial: aarch64 build failed"; exit 1; }
fi
[ -x "$agent" ] || { echo "cross-trial: $agent missing (cmake --preset aarch64 && cmake --build --preset aarch64, or --build)"; exit 1; }
file -L "$agent" | grep -q "ARM aarch64" || { echo "cross-trial: $agent is not an aarch64 binary: $(file -L "$agent")"; exit 1; }

[ -n "$out" ] || out=$(mktemp -d /tmp/greedy-swarm-cross.XXXXXX)
mkdir -p "$out"
# qemu 7.2 lacks IP_MULTICAST_IF: the shim turns that one setsockopt failure into success.
shim=$out/multicast_if_shim.so
aarch64-linux-gnu-gcc -shared -fPIC -O2 -Wall -Wextra -o "$shim" "$repo/deploy/qemu/multicast_if_shim.c" -ldl
# No -L: with the cross loader every pthread_create hung; the multiarch loader works.
wrapper="$qemu -E LD_PRELOAD=$shim"

# The paper scenario with a longer startup wait: an emulated agent needs seconds to load its
# libraries under qemu, more than 20 s (the default) when the machine is busy. Lockstep results
# do not depend on it.
scenario=$out/paper-cross.pbtxt
sed "s|^arena_file: \"paper_arena.csv\"|arena_file: \"$repo/scenarios/paper_arena.csv\"|" \
  "$repo/scenarios/paper.pbtxt" > "$scenario"
grep -q "^arena_file: \"/" "$scenario" || { echo "cross-trial: scenarios/paper.pbtxt has no arena_file line to rewrite"; exit 1; }
grep -q "^timing" "$scenario" && { echo "cross-trial: scenarios/paper.pbtxt has a timing block: merge startup_timeout_s into it here"; exit 1; }
echo "timing { startup_timeout_s: 120 }" >> "$scenario"

# Lockstep: the world waits for every agent, so emulation slows the run but not its results.
limit_s=$(( 240 + duration_s * 10 ))
run_trial() {  # name, extra launcher flags...
  local name=$1; shift
  rm -rf "${out:?}/$name"
  local start=$SECONDS
  if ! timeout -s KILL "$limit_s" "$native_bin/swarm" run --scenario "$scenario" --mode greedy \
      --duration "$duration_s" --seed "$seed" --out "$out/$name" --quiet "$@" >"$out/$name.txt" 2>&1; then
    echo "cross-trial: the $name trial failed; its output and logs:"
    cat "$out/$name.txt"
    tail -n 5 "$out/$name"/greedy/logs/*.log 2>/dev/null || true
    exit 1
  fi
  echo "cross-trial: $name trial: $(( SECONDS - start )) s wall"
  cat "$out/$name.txt"
}
run_trial native
run_trial aarch64 --agent-binary "$agent" --agent-wrapper "$wrapper"
grep -h "done at step" "$out"/aarch64/greedy/logs/agent_*.log | sed 's/^/cross-trial: aarch64 /'

# Compare the scored samples (errors.csv: one line per robot per scored step; both runs are
# lockstep with the same seed, so every scored step must match). One exception, counted and
# printed: a robot's very first sample (t = 0) may be absent from either run. The monitor is
# ready once it has matched every agent's estimate writer, but an agent's writer can still be
# discovering the monitor's reader when it publishes step 0, and that one sample is then not
# delivered. It happens in native-only runs too (a startup race of the trial, not of the
# emulation); only the t = 0 row can be affected, because the world's first frame is what
# makes an agent publish.
startup_missing=$out/startup_missing.txt
awk -F, -v tol="$tolerance_m" -v startup_file="$startup_missing" '
  FNR == 1 { next }
  NR == FNR { key[$1 "," $2] = $0; n_native++; next }
  {
    k = $1 "," $2
    seen[k] = 1
    if (!(k in key)) { if ($1 + 0 == 0) { startup++; startup_robot[$2] = 1 } else missing++; next }
    split(key[k], a, ",")
    n++
    for (c = 6; c <= 7; c++) { d = $c - a[c]; if (d < 0) d = -d; if (d > dxy) dxy = d }
    d = $8 - a[8]; if (d < 0) d = -d; if (d > 3.14159265) d = 6.28318531 - d; if (d > dth) dth = d
    if ($6 != a[6] || $7 != a[7] || $8 != a[8]) differ++
    se_native[$2] += a[9] * a[9]; se_cross[$2] += $9 * $9; count[$2]++
  }
  END {
    for (k in key) if (!(k in seen)) {
      split(k, p, ","); if (p[1] + 0 == 0) { startup++; startup_robot[p[2]] = 1 } else missing++
    }
    robots = ""; for (r in startup_robot) robots = robots " " r
    print robots > startup_file
    printf "cross-trial: %d scored samples compared, %d differ in the printed digits, %d missing, %d t=0 samples in only one run (startup race)\n", n, differ, missing, startup
    printf "cross-trial: largest estimate difference: %.6f m (x/y), %.6f rad (heading)\n", dxy, dth
    bad = (n == 0 || missing > 0 || dxy > tol || dth > tol)
    for (r in count) {
      rn = sqrt(se_native[r] / count[r]); rc = sqrt(se_cross[r] / count[r]); d = rn - rc; if (d < 0) d = -d
      printf "cross-trial: robot %s RMSE native %.5f m, aarch64 %.5f m, difference %.6f m\n", r, rn, rc, d
      if (d > tol) bad = 1
    }
    printf "cross-trial: tolerance %.3f m / %.3f rad: %s\n", tol, tol, bad ? "MISMATCH" : "match"
    exit bad
  }' "$out/native/greedy/errors.csv" "$out/aarch64/greedy/errors.csv"
# summary.json at full precision: pretty-printed alike, so compare line by line (wall times
# aside): counts exactly, metrics within the tolerance. For a robot whose t = 0 sample is in
# only one run, its sample count and effective-sample count may differ (by that one sample).
paste -d'\t' "$out/native/summary.json" "$out/aarch64/summary.json" | awk -F'\t' -v tol="$tolerance_m" -v startup=" $(cat "$startup_missing") " '
  function value(line) { sub(/^[^:]*: */, "", line); sub(/,$/, "", line); return line }
  $1 ~ /"wall_s"/ { next }
  $1 ~ /^        "[0-9]+": \{/ { robot = $1; gsub(/[^0-9]/, "", robot) }
  $1 ~ /"(samples|nees_effective_samples)"/ && index(startup, " " robot " ") > 0 {
    if ($1 ~ /"samples"/ && (value($1) - value($2)) ^ 2 != 1) { printf "cross-trial: summary samples of robot %s: %s vs %s\n", robot, value($1), value($2); bad = 1 }
    next
  }
  $1 ~ /: -?[0-9]/ || $1 ~ /^ *-?[0-9][-+.eE0-9]*,?$/ {  # "key": number, or an array element
    a = value($1); b = value($2); d = a - b; if (d < 0) d = -d
    name = $1; sub(/^ *"/, "", name); sub(/".*/, "", name)
    if ($1 !~ /:/) name = last_key "[]"
    if (a ~ /^-?[0-9]+$/ && b ~ /^-?[0-9]+$/) { if (a != b) { printf "cross-trial: summary %s: %s vs %s\n", name, a, b; bad = 1 } ; next }
    if (name != "nees_mean" && d > tol) { printf "cross-trial: summary %s: %s vs %s\n", name, a, b; bad = 1 }
    if (d > worst) { worst = d; worst_name = name }
    n++
    next
  }
  $1 ~ /^ *"[^"]*": *\[/ { last_key = $1; sub(/^ *"/, "", last_key); sub(/".*/, "", last_key) }
  $1 != $2 { printf "cross-trial: summary differs in structure: %s | %s\n", $1, $2; bad = 1 }
  END {
    printf "cross-trial: summary.json: %d metrics compared, largest difference %.3g (%s), counts %s\n", n, worst, worst_name, bad ? "or metrics DIFFER" : "equal"
    exit bad
  }'
echo "cross-trial: results in $out"
