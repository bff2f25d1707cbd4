#!/usr/bin/env bash
# A swarm trial on a small test network of Linux network namespaces, with link faults made by
# the kernel (docs/comms-faults.md). Needs root, `ip netns` and nftables.
#
#   deploy/netns/run-netns-trial.sh [--loss-percent P] [--loss-scope peers|all]
#       [--latency-ms MS] [--jitter-ms MS] [--kernel-delay-ms MS] [--rate-kbit R]
#       [--scenario S] [--mode M] [--robots N] [--agent-hosts K] [--duration S] [--seed N]
#       [--baseline] [--max-rmse-ratio X] [--bin DIR] [--out DIR] [-- SWARM_RUN_FLAGS...]
#
# The network, all of it made by this script and removed when it ends (also on failure,
# Ctrl-C or SIGTERM; names carry the prefix gs<pid> so parallel runs never collide):
#   gs<pid>-br   the "switch": bridge br0, one veth port p<i> per host, the nftables loss rule
#   gs<pid>-h0   world, monitor and the swarm launcher: 10.213.0.1
#   gs<pid>-h<k> agent host k (k = 1..K): 10.213.0.(64+k); robots go round-robin over the K
#                hosts (default K = robots: one robot per host, every peer message crosses
#                the bridge; agents sharing a host talk over that host's own stack, no faults)
# Every host's only link is a veth end named swarm0; deploy/netns/cyclonedds-netns.xml binds
# Cyclone to it (SPDP multicast on the bridge, data unicast, quicker loss recovery than Cyclone's
# defaults: see the file). No namespace has a route or link
# to the root namespace: nothing can reach eth0. The script checks it anyway (see the end).
#
# --loss-percent P   nftables on the bridge's forward hook drops P % of UDP packets, at random
#                    (`numgen random mod 100 < P`). --loss-scope peers (default): only packets
#                    from one agent host to another (10.213.0.64/26 to 10.213.0.64/26), the
#                    robot-to-robot radio; all: every forwarded UDP packet, also the world's
#                    sensor frames, the lockstep reports and the monitor's data.
# --latency-ms, --jitter-ms   passed to `swarm run`: the agents' own latency injection.
# --kernel-delay-ms MS        netem delay on every bridge port toward an agent host (each packet
#                    into an agent host waits MS), where the kernel has netem (probed with a real
#                    `tc qdisc add ... netem` in a scratch namespace); where not, the script says
#                    so and stops (exit 2): use --latency-ms.
# --rate-kbit R      tbf rate limit on each agent host's uplink for its traffic to other agent
#                    hosts (htb classifies by destination, tbf shapes the peer class).
# -- FLAGS           passed to every `swarm run` (e.g. -- --realtime --rate 2).
# --baseline         first runs the same trial on the same network without any fault (no loss,
#                    no delay, no rate limit), then the faulty one, and compares the mean RMSE
#                    over the non-anchor robots; --max-rmse-ratio X fails (exit 1) above X.
# Exit: 0 ok, 1 failure (trial failed, ratio above X, DDS packets seen outside the test network,
# a trial process outside its namespace), 2 bad input, 77 cannot run here (reason printed).
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
here=$repo/deploy/netns
bin=$repo/build/release/bin
loss_percent=0
loss_scope=peers
latency_ms=""
jitter_ms=""
kernel_delay_ms=""
rate_kbit=""
scenario=swarm
mode=greedy-ci
robots=4
agent_hosts=""
duration_s=60
seed=1
baseline=0
max_ratio=""
out=""
extra_flags=()
usage() { sed -n '2,39p' "$0"; }
bad() { echo "netns-trial: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  [ $# -ge 2 ] || case "$1" in --baseline|-h|--help|--) ;; *) bad "$1 needs a value" ;; esac
  case "$1" in
    --loss-percent) loss_percent=$2; shift ;;
    --loss-scope) loss_scope=$2; shift ;;
    --latency-ms) latency_ms=$2; shift ;;
    --jitter-ms) jitter_ms=$2; shift ;;
    --kernel-delay-ms) kernel_delay_ms=$2; shift ;;
    --rate-kbit) rate_kbit=$2; shift ;;
    --scenario) scenario=$2; shift ;;
    --mode) mode=$2; shift ;;
    --robots) robots=$2; shift ;;
    --agent-hosts) agent_hosts=$2; shift ;;
    --duration) duration_s=$2; shift ;;
    --seed) seed=$2; shift ;;
    --baseline) baseline=1 ;;
    --max-rmse-ratio) max_ratio=$2; shift ;;
    --bin) bin=$2; shift ;;
    --out) out=$2; shift ;;
    -h|--help) usage; exit 0 ;;
    --) shift; extra_flags=("$@"); break ;;
    *) bad "unknown argument '$1' (see --help)" ;;
  esac
  shift
