#!/usr/bin/env bash
# Submits a folder run to Slurm: an array of TASKS tasks (mlsd_array.sbatch, one shard each) and
# the merge job (mlsd_merge.sbatch) that runs once all of them have succeeded.
#
#   samples/slurm/submit.sh [--tasks N] [--cpus C] [--wait] MODEL INPUT OUTPUT [mlsd_detect flags...]
#
# --tasks: array size (default 4), --cpus: CPUs per task (default 2; each task runs one detector
# per CPU), --wait: return when the merge job has ended, with its exit status. INPUT and OUTPUT must be on a file system every node sees. Partition, account, time
# limit and the like come from sbatch's own environment variables (SBATCH_PARTITION,
# SBATCH_ACCOUNT, SBATCH_TIMELIMIT, ...). The tool is MLSD_DETECT, else build/apps/mlsd_detect
# of this checkout, else mlsd_detect on PATH. Logs: OUTPUT/slurm/task-<i>.log (a requeued or
# resubmitted task appends to its log) and OUTPUT/slurm/merge.log. Submitting the same run again
# redoes only what is missing; prints "submitted: array JOB merge JOB" last.
set -euo pipefail
me=submit.sh
die() { echo "$me: $*" >&2; exit "${2:-2}"; }
here=$(cd "$(dirname "$0")" && pwd)
tasks=4 cpus=2 wait=0
while [ $# -gt 0 ]; do
  case $1 in
    --tasks) [ $# -ge 2 ] || die "--tasks needs a value"; tasks=$2; shift 2 ;;
    --cpus) [ $# -ge 2 ] || die "--cpus needs a value"; cpus=$2; shift 2 ;;
    --wait) wait=1; shift ;;
    -h|--help) sed -n '2,13s/^# \{0,1\}//p' "$0"; exit 0 ;;
    *) break ;;
  esac
done
[[ $tasks =~ ^[1-9][0-9]*$ ]] || die "bad --tasks '$tasks' (a positive integer)"
[[ $cpus =~ ^[1-9][0-9]*$ ]] || die "bad --cpus '$cpus' (a positive integer)"
[ $# -ge 3 ] || die "usage: submit.sh [--tasks N] [--cpus C] [--wait] MODEL INPUT OUTPUT [mlsd_detect flags...]"
[ -f "$1" ] || die "model '$1' does not exist"
[ -d "$2" ] || die "input folder '$2' does not exist"
model=$(realpath "$1") input=$(realpath "$2") output=$(realpath -m "$3")
shift 3
command -v sbatch >/dev/null || die "sbatch not found (is this a Slurm login node?)"

tool=${MLSD_DETECT:-}
if [ -z "$tool" ] && [ -x "$here/../../build/apps/mlsd_detect" ]; then
  tool=$(realpath "$here/../../build/apps/mlsd_detect")
fi
if [ -z "$tool" ]; then tool=$(command -v mlsd_detect) || die "no mlsd_detect: build it or set MLSD_DETECT"; fi
[ -x "$tool" ] || die "cannot run '$tool'"

mkdir -p "$output/slurm"
array=$(sbatch --parsable --array=0-$((tasks - 1)) --cpus-per-task="$cpus" --output="$output/slurm/task-%a.log" \
               --export=ALL,MLSD_DETECT="$tool" "$here/mlsd_array.sbatch" "$model" "$input" "$output" "$@")
array=${array%%;*}
merge=$(sbatch --parsable --dependency=afterok:"$array" --kill-on-invalid-dep=yes --output="$output/slurm/merge.log" \
               --open-mode=append "$here/mlsd_merge.sbatch" "$input" "$output" "$tasks")
merge=${merge%%;*}
echo "$me: $tasks tasks x $cpus CPUs over $input; follow: squeue -j $array,$merge; result: $output/lines.jsonl"
echo "submitted: array $array merge $merge"
if [ "$wait" = 1 ]; then
  # Polled every second: sbatch --wait polls with growing pauses, tens of seconds late.
  unknown=0
  while :; do
    state=$(scontrol show job -o "$merge" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 || true)
    case $state in PENDING|RUNNING|COMPLETING|CONFIGURING|REQUEUE*|SUSPENDED) unknown=0 ;; "") unknown=$((unknown + 1)) ;; *) break ;; esac
    [ "$unknown" -lt 60 ] || { state="unknown to scontrol for a minute"; break; }
    sleep 1
  done
  grep "^mlsd_merge: [0-9]* images" "$output/slurm/merge.log" 2>/dev/null | tail -n 1 || true
  [ "$state" = COMPLETED ] || die "the merge job $merge ended $state (logs: $output/slurm/)" 1
fi
