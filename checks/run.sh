#!/usr/bin/env bash
# The one runner of the checks that are not GoogleTests (CTest runs each through it, with its
# label: checks/CMakeLists.txt). By hand:
#   checks/run.sh CHECK ARGS...    runs checks/CHECK.sh (CHECK: one of the names --list prints)
#   checks/run.sh --list
# Exit status: the check's (0 pass, 77 skipped for missing data or services, else fail).
set -u
here=$(cd "$(dirname "$0")" && pwd)
if [ "${1:-}" = --list ] || [ $# -eq 0 ]; then
  for f in "$here"/*.sh; do
    n=$(basename "$f" .sh)
    case $n in run|lib) ;; *) echo "$n: $(sed -n 2p "$f" | sed 's/^# //')" ;; esac
  done
  [ $# -eq 0 ] && exit 2 || exit 0
fi
check=$1; shift
case $check in run|lib|*/*) echo "run.sh: no check called '$check' (see --list)"; exit 2 ;; esac
[ -f "$here/$check.sh" ] || { echo "run.sh: no check called '$check' (see --list)"; exit 2; }
exec bash "$here/$check.sh" "$@"
