#!/usr/bin/env bash
# The job array of samples/slurm/ on a real Slurm (scripts/slurm_local.sh: one node, this
# machine): 4 tasks over 216 images (the shared photos and development-set images, and copies
# resized to three other sizes) and an unreadable one; task 1 is requeued mid-run (scontrol
# requeue) and must resume; then the merge job must list every readable image once and report
# the unreadable one, every output must decode, no temporary file may remain, and a second
# submission must change nothing. Afterwards no daemon of that Slurm may remain.
#   slurm_array_check.sh MLSD_DETECT SAMPLE_CHECK MODELS_DIR DATA_DIR REPO
# Skips (77) where Slurm cannot start here; fails instead under OPENCV_TEST_REQUIRE_DATA=1.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
tasks=4

if [ "${1:-}" != --in-slurm ]; then
  cli=$1 check=$2 models=${MLSD_MODELS_DIR:-$3} data=${MLSD_TEST_DATA_PATH:-$4} repo=$5
  model=$models/mlsd_320x320_tiny.onnx
  require_data "$model" "$data/images" "$data/wireframe49/images"
  work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
  in=$work/in
  mkdir -p "$in/photos" "$in/wireframe" "$in/broken" "$work/jobtmp"
  cp "$data"/images/* "$in/photos/"
  cp "$data"/wireframe49/images/* "$in/wireframe/"
  # Transformed copies: every one of them resized to three other sizes (aspect not kept).
  for size in "320 240" "384 384" "448 252"; do
    set -- $size
    mkdir -p "$in/resized_${1}x$2"
    "$check" sequence "$in/resized_${1}x$2" "$1" "$2" "$in"/photos/* "$in"/wireframe/* || fail "making the copies"
  done
  echo "not an image" >"$in/broken/corrupt.jpg"
  echo "notes" >"$in/notes.txt"
  readable=$(find "$in" -name '*.jpg' -o -name '*.png' | grep -vc corrupt.jpg)
  [ "$readable" -ge 200 ] || fail "only $readable images made"

  daemons() {  # running (not zombie) Slurm and munge processes
    local d p s
    for d in slurmctld slurmd munged slurmstepd; do
      # One that ends between pgrep and ps has no state left: gone, not running.
      for p in $(pgrep -x "$d"); do s=$(ps -o stat= -p "$p"); [ -z "$s" ] || [[ $s == Z* ]] || echo "$p"; done
    done | sort
  }
  foreign=$(daemons)
  start=$(date +%s)
  set +e
  timeout -k 20 240 "$repo/scripts/slurm_local.sh" "$0" --in-slurm "$work" "$cli" "$check" "$model" "$repo" "$readable"
  rc=$?
  set -e
  [ -s "$work/slurm_dir" ] || {
    [ "$rc" -eq 77 ] || fail "slurm_local.sh exited $rc before running the check"
    case ${OPENCV_TEST_REQUIRE_DATA:-0} in
      0|OFF|off|false|"") echo "SKIP: Slurm cannot start here (see the slurm_local line above)"; exit 77 ;;
      *) fail "Slurm cannot start here and OPENCV_TEST_REQUIRE_DATA is set" ;;
    esac
  }
  [ "$rc" -ne 124 ] && [ "$rc" -ne 137 ] || fail "timed out after 240 s"
  [ "$rc" -eq 0 ] || fail "the check inside Slurm failed (exit $rc)"
  dir=$(cat "$work/slurm_dir")
  [ ! -e "$dir" ] || fail "slurm_local.sh left $dir"
  left=$(pgrep -af -- "$dir" || true)
  [ -z "$left" ] || fail "processes of the local Slurm remain: $left"
  # A slurmstepd that outlives slurmd is reparented and ends on its own a moment later: 10 s for it.
  for _ in $(seq 1 20); do [ "$(daemons)" = "$foreign" ] && break; sleep 0.5; done
  remain=$(comm -13 <(echo "$foreign") <(daemons))
  [ -z "$remain" ] || fail "Slurm daemons remain: $(echo "$remain" | xargs -r ps -o pid=,args= -p)"
  echo "PASS: $(cat "$work/summary"); Slurm started, used and stopped in $(($(date +%s) - start)) s, no daemon left"
  exit 0
fi

# Inside scripts/slurm_local.sh: SLURM_CONF points at the local Slurm.
work=$2 cli=$3 check=$4 model=$5 repo=$6 readable=$7
echo "$SLURM_LOCAL_DIR" >"$work/slurm_dir"
in=$work/in out=$work/out
export MLSD_DETECT=$cli TMPDIR=$work/jobtmp  # the jobs' own temporary files must go too

state() { scontrol show job -o "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort | uniq -c | tr -s ' ' | sed 's/^ //'; }
wait_for() {  # job, wanted states (regex), seconds
  local s=""
  for _ in $(seq 1 $(($3 * 10))); do
    s=$(state "$1")
    grep -Eqx "$2" <<<"$s" && return 0
    sleep 0.1
  done
  fail "job $1 is '$s' after $3 s, not $2"
}
submit() {
  "$repo/samples/slurm/submit.sh" --tasks $tasks --cpus 1 "$model" "$in" "$out" --line-map >"$work/submit.log" ||
    fail "submit.sh: $(cat "$work/submit.log")"
  read -r _ _ array _ merge < <(tail -n 1 "$work/submit.log")
  [[ $array =~ ^[0-9]+$ ]] && [[ $merge =~ ^[0-9]+$ ]] || fail "submit.sh printed $(tail -n 1 "$work/submit.log")"
}
final() {  # job: its one final state, or fail
  wait_for "$1" '1 (COMPLETED|FAILED|CANCELLED|TIMEOUT|OUT_OF_MEMORY|NODE_FAIL)' 150
  [ "$(state "$1")" = "1 COMPLETED" ] ||
    fail "job $1 ended $(state "$1") (array: $(state "$array")): $(tail -n 3 "$out/slurm/merge.log" 2>/dev/null)"
}

# First submission; task 1 requeued once it has written a few lines.
t0=$(date +%s.%N)
submit
part=$out/parts/part-1-of-$tasks.jsonl
share=$(( (readable + 1 - 2) / tasks + 1 ))  # shard 1 of the readable + 1 files: every 4th from the 2nd
for _ in $(seq 1 600); do
  [ -f "$part" ] && [ "$(wc -l <"$part")" -ge 3 ] && break
  sleep 0.1
done
[ "$(state "${array}_1")" = "1 RUNNING" ] || fail "task 1 is $(state "${array}_1"), not running, with $(wc -l <"$part" 2>/dev/null) lines"
scontrol requeue "${array}_1" || fail "scontrol requeue ${array}_1"
# A requeued job waits about two minutes before it may start again (its EligibleTime); a
# one-node test needs no such pause.
wait_for "${array}_1" '1 PENDING' 30
scontrol update JobId="${array}_1" StartTime=now || fail "scontrol update StartTime=now"
final "$merge"
t1=$(date +%s.%N)

# Every task done, task 1 twice, resuming where the first run stopped.
[ "$(state "$array")" = "$tasks COMPLETED" ] || fail "array tasks: $(state "$array")"
grep -q 'Restarts=1 ' < <(scontrol show job -o "${array}_1") || fail "task 1 was not restarted: $(scontrol show job -o "${array}_1")"
log1=$out/slurm/task-1.log
[ "$(grep -c '^mlsd_array: job .* (restart 1)' "$log1")" -eq 1 ] || fail "task 1 did not run again: $(cat "$log1")"
resumed=$(grep -o '[0-9]* already done' "$log1" | tail -n 1 | cut -d' ' -f1)
[ "$resumed" -gt 0 ] && [ "$resumed" -lt "$share" ] ||
  fail "the requeued task resumed with $resumed of $share images done (expected some, not all): $(cat "$log1")"

# The merged file: every readable image once, in the documented form; the unreadable one reported.
merged=$out/lines.jsonl
[ -f "$merged" ] || fail "no $merged"
(cd "$in" && find . -name '*.jpg' -o -name '*.png') | sed 's|^\./||' | grep -v corrupt.jpg | LC_ALL=C sort >"$work/expected"
grep -o '^{"image": "[^"]*"' "$merged" | cut -d'"' -f4 | LC_ALL=C sort >"$work/got"
[ "$(wc -l <"$merged")" -eq "$readable" ] || fail "$(wc -l <"$merged") lines in $merged for $readable images"
[ "$(uniq -d "$work/got" | wc -l)" -eq 0 ] || fail "images with two lines: $(uniq -d "$work/got" | head -n 3)"
cmp -s "$work/expected" "$work/got" || fail "merged images differ from the folder's: $(diff "$work/expected" "$work/got" | head -n 5)"
[ "$(grep -c '^{"image": ".*", "width": [0-9]*, "height": [0-9]*, "lines": \[.*\], "scores": \[.*\]}$' "$merged")" -eq "$readable" ] ||
  fail "a line of $merged is not of the documented form"
[ "$(cat "$out/parts"/part-*-of-$tasks.jsonl | wc -l)" -eq "$readable" ] || fail "the parts hold more lines than images"
[ "$(cat "$out/unreadable.txt")" = broken/corrupt.jpg ] || fail "unreadable.txt: $(cat "$out/unreadable.txt")"
grep -q "^mlsd_merge: .*: $readable lines in .*, one each; 1 unreadable" "$out/slurm/merge.log" || fail "merge log: $(cat "$out/slurm/merge.log")"
grep -q "cannot read image '.*broken/corrupt.jpg'" "$out"/slurm/task-*.log || fail "no task reported corrupt.jpg"

# Every output decodes: a drawn image and a line map per readable image.
n=$(find "$out/images" -type f | wc -l)
[ "$n" -eq $((2 * readable)) ] || fail "$n output files for $readable images (drawn + line map each)"
find "$out/images" -type f -print0 | xargs -0 "$check" decode >/dev/null || fail "an output does not decode"
leftover=$(find "$out" -name '*.mlsd-partial'; find "$TMPDIR" -mindepth 1)
[ -z "$leftover" ] || fail "temporary files remain: $leftover"

# A second submission redoes nothing: no output rewritten, the unreadable file retried only.
snapshot() { find "$out" -path "$out/slurm" -prune -o -type f -printf '%P %s %T@\n' | LC_ALL=C sort; }
snapshot >"$work/before"
submit
final "$merge"
snapshot >"$work/after"
cmp -s "$work/before" "$work/after" || fail "the second submission changed files: $(diff "$work/before" "$work/after" | head -n 5)"
todo=$(for i in $(seq 0 $((tasks - 1))); do grep -o '[0-9]* to do' "$out/slurm/task-$i.log" | tail -n 1; done |
       awk '{ s += $1 } END { print s + 0 }')
[ "$todo" -eq 1 ] || fail "the second submission had $todo images to do, not just the unreadable one"
t2=$(date +%s.%N)
awk -v a="$t0" -v b="$t1" -v c="$t2" -v r="$readable" -v t="$tasks" -v d="$resumed" -v s="$share" 'BEGIN {
  printf "%d images + 1 unreadable in %d tasks (task 1 requeued, resumed with %d of %d done), merged: %.0f s;", r, t, d, s, b - a
  printf " resubmitted, nothing to do: %.0f s\n", c - b }' >"$work/summary"
