#!/usr/bin/env bash
# Photographs: what a 12-megapixel image costs detect() against building.jpg, and the folder mode
# on photograph-sized JPEGs with and without --reduced-decode (its speed, its line parity with the
# full decode, its sAP). Prints the Markdown tables of doc/performance.md ("Photographs").
#   scripts/photo_table.sh [RUNS]     (after scripts/setup.sh; default 5, medians)
# The JPEGs: the 49 development-set images enlarged 8 times per side (INTER_CUBIC, quality 95;
# about 4000 x 2700, 11 megapixels); their lines are scaled back by 8 for the sAP against the
# development set's ground truth.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
reps=${1:-5}
build=${BUILD_DIR:-build}
models=${MLSD_MODELS_DIR:-models}
data=${MLSD_TEST_DATA_PATH:-../shared/testdata}
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

echo "CPU: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores"
echo
echo "### detect() on a 12-megapixel photograph"
echo
# mlsd_speed --what photo times building.jpg and its 4000x3000 copy alternately, each a median.
for t in 1 2; do
  MLSD_MODELS_DIR=$models "$build/tools/mlsd_speed" --what photo --threads $t --runs "$reps" | sed "s/^/$t /" >>"$tmp/photo.txt"
done
"$py" - "$tmp/photo.txt" <<'EOF'
import sys
rows = [l.split() for l in open(sys.argv[1]) if len(l.split()) == 5]
order = ["320x320_tiny", "320x320_large", "512x512_tiny", "512x512_large", "320", "512"]
label = {"320": "320x320", "512": "512x512"}
def table(header, kind):  # one row per model (or input size) and thread count: a, b, b / a
    print(header)
    print("|---|---|---|---|---|")
    for r in sorted((r for r in rows if r[1] == kind), key=lambda r: (order.index(r[2]), r[0])):
        a, b = float(r[3]), float(r[4])
        print(f"| {label.get(r[2], r[2])} | {r[0]} | {a:.2f} | {b:.2f} | {b / a:.3f} |")
table("| model | threads | detect() building.jpg (ms) | detect() 4000x3000 (ms) | ratio |", "photo_detect")
print()
table("| input | threads | pre-processing 4000x3000, official order (ms) | ours (ms) | ratio |", "photo_preprocess")
EOF

# The photographs and their ground truth.
mkdir -p "$tmp/in"
"$py" - "$data/wireframe49" "$tmp" <<'EOF'
import cv2, json, sys
src, tmp = sys.argv[1], sys.argv[2]
gt = json.load(open(src + "/valid.json"))
for e in gt:
    im = cv2.imread(src + "/images/" + e["filename"])
    big = cv2.resize(im, (8 * im.shape[1], 8 * im.shape[0]), interpolation=cv2.INTER_CUBIC)
    e["filename"] = e["filename"].rsplit(".", 1)[0] + ".jpg"
    cv2.imwrite(tmp + "/in/" + e["filename"], big, [cv2.IMWRITE_JPEG_QUALITY, 95])
json.dump(gt, open(tmp + "/gt.json", "w"))  # the original sizes: predictions are scaled back (sAP is scale-free)
EOF

echo
echo "### Folder mode on $(ls "$tmp/in" | wc -l) photograph-sized JPEGs"
echo
echo "| model | decode | images/s (--jobs 2) | parity with the full decode | sAP5 / 10 / 15 |"
echo "|---|---|---|---|---|"
for m in mlsd_320x320_tiny mlsd_512x512_large; do
  for mode in full reduced; do
    rm -rf "$tmp/out" "$tmp/$mode.jsonl"  # a fresh run each time, not a resumed one
    rate=$("$build/apps/mlsd_detect" --model "$models/$m.onnx" --input "$tmp/in" --output "$tmp/out" --no-draw \
             --jobs 2 --json-lines "$tmp/$mode.jsonl" $([ $mode = reduced ] && echo --reduced-decode) 2>&1 >/dev/null |
           grep -o '[0-9.]* images/s' | tail -1 | cut -d' ' -f1)
    "$py" - "$tmp/$mode.jsonl" "$tmp/pred.json" <<'EOF'
import json, sys
out = [{"filename": r["image"], "lines": [[v / 8 for v in l] for l in r["lines"]], "scores": r["scores"]}
       for r in map(json.loads, open(sys.argv[1]))]
json.dump(out, open(sys.argv[2], "w"))
EOF
    sap=$("$build/apps/mlsd_eval" --gt "$tmp/gt.json" --predictions "$tmp/pred.json" 2>/dev/null |
          sed -n 's/^sAP5: \([0-9.]*\) sAP10: \([0-9.]*\) sAP15: \([0-9.]*\)$/\1 \/ \2 \/ \3/p')
    # Parity: the lines of one run with both end points within one network-input pixel of a line
    # of the other, both ways.
    parity=$([ $mode = full ] && echo "-" || "$py" - "$tmp/full.jsonl" "$tmp/reduced.jsonl" "${m:5:3}" <<'EOF'
import json, sys
a = {r["image"]: r for r in map(json.loads, open(sys.argv[1]))}
b = {r["image"]: r for r in map(json.loads, open(sys.argv[2]))}
S = int(sys.argv[3])
def found(l, others, tol):
    for o in others:
        for p, q in ((o[0:2], o[2:4]), (o[2:4], o[0:2])):
            if max(abs(l[0] - p[0]), abs(l[1] - p[1]), abs(l[2] - q[0]), abs(l[3] - q[1])) <= tol:
                return True
    return False
hit = [0, 0]; total = [0, 0]
for k in a:
    tol = max(a[k]["width"], a[k]["height"]) / S
    for i, (x, y) in enumerate(((a[k], b[k]), (b[k], a[k]))):
        total[i] += len(x["lines"])
        hit[i] += sum(found(l, y["lines"], tol) for l in x["lines"])
print(f"{100 * hit[0] / total[0]:.1f}% / {100 * hit[1] / total[1]:.1f}%")
EOF
)
    echo "| ${m#mlsd_} | $mode | $rate | $parity | $sap |"
  done
done
echo
echo "Parity: full-decode lines found in the reduced decode's / the reduced decode's in the full one's, end points within one network-input pixel."
