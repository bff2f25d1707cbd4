#!/usr/bin/env bash
# The launcher's --agent-wrapper for deploy/netns/run-netns-trial.sh: runs one agent inside the
# network namespace that HOSTS_MAP assigns to its robot id.
#   swarm run ... --agent-wrapper "/abs/deploy/netns/agent-netns-exec.sh /abs/hosts.map"
# The launcher appends the agent binary and its arguments (which hold "--id N"). HOSTS_MAP has
# one "ROBOT_ID NAMESPACE" line per robot. `ip netns exec` execs the agent (no fork), so the
# agent keeps this process's id and the launcher's process group, and stops with it.
set -euo pipefail
map=$1
shift
id=""
previous=""
for word in "$@"; do
  [ "$previous" = "--id" ] && id=$word
  previous=$word
done
[ -n "$id" ] || { echo "agent-netns-exec: no --id in the agent's arguments: $*" >&2; exit 1; }
ns=$(awk -v id="$id" '$1 == id { print $2 }' "$map")
[ -n "$ns" ] || { echo "agent-netns-exec: robot $id has no namespace in $map" >&2; exit 1; }
exec /usr/sbin/ip netns exec "$ns" "$@"