done
is_uint() { [[ $1 =~ ^[0-9]+$ ]]; }
is_number() { [[ $1 =~ ^[0-9]+([.][0-9]+)?$ ]]; }
is_uint "$loss_percent" && [ "$loss_percent" -le 100 ] || bad "--loss-percent: an integer 0..100, not '$loss_percent'"
[[ "$mode" =~ ^[a-z-]+$ ]] && [ "$mode" != all ] || bad "--mode: one mode (e.g. greedy-ci), not '$mode'"
[ "$loss_scope" = peers ] || [ "$loss_scope" = all ] || bad "--loss-scope: peers or all, not '$loss_scope'"
is_uint "$robots" && [ "$robots" -ge 1 ] && [ "$robots" -le 60 ] || bad "--robots: 1..60, not '$robots'"
[ -n "$agent_hosts" ] || agent_hosts=$robots
is_uint "$agent_hosts" && [ "$agent_hosts" -ge 1 ] && [ "$agent_hosts" -le "$robots" ] ||
  bad "--agent-hosts: 1..robots ($robots), not '$agent_hosts'"
is_number "$duration_s" || bad "--duration: seconds, not '$duration_s'"
for value in "$latency_ms" "$jitter_ms" "$kernel_delay_ms" "$max_ratio"; do
  [ -z "$value" ] || is_number "$value" || bad "not a number: '$value'"
done
[ -z "$rate_kbit" ] || { is_uint "$rate_kbit" && [ "$rate_kbit" -ge 8 ]; } || bad "--rate-kbit: an integer >= 8, not '$rate_kbit'"
[ -z "$max_ratio" ] || [ $baseline -eq 1 ] || bad "--max-rmse-ratio needs --baseline"

