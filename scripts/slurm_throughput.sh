#!/usr/bin/env bash
# Folder mode as a Slurm job array (samples/slurm/submit.sh) on this machine's one-node Slurm
# (scripts/slurm_local.sh): images/s from submission to the merge job's end, for 320 tiny and
# 512 large with 1 task of 1 CPU, 1 task of 2 CPUs and 2 tasks of 1 CPU, on 216 images (the 54
# shared ones of scripts/folder_throughput.sh, four times; drawn PNG + line map + JSON line each);
# then what the scheduler and a task cost beyond the images. Each run waits until the machine is
# idle (others' work would skew it). Prints Markdown for doc/performance.md.
#   scripts/slurm_throughput.sh [ROUNDS [MODEL...]]   (as root, after scripts/setup.sh; default 3 rounds,
#                                                      median; the two models above)
set -euo pipefail
if [ "${1:-}" != --in-slurm ]; then
  repo=$(cd "$(dirname "$0")/.." && pwd)
  rounds=${1:-3}
  data=${MLSD_TEST_DATA_PATH:-$repo/../shared/testdata}
  tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
  for k in 1 2 3 4; do
    mkdir -p "$tmp/in/copy$k"
    cp "$data"/images/* "$data"/wireframe49/images/* "$tmp/in/copy$k/"
  done
  shift $(($# > 0 ? 1 : 0))
  "$repo/scripts/slurm_local.sh" "$0" --in-slurm "$repo" "$tmp" "$rounds" "$@" | grep -v '^submit.sh: '
  exit "${PIPESTATUS[0]}"
fi
repo=$2 tmp=$3 rounds=$4
shift 4
list=("$@")
[ ${#list[@]} -gt 0 ] || list=(mlsd_320x320_tiny.onnx mlsd_512x512_large.onnx)
cli=$(realpath "${BUILD_DIR:-$repo/build}/apps/mlsd_detect")
models=$(realpath "${MLSD_MODELS_DIR:-$repo/models}")
export MLSD_DETECT=$cli
n=$(find "$tmp/in" -type f | wc -l)

finished() {  # job ids...: until each has ended; fails unless all COMPLETED (bounded: 20 min)
  local s
  for _ in $(seq 1 12000); do
    s=$(for j in "$@"; do scontrol show job -o "$j"; done | grep -o 'JobState=[A-Z_]*' | sort -u)
    grep -q 'PENDING\|RUNNING\|COMPLETING\|CONFIGURING\|REQUEUE' <<<"$s" || break
    sleep 0.1
  done
  [ "$s" = JobState=COMPLETED ] || { echo "slurm_throughput: jobs $* ended $s" >&2; exit 1; }
}
quiet() {  # until the machine has been idle for 2 s (under 15 % of one core; at most 10 min)
  local u n s i w x y z b0 t0 b1 t1
  for _ in $(seq 1 300); do
    read -r _ u n s i w x y z _ </proc/stat; b0=$((u + n + s + x + y + z)) t0=$((b0 + i + w))
    sleep 2
    read -r _ u n s i w x y z _ </proc/stat; b1=$((u + n + s + x + y + z)) t1=$((b1 + i + w))
    [ $(((b1 - b0) * 100 * $(nproc))) -lt $((15 * (t1 - t0))) ] && return 0
  done
  echo "slurm_throughput: the machine stayed busy; the next figure is low" >&2
}
run() {  # model tasks cpus [keep] -> seconds from submission to the merge job's end
  [ "${4:-}" = keep ] || rm -rf "$tmp/out"
  quiet
  local t0 a m
  t0=$(date +%s.%N)
  read -r _ _ a _ m < <("$repo/samples/slurm/submit.sh" --tasks "$2" --cpus "$3" "$models/$1" "$tmp/in" "$tmp/out" \
                          --line-map | tail -n 1)
  [[ $m =~ ^[0-9]+$ ]] || { echo "slurm_throughput: submit.sh failed" >&2; exit 1; }
  finished "$m"
  awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f\n", b - a }'
}
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
rate() { awk -v n="$n" -v s="$1" 'BEGIN { printf "%.2f", n / s }'; }

echo "$n images, $(nproc) cores ($(lscpu | sed -n 's/^Model name: *//p')), one-node Slurm $(sinfo -V | cut -d' ' -f2);"
echo "from sbatch to the merge job's end, median of $rounds runs"
echo
echo "| model | 1 task x 1 CPU | 1 task x 2 CPUs | 2 tasks x 1 CPU | per core (2 tasks) |"
echo "|---|---|---|---|---|"
declare -A again
for m in "${list[@]}"; do
  a=() b=() c=() r=()
  for _ in $(seq "$rounds"); do  # alternated, so that drift on a shared machine hits all alike
    a+=("$(run "$m" 1 1)"); b+=("$(run "$m" 1 2)"); c+=("$(run "$m" 2 1)")
    r+=("$(run "$m" 2 1 keep)")  # the same again: every image done, each task only starts and checks
  done
  sa=$(printf '%s\n' "${a[@]}" | median) sb=$(printf '%s\n' "${b[@]}" | median) sc=$(printf '%s\n' "${c[@]}" | median)
  again[$m]=$(printf '%s\n' "${r[@]}" | median)
  echo "| ${m%.onnx} | $(rate "$sa") images/s | $(rate "$sb") images/s | $(rate "$sc") images/s |" \
       "$(awk -v n="$n" -v s="$sc" 'BEGIN { printf "%.2f", n / s / 2 }') images/s |"
done

# The scheduler alone: 20 tasks that run `true`, two at a time.
t=()
for _ in $(seq "$rounds"); do
  quiet
  t0=$(date +%s.%N)
  j=$(sbatch --parsable --array=0-19 --cpus-per-task=1 --output=/dev/null --wrap true)
  finished "${j%%;*}"
  t+=("$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f\n", b - a }')")
done
st=$(printf '%s\n' "${t[@]}" | median)
echo
echo "- an array of 20 empty tasks (\`true\`), 2 at a time: $st s, $(awk -v s="$st" 'BEGIN { printf "%.2f", s / 10 }') s per task and slot"
for m in "${list[@]}"; do
  echo "- 2 tasks x 1 CPU + merge with every image already done (${m%.onnx}: model loading, listing $n files, reading its part): ${again[$m]} s"
done
