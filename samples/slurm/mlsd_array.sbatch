#!/bin/bash
# One task of a Slurm job array over a folder tree: shard i/n through mlsd_detect's folder mode,
# i and n from the array (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_COUNT),
# its own JSON-lines file OUTPUT/parts/part-i-of-n.jsonl, the images' files under OUTPUT/images.
#
#   sbatch --array=0-15 --cpus-per-task=2 samples/slurm/mlsd_array.sbatch MODEL INPUT OUTPUT [mlsd_detect flags...]
#
# samples/slurm/submit.sh submits this and the merge job (mlsd_merge.sbatch) together.
# Requeue-safe: a requeued or resubmitted task resumes through folder mode's own resume (it skips
# the images already in its JSON-lines file, cuts off a partial last line, writes every file under
# a temporary name and renames it), so no image gets two lines. A lock on the JSON-lines file
# keeps two instances of one task (a requeue while the old node still runs it) from writing at once.
# Environment: MLSD_DETECT (the tool; default mlsd_detect on PATH), MLSD_JOBS (detectors; default
# one per CPU of the task, each with SLURM_CPUS_PER_TASK / MLSD_JOBS cv::dnn threads),
# MLSD_SHARDS (n, for resubmitting some tasks alone: sbatch --array=3,7 with MLSD_SHARDS=16).
#SBATCH --job-name=mlsd
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=1G
set -euo pipefail
me=mlsd_array
die() { echo "$me: $*" >&2; exit 2; }
[ $# -ge 3 ] || die "usage: sbatch --array=0-N mlsd_array.sbatch MODEL INPUT OUTPUT [mlsd_detect flags...]"
model=$1 input=$2 output=$3
shift 3
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "not an array task (submit with sbatch --array=0-N)"
if [ -n "${MLSD_SHARDS:-}" ]; then
  [[ $MLSD_SHARDS =~ ^[1-9][0-9]*$ ]] || die "bad MLSD_SHARDS '$MLSD_SHARDS' (a positive integer)"
  n=$MLSD_SHARDS i=$SLURM_ARRAY_TASK_ID
else
  n=$SLURM_ARRAY_TASK_COUNT i=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN))
  [ $((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1)) -eq "$n" ] ||
    die "--array must be a contiguous range such as 0-$((n - 1)) (or set MLSD_SHARDS)"
fi
[ "$i" -ge 0 ] && [ "$i" -lt "$n" ] || die "task $i is not in 0..$((n - 1))"
tool=${MLSD_DETECT:-mlsd_detect}
command -v "$tool" >/dev/null || die "cannot run '$tool' (set MLSD_DETECT)"
cpus=${SLURM_CPUS_PER_TASK:-1}
jobs=${MLSD_JOBS:-$cpus}
[[ $jobs =~ ^[1-9][0-9]*$ ]] || die "bad MLSD_JOBS '$jobs' (a positive integer)"
threads=$((cpus / jobs > 0 ? cpus / jobs : 1))

parts=$output/parts
mkdir -p "$parts" "$output/images"
part=$parts/part-$i-of-$n.jsonl
exec 9>>"$part"
flock -w 300 9 || die "$part is locked by another instance of task $i for 5 minutes"
echo "$me: job ${SLURM_ARRAY_JOB_ID:-?}_${SLURM_ARRAY_TASK_ID} (restart ${SLURM_RESTART_COUNT:-0}) on $(hostname):" \
     "shard $i/$n, $jobs detectors x $threads threads, $(date -u +%FT%TZ)"

# mlsd_detect reports each file it cannot decode on stderr ("cannot read image 'PATH' (skipped)")
# and retries it on every run; the latest run's list is kept beside the part for the merge job.
err=$(mktemp)
trap 'rm -f "$err" "$parts/part-$i-of-$n.unreadable.mlsd-partial"' EXIT
trap 'exit 143' TERM
set +e
{ "$tool" --model "$model" --input "$input" --output "$output/images" --shard "$i/$n" --json-lines "$part" \
          --jobs "$jobs" --threads "$threads" "$@" 2>&1 >&3 | tee "$err" >&2; } 3>&1
rc=${PIPESTATUS[0]}
set -e
[ "$rc" -eq 0 ] || { echo "$me: mlsd_detect exited $rc" >&2; exit "$rc"; }
unreadable=$parts/part-$i-of-$n.unreadable
P="cannot read image '${input%/}/" S="' (skipped)" awk 'BEGIN { p = ENVIRON["P"]; s = ENVIRON["S"] }
  { k = index($0, p); e = length($0) - length(s) + 1
    if (k && substr($0, e) == s) print substr($0, k + length(p), e - k - length(p)) }' "$err" |
  LC_ALL=C sort >"$unreadable.mlsd-partial"
if cmp -s "$unreadable.mlsd-partial" "$unreadable"; then rm -f "$unreadable.mlsd-partial"; else mv "$unreadable.mlsd-partial" "$unreadable"; fi
