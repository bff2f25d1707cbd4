#!/bin/sh
# Lists the C++ functions longer than a limit, longest first: "<lines> <file>:<line> <name>".
# A function's length is the count of lines between the line where its definition starts and
# its closing brace (a signature over several lines counts too), as universal-ctags
# (Debian: universal-ctags) finds them, in-class member functions included; lambdas count
# towards the function that holds them.
# Usage: tools/long-functions.sh [--max N] [DIR...]   (default: 80 lines; world monitor launcher)
# Exit: 0 none longer, 1 some listed, 2 usage or ctags missing.
set -eu
max=80
if [ "${1:-}" = "--max" ]; then
  [ $# -ge 2 ] || { echo "usage: $0 [--max N] [DIR...]" >&2; exit 2; }
  max=$2
  shift 2
fi
[ $# -gt 0 ] || set -- world monitor launcher
command -v ctags >/dev/null || { echo "$0: ctags not found (apt-get install universal-ctags)" >&2; exit 2; }
ctags --version 2>/dev/null | grep -q "Universal Ctags" ||
  { echo "$0: ctags is not universal-ctags (apt-get install universal-ctags)" >&2; exit 2; }
listed=$(ctags -R --languages=C++ --kinds-C++=f --fields=+ne --extras=-F -o - "$@" |
  awk -F'\t' -v max="$max" '{
    line = ""; end = ""
    for (i = 4; i <= NF; i++) {
      if ($i ~ /^line:/) line = substr($i, 6)
      if ($i ~ /^end:/) end = substr($i, 5)
    }
    if (line != "" && end != "" && end - line - 1 > max) printf "%4d %s:%s %s\n", end - line - 1, $2, line, $1
  }' | sort -rn)
[ -z "$listed" ] && exit 0
printf '%s\n' "$listed"
exit 1