skip() { echo "netns-trial: SKIP: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "needs root (network namespaces, nftables)"
command -v ip >/dev/null || skip "ip (iproute2) not installed"
command -v nft >/dev/null || skip "nft not installed (apt-get install nftables; scripts/install-deps.sh does)"
command -v tc >/dev/null || skip "tc (iproute2) not installed"
for exe in swarm world agent monitor $([ "$mode" != centralized ] || echo centralized); do
  [ -x "$bin/$exe" ] || { echo "netns-trial: $bin/$exe missing (build the release preset)" >&2; exit 1; }
done
[ -n "$out" ] || out=$(mktemp -d /tmp/greedy-swarm-netns.XXXXXX)
mkdir -p "$out"
out=$(cd "$out" && pwd)
# The launcher splits the agent wrapper on spaces.
[[ "$out$here" != *" "* ]] || bad "paths with spaces are not supported: $out, $here"

prefix=gs$$
bridge_ns=$prefix-br
world_ns=$prefix-h0
watch_table=${prefix}_watch
created_ns=()
watch_created=0
trial_pid=""

# --- cleanup: only what this run made ----------------------------------------------------
# Processes: the trial's launcher by its pid (it stops its own process group), then every
# process still inside one of our namespaces (only this run's trial can be there) by pid.
stop_trial() {
  [ -n "$trial_pid" ] || return 0
  if kill -0 "$trial_pid" 2>/dev/null; then
    kill -TERM "$trial_pid" 2>/dev/null || true
    for _ in $(seq 100); do kill -0 "$trial_pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$trial_pid" 2>/dev/null || true
  fi
  wait "$trial_pid" 2>/dev/null || true
  trial_pid=""
}
kill_ns_processes() {  # namespace
  local pids
  pids=$(ip netns pids "$1" 2>/dev/null || true)
  [ -n "$pids" ] || return 0
  echo "netns-trial: cleanup: stopping leftover processes in $1: $(echo $pids)"
  kill -TERM $pids 2>/dev/null || true
  for _ in $(seq 30); do
    pids=$(ip netns pids "$1" 2>/dev/null || true)
    [ -n "$pids" ] || return 0
    sleep 0.1
  done
  kill -KILL $pids 2>/dev/null || true
  sleep 0.2
}
cleanup() {
  local status=$?
  trap - EXIT INT TERM
  stop_trial
  local ns
  for ns in "${created_ns[@]}"; do kill_ns_processes "$ns"; done
  # Deleting a namespace deletes its veth ends (and so both ends of the pair), its bridge,
  # its qdiscs and its nftables tables.
  for ns in "${created_ns[@]}"; do ip netns del "$ns" 2>/dev/null || echo "netns-trial: cleanup: could not delete $ns" >&2; done
  [ $watch_created -eq 0 ] || nft delete table inet "$watch_table" 2>/dev/null ||
    echo "netns-trial: cleanup: could not delete nftables table inet $watch_table" >&2
  local left
  left=$(ip netns list | awk -v p="$prefix-" 'index($1, p) == 1 { print $1 }')
  [ -z "$left" ] || { echo "netns-trial: cleanup: namespaces left: $left" >&2; status=1; }
  if nft list table inet "$watch_table" >/dev/null 2>&1; then
    echo "netns-trial: cleanup: table inet $watch_table left" >&2; status=1
  fi
  [ ${#created_ns[@]} -eq 0 ] || echo "netns-trial: cleanup: removed ${created_ns[*]}$([ $watch_created -eq 0 ] || echo " and table inet $watch_table")"
  exit $status
}
trap cleanup EXIT
trap 'echo "netns-trial: interrupted" >&2; exit 130' INT
trap 'echo "netns-trial: terminated" >&2; exit 143' TERM

add_ns() {  # explicit returns: set -e does not hold in a function called from `||`
  ip netns add "$1" || return 1
  created_ns+=("$1")
  ip -n "$1" link set lo up || return 1
}

# --- can this machine do it at all? (a scratch namespace; also the netem probe) ----------
probe_ns=$prefix-probe
add_ns "$probe_ns" 2>/dev/null || skip "cannot create a network namespace here ('ip netns add' failed)"
ip -n "$probe_ns" link add v0 type veth peer name v1 || skip "cannot create a veth pair in a namespace"
ip -n "$probe_ns" link set v0 up
ip netns exec "$probe_ns" nft add table bridge probe 2>/dev/null || skip "nftables has no bridge family here"
if netem_error=$(tc -n "$probe_ns" qdisc add dev v0 root netem delay 1ms 2>&1); then
  netem=1
  netem_note="netem available (tc qdisc add ... netem succeeded in a scratch namespace)"
else
  netem=0
  netem_note="netem NOT available in this kernel ($(echo "$netem_error" | head -n1))"
fi
ip netns del "$probe_ns"
created_ns=()
echo "netns-trial: $netem_note"
if [ -n "$kernel_delay_ms" ] && [ $netem -eq 0 ]; then
  bad "--kernel-delay-ms needs netem, which this kernel lacks; use --latency-ms (the agents' own latency injection)"
fi

# --- the network ---------------------------------------------------------------------------
host_ns() { echo "$prefix-h$1"; }
host_addr() { if [ "$1" -eq 0 ]; then echo 10.213.0.1; else echo "10.213.0.$((64 + $1))"; fi; }
peer_net=10.213.0.64/26

add_ns "$bridge_ns"
ip -n "$bridge_ns" link add br0 type bridge
# A plain switch: flood multicast (SPDP) to every port, no IGMP snooping state to wait for.
ip -n "$bridge_ns" link set br0 type bridge mcast_snooping 0
ip -n "$bridge_ns" link set br0 up
for i in $(seq 0 "$agent_hosts"); do
  ns=$(host_ns "$i")
  add_ns "$ns"
  ip -n "$bridge_ns" link add "p$i" type veth peer name swarm0 netns "$ns"
  ip -n "$bridge_ns" link set "p$i" master br0 up
  ip -n "$ns" addr add "$(host_addr "$i")/24" dev swarm0
  ip -n "$ns" link set swarm0 up
done
hosts_map=$out/hosts.map
: >"$hosts_map"
for r in $(seq 1 "$robots"); do echo "$r $(host_ns $(( (r - 1) % agent_hosts + 1 )))" >>"$hosts_map"; done

# Counters on the bridge (and the loss rule, added by apply_faults). Named counters so they
# can be read and reset per trial.
ip netns exec "$bridge_ns" nft -f - <<EOF
table bridge swarm_faults {
  counter udp_forwarded {}
  counter udp_dds_ports {}
  counter udp_peer {}
  counter udp_dropped {}
  chain forward {
    type filter hook forward priority 0; policy accept;
    meta l4proto udp counter name udp_forwarded
    udp dport 7400-7999 counter name udp_dds_ports
    ip saddr $peer_net ip daddr $peer_net meta l4proto udp counter name udp_peer
  }
}
EOF

# The root namespace's watch: counters only (policy accept, no rule drops anything), on every
# packet leaving the root namespace by an interface other than lo, matching what a leak of ours
# would look like: an address of the test network, or DDS's UDP ports (domain 0-2), or its SPDP
# multicast group. The same DDS-port match counts thousands of packets on our bridge, so a zero
# here means something.
nft -f - <<EOF
table inet $watch_table {
  counter leak_test_net {}
  counter leak_dds_ports {}
  counter leak_spdp_group {}
  chain postrouting {
    type filter hook postrouting priority 0; policy accept;
    oifname != "lo" ip saddr 10.213.0.0/24 counter name leak_test_net
    oifname != "lo" ip daddr 10.213.0.0/24 counter name leak_test_net
    oifname != "lo" udp dport 7400-7999 counter name leak_dds_ports
    oifname != "lo" ip daddr 239.255.0.1 counter name leak_spdp_group
  }
}
EOF
watch_created=1

echo "netns-trial: built (all removed at exit):"
echo "  $bridge_ns: bridge br0 (multicast snooping off), ports p0..p$agent_hosts; nftables table bridge swarm_faults"
echo "  $world_ns: swarm0 $(host_addr 0)/24 (p0): swarm launcher, world, monitor"
for i in $(seq 1 "$agent_hosts"); do
  ns=$(host_ns "$i")
  echo "  $ns: swarm0 $(host_addr "$i")/24 (p$i): robots $(awk -v ns="$ns" '$2 == ns { printf "%s%s", sep, $1; sep = "," }' "$hosts_map")"
done
echo "  root namespace: nftables table inet $watch_table (counters only)"
echo "  DDS config: $here/cyclonedds-netns.xml (interface swarm0)"

# --- faults --------------------------------------------------------------------------------
apply_faults() {
  if [ "$loss_percent" -gt 0 ]; then
    local match="ip saddr $peer_net ip daddr $peer_net meta l4proto udp"
    [ "$loss_scope" = all ] && match="meta l4proto udp"
    ip netns exec "$bridge_ns" nft add rule bridge swarm_faults forward \
      $match numgen random mod 100 '<' "$loss_percent" counter name udp_dropped drop
    echo "netns-trial: fault: nft bridge forward: $match numgen random mod 100 < $loss_percent drop"
  fi
  local i ns
  for i in $(seq 1 "$agent_hosts"); do
    ns=$(host_ns "$i")
    if [ -n "$rate_kbit" ]; then
      # Burst: 10 ms at the rate, at least 4 full packets; the queue holds 100 ms beyond it.
      local burst=$(( rate_kbit * 1000 / 8 / 100 ))
      [ $burst -ge 6000 ] || burst=6000
      tc -n "$ns" qdisc add dev swarm0 root handle 1: htb default 2
      tc -n "$ns" class add dev swarm0 parent 1: classid 1:1 htb rate 10gbit quantum 60000
      tc -n "$ns" class add dev swarm0 parent 1: classid 1:2 htb rate 10gbit quantum 60000
      tc -n "$ns" qdisc add dev swarm0 parent 1:1 handle 10: tbf rate "${rate_kbit}kbit" burst "$burst" latency 100ms
      tc -n "$ns" filter add dev swarm0 parent 1: protocol ip prio 1 u32 match ip dst "$peer_net" flowid 1:1
      [ "$i" -gt 1 ] || echo "netns-trial: fault: tbf rate ${rate_kbit}kbit burst ${burst}b latency 100ms on every agent host's traffic to other agent hosts"
    fi
    if [ -n "$kernel_delay_ms" ]; then
      tc -n "$bridge_ns" qdisc add dev "p$i" root netem delay "${kernel_delay_ms}ms"
      [ "$i" -gt 1 ] || echo "netns-trial: fault: netem delay ${kernel_delay_ms}ms on every bridge port toward an agent host"
    fi
  done
}

counter_value() {  # packets|bytes namespace-or-root family table counter
  local what=$1 ns=$2; shift 2
  local cmd=(nft list counter "$@")
  [ "$ns" = root ] || cmd=(ip netns exec "$ns" "${cmd[@]}")
  "${cmd[@]}" | awk -v what="$what" '/packets/ { for (i = 1; i <= NF; i++) if ($i == what) print $(i + 1) }'
}
counter_packets() { counter_value packets "$@"; }
reset_counters() {
  ip netns exec "$bridge_ns" nft reset counters table bridge swarm_faults >/dev/null
  nft reset counters table inet "$watch_table" >/dev/null
}
eth_tx() { awk -F'[: ]+' '$2 != "lo" && NF > 10 && $2 !~ /Inter|face/ { sum += $12 } END { print sum + 0 }' /proc/net/dev; }

# The trial's processes and their namespaces, checked once while all of them run: every
# child of the launcher must be in one of our namespaces, world, monitor (and centralized) in
# h0, each agent in the host its robot was assigned. Returns 0 ok, 1 misplaced (printed), 2 not
# all there yet (an agent's wrapper has not exec'd it, or the world is not spawned yet).
[ "$mode" = centralized ] && expected_children=3 || expected_children=$((robots + 2))
check_placement() {  # launcher pid
  local launcher=$1 bad=0 count=0 pid name ns want id
  local children
  children=$(ps -o pid= --ppid "$launcher" || true)
  local found=""
  for pid in $children; do
    name=$(cat "/proc/$pid/comm" 2>/dev/null) || continue
    ns=$(ip netns identify "$pid" 2>/dev/null || true)
    id=""
    case "$name" in
      world|monitor|centralized) want=$world_ns ;;
      agent)
        id=$(tr '\0' '\n' <"/proc/$pid/cmdline" | awk 'prev == "--id" { print; exit } { prev = $0 }')
        want=$(awk -v id="$id" '$1 == id { print $2 }' "$hosts_map") ;;
      *) return 2 ;;
    esac
    count=$((count + 1))
    if [ -z "$ns" ] || [[ "$ns" != "$prefix-"* ]]; then
      echo "netns-trial: FAIL: $name (pid $pid) is not in a test namespace (in: ${ns:-root or unnamed})"; bad=1
    elif [ "$ns" != "$want" ]; then
      echo "netns-trial: FAIL: $name${id:+ $id} (pid $pid) is in $ns, expected $want"; bad=1
    else
      found+="$name${id:+ $id}@${ns#"$prefix-"} "
    fi
  done
  [ $bad -eq 0 ] || return 1
  [ $count -ge "$expected_children" ] || return 2
  placement=$found
}

