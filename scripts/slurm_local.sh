#!/usr/bin/env bash
# A real one-node Slurm on this machine, for the job-array test and for trying samples/slurm/
# before a cluster: installs what is missing (Debian 12: slurmctld, slurmd, slurm-client, munge),
# writes a one-node configuration from what `slurmd -C` reports (cores, memory), starts munged,
# slurmctld and slurmd, waits until the node is idle, runs CMD with SLURM_CONF pointing at it,
# then cancels what is left and stops all three (trap: also on failure or Ctrl-C).
#
#   scripts/slurm_local.sh [CMD [ARGS...]]     (as root; without CMD: prints sinfo and stops)
#
# Exit: CMD's status; 77 with a one-line reason when Slurm cannot be started here (not root, the
# packages cannot be installed, a daemon does not come up); 1 when something outlived the stop.
#
# Nothing outside one temporary folder is written: the configuration, a munge key of its own,
# munged's socket, the state and spool folders and the logs live there (removed at the end), the
# ports are free ones in 26817-26999, and every process started is found again by the SLURM_CONF in
# its environment. A Slurm or munged already running on the machine is left alone: it keeps its
# ports, socket and key, and this one does not talk to it. CMD sees SLURM_CONF (sbatch, squeue,
# scontrol, scancel then use this Slurm), SLURM_LOCAL_DIR (the temporary folder) and
# SLURM_LOCAL_PARTITION. SLURM_LOCAL_KEEP=1 keeps the folder (logs) for a look afterwards.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
me=slurm_local
cannot() { echo "$me: cannot start Slurm here: $*" >&2; exit 77; }
log() { echo "$me: $*" >&2; }

[ "$(id -u)" -eq 0 ] || cannot "needs root (slurmd runs jobs as their users; run it with sudo)"
. "$repo/scripts/lib/packages.sh"
install_missing_packages "$me" slurmctld slurmd slurm-client munge ||
  cannot "installing slurmctld slurmd slurm-client munge failed"
for t in munged munge unmunge slurmctld slurmd sbatch sinfo squeue scontrol scancel; do
  command -v "$t" >/dev/null || [ -x "/usr/sbin/$t" ] || cannot "$t is not installed"
done
PATH=$PATH:/usr/sbin

dir=$(mktemp -d "${TMPDIR:-/tmp}/mlsd-slurm.XXXXXX")
chmod 711 "$dir"  # munged wants its socket folder searchable by the users it serves
conf=$dir/slurm.conf
pids=()       # munged, slurmctld, slurmd (foreground children)
watchdog="" cmd=""

