#!/usr/bin/env bash
# Regenerates the results tables of docs/results.md and the README's excerpts: runs each
# selected experiment with the release build, then bench/results_tables.py writes its table
# between the `<!-- results:NAME begin/end -->` markers, under one header line (date, commit,
# machine, load, wall time). A number in the documents is therefore one a run printed.
#
# usage: bench/results.sh [--build DIR] [--runs DIR] [--resume] [--seed N] [--seeds "2 3"]
#                         [--dataset DIR] [--print] [TABLE...]
#   TABLE       paper      the paper scenario, 3 robots, 600 s, odometry / imu / greedy
#               swarm      the swarm scenario, 6 robots, 600 s, five modes
#               seeds      the swarm scenario again for each of --seeds
#               anchorless swarm-anchorless, 300 s, five modes
#               comms      the cases of comms_trial_test: swarm, 240 s, seed 3, seven runs
#               mrclam     the MR.CLAM replay (scenario mrclam, --dataset DIR), five modes
#               sweep      `swarm sweep --jobs 2`: 31 cells of 600 s (about 19 min on 2 idle cores)
#               correction fused_correction_bench (Google Benchmark)
#               all        every table above
#     default:  paper swarm
#   --build DIR  release build folder (default build/release; needs swarm, world, agent,
#                monitor, centralized, and fused_correction_bench for `correction`)
#   --runs DIR   where the run folders go (default runs/results-<time>; kept)
#   --resume     keep the runs of --runs DIR that finished (a summary.json) and re-tabulate
#                them under the header line they were made with; run only what is missing
#   --seed N     seed of paper, swarm and anchorless (default 1)
#   --seeds LIST seeds of the `seeds` table (default "2 3")
#   --dataset DIR the unpacked MR.CLAM dataset of the `mrclam` table (default
#                /tmp/replay-data/MRCLAM_Dataset6; needs `replay` in the build too)
#   --print      print the tables instead of writing docs/results.md and README.md
# Wall times depend on the machine and on what else runs on it: each header says how loaded it
# was when the table started. Every run is bounded by `timeout`; a failed run stops the script
# with the launcher's exit code (1 a process failed, 2 bad input, 3 timeout; 124 or 137 if
# `timeout` had to stop it).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=$repo/build/release
runs=""
seed=1
seeds="2 3"
dataset=/tmp/replay-data/MRCLAM_Dataset6
print=false
resume=false
tables=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build|--runs|--seed|--seeds|--dataset)
      [ $# -ge 2 ] || { echo "results.sh: $1 needs a value (try --help)" >&2; exit 2; } ;;
  esac
  case "$1" in
    --build)
      [ -d "$2" ] || { echo "results.sh: --build '$2' is not a folder" >&2; exit 2; }
      build=$(cd "$2" && pwd); shift ;;
    --runs) runs=$2; shift ;;
    --resume) resume=true ;;
    --seed) seed=$2; shift ;;
    --seeds) seeds=$2; shift ;;
    --dataset) dataset=$2; shift ;;
    --print) print=true ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    paper|swarm|seeds|anchorless|comms|mrclam|sweep|correction) tables+=("$1") ;;
    all) tables+=(paper swarm seeds anchorless comms mrclam sweep correction) ;;
    *) echo "results.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
  shift