# Mean RMSE over the robots that are not anchors, from summary.json (jq-free: the launcher
# writes one `"<id>": {` object per robot, holding "rmse_m" and "anchor").
mean_rmse() {  # summary.json mode
  awk -v mode="\"$2\":" '
    $1 == mode { in_mode = 1; next }
    in_mode && $1 ~ /^"[0-9]+":$/ { robot = $1; gsub(/[^0-9]/, "", robot) }
    in_mode && $1 == "\"anchor\":" && $2 ~ /^true/ { anchor[robot] = 1 }
    in_mode && $1 == "\"rmse_m\":" { v = $2; sub(/,$/, "", v); rmse[robot] = v }
    END {
      for (r in rmse) if (!(r in anchor)) { sum += rmse[r]; n++ }
      if (n == 0) { print "nan"; exit 1 }
      printf "%.5f\n", sum / n
    }' "$1"
}

run_trial() {  # name, extra swarm flags...
  local name=$1; shift
  local dir=$out/$name
  rm -rf "${dir:?}"
  # The launcher bounds each mode itself; this bounds the whole command (TERM, then KILL).
  local limit_s
  limit_s=$(awk -v d="$duration_s" 'BEGIN { printf "%d", 150 + d }')
  reset_counters
  local tx_before
  tx_before=$(eth_tx)
  local start=$SECONDS
  ip netns exec "$world_ns" timeout -k 15 "$limit_s" "$bin/swarm" run --scenario "$scenario" \
    --mode "$mode" --robots "$robots" --duration "$duration_s" --seed "$seed" --out "$dir" \
    --dds-config "$here/cyclonedds-netns.xml" --no-record --quiet \
    --agent-wrapper "$here/agent-netns-exec.sh $hosts_map" ${extra_flags[@]+"${extra_flags[@]}"} "$@" >"$out/$name.txt" 2>&1 &
  trial_pid=$!
  placement=""
  local placed=0 launcher="" status=0 check
  while kill -0 "$trial_pid" 2>/dev/null; do
    sleep 0.5
    if [ $placed -eq 0 ]; then
      [ -n "$launcher" ] || launcher=$(ps -o pid= --ppid "$trial_pid" | head -n1 | tr -d " " || true)
      if [ -n "$launcher" ]; then
        check=0
        check_placement "$launcher" || check=$?
        [ $check -eq 2 ] || placed=$(( check == 0 ? 1 : 2 ))
      fi
    fi
  done
  wait "$trial_pid" || status=$?
  trial_pid=""
  local wall=$(( SECONDS - start ))
  if [ $status -ne 0 ]; then
    echo "netns-trial: the $name trial failed (exit $status after $wall s); its output and the logs' tails:"
    cat "$out/$name.txt"
    tail -n 3 "$dir"/*/logs/*.log 2>/dev/null || true
    exit 1
  fi
  [ $placed -ne 0 ] || { echo "netns-trial: FAIL: could not see the trial's processes while they ran"; exit 1; }
  [ $placed -eq 1 ] || exit 1
  local leaks_net leaks_dds leaks_spdp
  leaks_net=$(counter_packets root inet "$watch_table" leak_test_net)
  leaks_dds=$(counter_packets root inet "$watch_table" leak_dds_ports)
  leaks_spdp=$(counter_packets root inet "$watch_table" leak_spdp_group)
  local fwd dds peer dropped
  fwd=$(counter_packets "$bridge_ns" bridge swarm_faults udp_forwarded)
  dds=$(counter_packets "$bridge_ns" bridge swarm_faults udp_dds_ports)
  peer=$(counter_packets "$bridge_ns" bridge swarm_faults udp_peer)
  dropped=$(counter_packets "$bridge_ns" bridge swarm_faults udp_dropped)
  local peer_kb
  peer_kb=$(( $(counter_value bytes "$bridge_ns" bridge swarm_faults udp_peer) / 1000 ))
  local shaped=""
  if [ "$name" = faulty ] && [ -n "$rate_kbit" ]; then
    local i sent=0 tbf_dropped=0 stats
    for i in $(seq 1 "$agent_hosts"); do
      stats=$(tc -n "$(host_ns "$i")" -s qdisc show dev swarm0 | awk '/^qdisc tbf/ { getline; print $4, $7 }' | tr -d ',)')
      sent=$(( sent + ${stats% *} )); tbf_dropped=$(( tbf_dropped + ${stats#* } ))
    done
    shaped="; tbf: $sent packets sent, $tbf_dropped dropped (queue over 100 ms)"
  fi
  local rmse
  rmse=$(mean_rmse "$dir/summary.json" "$mode")
  echo "netns-trial: $name: $wall s wall; mean RMSE over non-anchor robots $rmse m"
  echo "netns-trial: $name: processes: $placement"
  echo "netns-trial: $name: bridge: $fwd UDP packets forwarded ($dds to DDS ports), $peer agent-host to agent-host ($peer_kb kB: $(awk -v b="$peer_kb" -v d="$duration_s" -v h="$agent_hosts" 'BEGIN { printf "%.0f", b * 8 / d / h }') kbit per simulated second per agent host), $dropped dropped by nftables$(
    [ "$loss_percent" -eq 0 ] || [ "$dropped" -eq 0 ] || awk -v d="$dropped" -v f="$fwd" -v p="$peer" -v s="$loss_scope" \
      'BEGIN { printf " (%.1f %% of the %s)", 100 * d / (s == "all" ? f : p + 0), s == "all" ? "forwarded" : "peer packets" }')$shaped"
  echo "netns-trial: $name: root namespace, non-lo egress: $leaks_net packets of the test network, $leaks_dds to DDS ports, $leaks_spdp to the SPDP group; the non-lo interfaces sent $(( $(eth_tx) - tx_before )) packets meanwhile (anyone's: the machine is shared)"
  if [ "$leaks_net" -ne 0 ] || [ "$leaks_dds" -ne 0 ] || [ "$leaks_spdp" -ne 0 ]; then
    echo "netns-trial: FAIL: DDS-like traffic left the root namespace during the trial (see the counters above)"
    exit 1
  fi
  [ "$dds" -gt 0 ] || { echo "netns-trial: FAIL: the bridge saw no DDS traffic: the processes did not talk over the test network"; exit 1; }
  eval "rmse_$name=$rmse; wall_$name=$wall"
}

if [ $baseline -eq 1 ]; then
  echo "netns-trial: baseline trial: no faults"
  run_trial baseline
fi
apply_faults
faulty_flags=()
[ -z "$latency_ms" ] || { faulty_flags+=(--latency-ms "$latency_ms"); echo "netns-trial: fault: agents' own latency --latency-ms $latency_ms"; }
[ -z "$jitter_ms" ] || faulty_flags+=(--jitter-ms "$jitter_ms")
echo "netns-trial: faulty trial"
run_trial faulty "${faulty_flags[@]}"
if [ $baseline -eq 1 ]; then
  ratio=$(awk -v a="$rmse_faulty" -v b="$rmse_baseline" 'BEGIN { printf "%.3f", a / b }')
  echo "netns-trial: RMSE faulty / baseline: $rmse_faulty / $rmse_baseline m = $ratio (wall $wall_faulty s vs $wall_baseline s)"
  if [ -n "$max_ratio" ] && awk -v r="$ratio" -v m="$max_ratio" 'BEGIN { exit !(r > m) }'; then
    echo "netns-trial: FAIL: ratio $ratio above $max_ratio"
    exit 1
  fi
fi
echo "netns-trial: results in $out"