# Every process of this Slurm: its daemons, slurmstepd and the jobs' processes all carry
# SLURM_CONF=$conf in their environment (the daemons get it from here, jobs from sbatch's default
# --export=ALL); a foreign Slurm's processes do not.
ours() {
  local e p
  for e in /proc/[0-9]*/environ; do
    p=${e#/proc/}; p=${p%/environ}
    [ "$p" != $$ ] && [ "$p" != "$BASHPID" ] || continue
    grep -qzxF "SLURM_CONF=$conf" "$e" 2>/dev/null && echo "$p"
  done
  return 0
}

stop() {
  local rc=$? p left
  trap - EXIT INT TERM
  set +e
  [ -n "$watchdog" ] && kill -- -"$watchdog" 2>/dev/null  # its process group: bash and its sleep
  if [ -n "$cmd" ]; then  # interrupted: CMD first, 10 s for it to end
    kill "$cmd" 2>/dev/null
    for _ in $(seq 1 20); do kill -0 "$cmd" 2>/dev/null || break; sleep 0.5; done
  fi
  if [ -S "$dir/munge.socket" ] && [ ${#pids[@]} -ge 2 ]; then
    # Jobs first, whoever submitted them, while slurmd can still kill their steps (bounded: 20 s).
    left=$(SLURM_CONF=$conf timeout 5 squeue -h -o %A 2>/dev/null)
    [ -n "$left" ] && SLURM_CONF=$conf timeout 10 scancel --quiet --full $left >/dev/null 2>&1
    for _ in $(seq 1 40); do
      [ -z "$(SLURM_CONF=$conf timeout 5 squeue -h -t R,CG -o %i 2>/dev/null)" ] && break
      sleep 0.5
    done
  fi
  # Then the daemons, slurmd first, munged last: SIGTERM, 10 s, SIGKILL.
  for ((k = ${#pids[@]} - 1; k >= 0; k--)); do kill "${pids[k]}" 2>/dev/null; done
  for _ in $(seq 1 20); do
    left=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && left=1; done
    [ "$left" -eq 0 ] && break
    sleep 0.5
  done
  left=$(ours)
  if [ -n "$left" ]; then
    log "killing what outlived the stop: $(echo "$left" | tr '\n' ' ')"
    kill -9 $left 2>/dev/null
    sleep 1
    left=$(ours)
    if [ -n "$left" ]; then
      log "processes still running after SIGKILL: $left"
      [ "$rc" -eq 0 ] && rc=1
    fi
  fi
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  case $rc in
    0|130|143) ;;
    *) for f in munged slurmctld slurmd; do  # what the daemons said last, for a failed start or CMD
         [ -s "$dir/$f.log" ] || cp "$dir/$f.out" "$dir/$f.log" 2>/dev/null || continue
         log "last lines of $dir/$f.log:"; tail -n 8 "$dir/$f.log" >&2
       done ;;
  esac
  if [ "${SLURM_LOCAL_KEEP:-0}" = 1 ]; then log "kept $dir"; else rm -rf "$dir"; fi
  exit "$rc"
}
trap stop EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# Two free TCP ports (nothing listening on them, IPv4 or IPv6).
listening=$(awk 'NR > 1 && $4 == "0A" { n = split($2, a, ":"); print a[n] }' /proc/net/tcp /proc/net/tcp6 2>/dev/null |
            while read -r h; do echo $((16#$h)); done)
ports=()
for p in $(seq 26817 26999); do
  grep -qx "$p" <<<"$listening" || ports+=("$p")
  [ ${#ports[@]} -eq 2 ] && break
done
[ ${#ports[@]} -eq 2 ] || cannot "no two free ports in 26817-26999"

export SLURM_CONF=$conf SLURM_LOCAL_DIR=$dir SLURM_LOCAL_PARTITION=local

# munged of its own: own key (random, 1024 bits), socket, pid, log and seed files.
dd if=/dev/urandom of="$dir/munge.key" bs=128 count=1 status=none
chmod 400 "$dir/munge.key"
munged --foreground --force --socket="$dir/munge.socket" --key-file="$dir/munge.key" \
       --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munged.seed" \
       >>"$dir/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 50); do [ -S "$dir/munge.socket" ] && break; sleep 0.2; done
munge -n -S "$dir/munge.socket" 2>/dev/null | unmunge -S "$dir/munge.socket" >/dev/null 2>&1 ||
  cannot "munged did not start ($(tail -n 1 "$dir/munged.log" 2>/dev/null))"

# The node as slurmd sees it (first line of slurmd -C: NodeName=... CPUs=... RealMemory=...).
node=$(slurmd -C 2>/dev/null | head -n 1)
grep -q '^NodeName=[^ ]* CPUs=[0-9]' <<<"$node" || cannot "slurmd -C printed '$node'"
name=${node%% *}; name=${name#NodeName=}
cpus=$(grep -o 'CPUs=[0-9]*' <<<"$node" | cut -d= -f2)
mem=$(grep -o 'RealMemory=[0-9]*' <<<"$node" | cut -d= -f2)
host=$(hostname -s)
mkdir -p "$dir/ctld" "$dir/spool"
cat >"$conf" <<EOF
# One node, no cgroups, no accounting (written by scripts/slurm_local.sh).
ClusterName=mlsdlocal
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge.socket
StateSaveLocation=$dir/ctld
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$dir/plugstack.conf
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=$((mem / cpus))
SchedulerType=sched/backfill
# A short scheduling interval: a one-node test should not wait the default minute for a retry.
SchedulerParameters=sched_interval=2,bf_interval=2
ReturnToService=2
KillWait=5
MinJobAge=600
InactiveLimit=0
SlurmdTimeout=60
NodeName=$name NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$cpus ${node#* CPUs=$cpus } State=UNKNOWN
PartitionName=local Nodes=$name Default=YES MaxTime=INFINITE State=UP
EOF
: >"$dir/plugstack.conf"
# Stops this Slurm should this script be killed outright (SIGKILL skips the trap).
parent=$$
env -u SLURM_CONF setsid bash -c 'while kill -0 '"$parent"' 2>/dev/null; do sleep 2; done
  for e in /proc/[0-9]*/environ; do p=${e#/proc/}; p=${p%/environ}
    grep -qzxF "SLURM_CONF='"$conf"'" "$e" 2>/dev/null && [ "$p" != $$ ] && kill -9 "$p"; done
  [ "${SLURM_LOCAL_KEEP:-0}" = 1 ] || rm -rf "'"$dir"'"' </dev/null >/dev/null 2>&1 &
watchdog=$!

slurmctld -D -i -f "$conf" >>"$dir/slurmctld.out" 2>&1 &
pids+=($!)
for _ in $(seq 1 60); do grep -q UP < <(timeout 5 scontrol ping 2>/dev/null) && break; sleep 0.5; done
grep -q UP < <(timeout 5 scontrol ping 2>/dev/null) || cannot "slurmctld did not answer in 30 s ($(tail -n 1 "$dir/slurmctld.out"))"
slurmd -D -f "$conf" -N "$name" >>"$dir/slurmd.out" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 1 120); do
  state=$(timeout 5 sinfo -h -N -n "$name" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || cannot "node $name is '${state:-unknown}', not idle, after 60 s ($(tail -n 1 "$dir/slurmd.out"))"
log "Slurm up: node $name ($cpus CPUs, $mem MB), partition local, controller port ${ports[0]}, in $dir"

if [ $# -eq 0 ]; then
  sinfo -N -l
  exit 0
fi
# In the background, so that a signal to this script is handled at once (bash runs traps only
# between commands, and a foreground CMD would hold it off); stdin passed on explicitly.
exec 3<&0
"$@" <&3 3<&- &
cmd=$!
set +e
wait "$cmd"
rc=$?
set -e
cmd=""
exit "$rc"