done
[ ${#tables[@]} -gt 0 ] || tables=(paper swarm)
[[ "$seed" =~ ^[0-9]+$ ]] || { echo "results.sh: --seed '$seed' is not a number" >&2; exit 2; }
for s in $seeds; do
  [[ "$s" =~ ^[0-9]+$ ]] || { echo "results.sh: --seeds entry '$s' is not a number" >&2; exit 2; }
done
bin=$build/bin
for exe in swarm world agent monitor centralized; do
  [ -x "$bin/$exe" ] || { echo "results.sh: $bin/$exe missing (cmake --build $build)" >&2; exit 2; }
done
if [[ " ${tables[*]} " == *" mrclam "* ]]; then
  [ -x "$bin/replay" ] || { echo "results.sh: $bin/replay missing (cmake --build $build)" >&2; exit 2; }
  [ -d "$dataset" ] || {
    echo "results.sh: --dataset '$dataset' is not a folder (unpack a MR.CLAM dataset there)" >&2
    exit 2; }
  dataset=$(cd "$dataset" && pwd)
fi
runs=${runs:-$repo/runs/results-$(date -u +%Y%m%d-%H%M%S)}
mkdir -p "$runs"
runs=$(cd "$runs" && pwd)
doc=$repo/docs/results.md
readme=$repo/README.md

os_name=$(. /etc/os-release 2>/dev/null && echo "$PRETTY_NAME" || uname -s)
machine="$(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) cores, $os_name"
commit=$(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)
# The tables describe the code that made them, not the documents they are written into nor the
# tabulation (this script and results_tables.py).
if [ -n "$(git -C "$repo" status --porcelain -- . ':!docs' ':!README.md' ':!bench/results.sh' \
           ':!bench/results_tables.py' 2>/dev/null)" ]; then
  commit="$commit with uncommitted changes"
fi
load() { cut -d' ' -f1 /proc/loadavg; }

table=""   # the table being made
fresh=false  # whether it ran anything (else, on --resume, its stored header line is reused)

# header WHAT START_EPOCH START_LOAD: the provenance line of the table being made, kept in
# $runs/$table.header so that --resume re-tabulates kept runs under the line they were made with.
header() {
  local file=$runs/$table.header
  if ! $fresh; then
    if [ -f "$file" ]; then
      cat "$file"
    else  # kept runs that this script did not make: say so rather than guess their provenance
      echo "$1: tabulated $(date -u +%Y-%m-%d) by bench/results.sh from runs kept in $runs" \
           "(made elsewhere: commit, machine and wall time not recorded)"
    fi
    return 0
  fi
  local wall=$(( $(date +%s) - $2 ))
  echo "$1: generated $(date -u +%Y-%m-%d) by bench/results.sh at commit $commit on $machine" \
       "(load $3 at start, other work sharing the cores), ${wall} s wall" | tee "$file"
}

# run OUT SECONDS ARGS...: one `swarm run`, bounded by SECONDS; the launcher's table goes to
# OUT.table.txt, its errors to OUT.stderr.txt.
run() {
  local out=$1 limit=$2
  shift 2
  if $resume && [ -f "$out/summary.json" ]; then
    echo "== kept $out" >&2
    return 0
  fi
  fresh=true
  rm -rf "$out"
  echo "== swarm run $* --no-record --out $out" >&2
  local rc=0
  timeout -k 30 "$limit" "$bin/swarm" run "$@" --no-record --quiet --out "$out" \
    > "$out.table.txt" 2> "$out.stderr.txt" || rc=$?
  if [ "$rc" -ne 0 ]; then
    echo "results.sh: swarm run $* failed with exit $rc (see $out.stderr.txt)" >&2
    tail -n 5 "$out.stderr.txt" >&2 || true
    exit "$rc"
  fi
}

write() {  # write TABLE HEADER INPUT...
  if $print; then
    python3 "$repo/bench/results_tables.py" "$@"
  else
    python3 "$repo/bench/results_tables.py" "$@" --doc "$doc" --readme "$readme"
  fi
}

# The cases of tests/integration/comms_trial_test: label | mode | flags of `swarm run`.
comms_cases=(
  "lossless|greedy-ci|"
  "no peers|imu|"
  "100 % loss|greedy-ci|--loss 1"
  "50 % loss, 200 +- 50 ms|greedy-ci|--loss 0.5 --latency-ms 200 --jitter-ms 50"
  "500 ms, replay|greedy-ci|--latency-ms 500 --late-policy replay"
  "500 ms, as current|greedy-ci|--latency-ms 500 --late-policy as-current"
  "500 ms, drop late|greedy-ci|--latency-ms 500 --late-policy drop"
)

for table in "${tables[@]}"; do
  fresh=false
  start=$(date +%s)
  start_load=$(load)
  case "$table" in
    paper)
      run "$runs/paper" 1800 --scenario paper --seed "$seed"
      write paper "$(header "Paper, seed $seed" "$start" "$start_load")" "$runs/paper" ;;
    swarm)
      run "$runs/swarm" 3600 --scenario swarm --seed "$seed"
      write swarm "$(header "Swarm, seed $seed" "$start" "$start_load")" "$runs/swarm" ;;
    seeds)
      dirs=()
      # The swarm table's run, when there is one, is the first seed's row.
      [ -f "$runs/swarm/summary.json" ] && dirs+=("$runs/swarm")
      for s in $seeds; do
        run "$runs/seed-$s" 3600 --scenario swarm --seed "$s"
        dirs+=("$runs/seed-$s")
      done
      write seeds "$(header "Swarm, seeds $seeds" "$start" "$start_load")" "${dirs[@]}" ;;
    anchorless)
      run "$runs/anchorless" 3600 --scenario swarm-anchorless --seed "$seed" --duration 300
      write anchorless "$(header "Anchorless, seed $seed" "$start" "$start_load")" \
        "$runs/anchorless" ;;
    comms)
      dirs=()
      i=0
      for entry in "${comms_cases[@]}"; do
        IFS='|' read -r label mode flags <<< "$entry"
        i=$((i + 1))
        # shellcheck disable=SC2086  # the flags are separate words
        run "$runs/comms-$i" 1800 --scenario swarm --seed 3 --duration 240 --mode "$mode" $flags
        echo "$label${flags:+ (\`$flags\`)}" > "$runs/comms-$i/label.txt"
        dirs+=("$runs/comms-$i")
      done
      write comms "$(header "Comms, seed 3, 240 s" "$start" "$start_load")" "${dirs[@]}" ;;
    mrclam)
      run "$runs/mrclam" 3600 --scenario mrclam --dataset "$dataset"
      write mrclam "$(header "MR.CLAM $(basename "$dataset")" "$start" "$start_load")" \
        "$runs/mrclam" ;;
    sweep)
      if ! { $resume && [ -f "$runs/sweep/sweep.md" ]; }; then
        fresh=true
        rm -rf "$runs/sweep"
        echo "== swarm sweep --out $runs/sweep --jobs 2" >&2
        rc=0
        timeout -k 30 7200 "$bin/swarm" sweep --out "$runs/sweep" --jobs 2 > "$runs/sweep.txt" 2>&1 \
          || rc=$?
        if [ "$rc" -ne 0 ]; then
          echo "results.sh: swarm sweep failed with exit $rc (see $runs/sweep.txt)" >&2
          exit "$rc"
        fi
      fi
      $print || cp "$runs/sweep/sweep.svg" "$repo/docs/sweep.svg"
      write sweep "$(header "Sweep, seed 1" "$start" "$start_load")" "$runs/sweep" ;;
    correction)
      [ -x "$bin/fused_correction_bench" ] || {
        echo "results.sh: $bin/fused_correction_bench missing (needs libbenchmark-dev)" >&2; exit 2; }
      if ! { $resume && [ -s "$runs/correction.json" ]; }; then
        fresh=true
        echo "== fused_correction_bench --benchmark_min_time=0.2" >&2
        timeout -k 10 600 "$bin/fused_correction_bench" --benchmark_min_time=0.2 \
          --benchmark_format=json > "$runs/correction.json"
      fi
      write correction "$(header "Correction cost" "$start" "$start_load")" \
        "$runs/correction.json" ;;
  esac
done
echo "results.sh: runs in $runs" >&2
