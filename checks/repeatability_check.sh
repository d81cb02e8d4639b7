#!/usr/bin/env bash
# mlsd_eval --repeatability on 3 development-set images, one homography each, for LSD and M-LSD tiny
# 320: the one line of the documented form, ratios in 0..1 and finite px; with --identity (H the
# identity, no shift) every detector must repeat itself exactly: Rep 1.000, Loc 0.00.
#   repeatability_check.sh MLSD_EVAL MODELS_DIR DATA_DIR
set -u
cli=$1; models=${MLSD_MODELS_DIR:-$2}; data=${MLSD_TEST_DATA_PATH:-$3}
. "$(dirname "$0")/lib.sh"; require_data "$models/mlsd_320x320_tiny.onnx" "$data/wireframe49/images"
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
images=(--images "$data/wireframe49/images" --limit 3 --pairs 1)
form='^repeatability: pairs 3 lines/image [0-9]+\.[0-9] Rep-3 [0-9]\.[0-9]{3} Rep-5 [0-9]\.[0-9]{3} Loc-5-struct [0-9]+\.[0-9]{2} Loc-5-orth [0-9]+\.[0-9]{2} Rep-5-orth [0-9]\.[0-9]{3} shift-Rep-5 [0-9]\.[0-9]{3} shift-Rep-5-orth [0-9]\.[0-9]{3}$'

# measure LABEL ARGS...: runs the mode, checks the last line's form; the line in $line.
measure() {
  local label=$1; shift
  "$cli" --repeatability "${images[@]}" "$@" >"$out/run.txt" 2>"$out/err.txt" ||
    fail "$label: mlsd_eval exited $?: $(tail -1 "$out/err.txt")"
  line=$(tail -1 "$out/run.txt")
  [[ $line =~ $form ]] || fail "$label: unexpected line '$line'"
  echo "$label: $line"
}

# The figures of $line by name, after the regular expression has vouched for their form.
figure() { awk -v k="$1" '{ for (i = 1; i < NF; i++) if ($i == k) print $(i + 1) }' <<<"$line"; }

detectors=("lsd|--method lsd" "tiny320|--model $models/mlsd_320x320_tiny.onnx")
if "$cli" --repeatability --images "$data/wireframe49/images" --limit 1 --method fld >/dev/null 2>"$out/err.txt"; then
  detectors+=("fld|--method fld")
else
  grep -q ximgproc "$out/err.txt" || fail "fld: $(tail -1 "$out/err.txt")"  # else this build lacks FLD
fi
for d in "${detectors[@]}"; do
  label=${d%%|*}; read -r -a args <<<"${d#*|}"
  if [ "$label" != fld ]; then
    measure "$label" "${args[@]}"
    awk -v l="$line" 'BEGIN { n = split(l, f, " "); for (i = 2; i < n; i += 2) {
        v = f[i + 1] + 0; ratio = f[i] ~ /^(Rep|shift)/
        if (v < 0 || (ratio && v > 1) || (!ratio && v > 1e6)) exit 1 } }' ||
      fail "$label: a figure out of range in '$line'"
    [ "$(figure lines/image | cut -d. -f1)" -gt 0 ] || fail "$label: no valid segment"
  fi
  measure "$label --identity" "${args[@]}" --identity
  for k in Rep-3 Rep-5 Rep-5-orth shift-Rep-5 shift-Rep-5-orth; do
    [ "$(figure $k)" = 1.000 ] || fail "$label --identity: $k is $(figure $k), not 1.000"
  done
  for k in Loc-5-struct Loc-5-orth; do
    [ "$(figure $k)" = 0.00 ] || fail "$label --identity: $k is $(figure $k), not 0.00"
  done
done

check_refused "no detector" mlsd_eval "$cli" --repeatability "${images[@]}"
check_refused "no pair" mlsd_eval "$cli" --repeatability "${images[@]}" --method lsd --pairs 0
check_refused "an sAP flag" mlsd_eval "$cli" --repeatability "${images[@]}" --method lsd --topk 10
check_refused "a repeatability flag without the mode" mlsd_eval "$cli" --gt "$data/wireframe49/valid.json" \
  --images "$data/wireframe49/images" --method lsd --pairs 2
echo "PASS"
