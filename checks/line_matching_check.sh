#!/usr/bin/env bash
# The line_matching sample (LBD across a known homography) on building.jpg and 2 development-set images
# with M-LSD tiny 320: its lines of the documented form and consistent counts, correct matches for
# both detectors, M-LSD's precision above a floor, the drawing's size, the same figures again.
#   line_matching_check.sh LINE_MATCHING SAMPLE_CHECK MODELS_DIR DATA_DIR
set -u
cli=$1; check=$2; models=${MLSD_MODELS_DIR:-$3}; data=${MLSD_TEST_DATA_PATH:-$4}
. "$(dirname "$0")/lib.sh"; require_data "$models/mlsd_320x320_tiny.onnx" "$data/images/building.jpg" "$data/wireframe49/images"
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
model="$models/mlsd_320x320_tiny.onnx"
# Far under what M-LSD tiny 320 reaches on these images (doc/accuracy.md), far above chance: a
# match that is right by luck is rare among tens of segments.
floor=0.15
pair='^pair [0-9]+ (M-LSD|LSDDetector): keylines [0-9]+ [0-9]+ matches [0-9]+ correct [0-9]+$'
total='^(M-LSD|LSDDetector): pairs [0-9]+ keylines/image [0-9]+\.[0-9] matches/pair [0-9]+\.[0-9] correct/pair [0-9]+\.[0-9] precision [01]\.[0-9]{3} matching-score [01]\.[0-9]{3}$'

# run LABEL PAIRS ARGS...: the sample's output in $out/LABEL.txt, every line checked.
run() {
  local label=$1 pairs=$2; shift 2
  "$cli" --model "$model" "$@" >"$out/$label.txt" 2>"$out/err.txt" || fail "$label: exit $?: $(tail -1 "$out/err.txt")"
  [ "$(grep -cE "$pair" "$out/$label.txt")" -eq $((2 * pairs)) ] || fail "$label: not $((2 * pairs)) pair lines: $(cat "$out/$label.txt")"
  [ "$(grep -cE "$total" "$out/$label.txt")" -eq 2 ] || fail "$label: not 2 total lines: $(cat "$out/$label.txt")"
  [ "$(wc -l <"$out/$label.txt")" -eq $((2 * pairs + 2)) ] || fail "$label: unexpected lines: $(cat "$out/$label.txt")"
  # correct <= matches = view 1's keylines (one nearest neighbour each); some correct for both.
  awk '/^pair / { if (!($10 <= $8 && $8 == $5 && $10 > 0)) exit 1 }' "$out/$label.txt" ||
    fail "$label: inconsistent or no correct matches: $(grep '^pair ' "$out/$label.txt")"
  grep "^M-LSD: pairs $pairs " "$out/$label.txt" | awk -v f=$floor '{ if (!($11 >= f)) exit 1 }' ||
    fail "$label: M-LSD precision under $floor: $(grep '^M-LSD' "$out/$label.txt")"
  grep -q "^LSDDetector: pairs $pairs " "$out/$label.txt" || fail "$label: no LSDDetector total"
  echo "$label: $(grep -v '^pair ' "$out/$label.txt" | tr '\n' ' ')"
}

run building 1 --output "$out/matches.png" "$data/images/building.jpg"
"$check" image "$out/matches.png" $((868 * 2)) $((600 * 2)) || fail "matches.png is not 2 x 2 panels of 868x600"
run folder 2 --limit 2 "$data/wireframe49/images"
run again 2 --limit 2 "$data/wireframe49/images"
cmp -s "$out/folder.txt" "$out/again.txt" || fail "a second run gave other figures"
run seed1 2 --limit 2 --seed 1 "$data/wireframe49/images"
cmp -s "$out/folder.txt" "$out/seed1.txt" && fail "--seed 1 gave the figures of seed 0"

check_refused "a missing model" line_matching "$cli" --model "$out/none.onnx" "$data/images/building.jpg"
check_refused "no model" line_matching "$cli" "$data/images/building.jpg"
check_refused "a bad seed" line_matching "$cli" --model "$model" --seed -1 "$data/images/building.jpg"
echo "PASS"
