#!/usr/bin/env bash
# The training side's export (training/export.py, from the official tiny weights) loads in the C++
# module and gives the official model's segments.
#   training_export_check.sh MLSD_DETECT SOURCE_DIR MODELS_DIR DATA_DIR
set -eu
cli=$1; src=$2; models=${MLSD_MODELS_DIR:-$3}; data=${MLSD_TEST_DATA_PATH:-$4}
. "$(dirname "$0")/lib.sh"; require_data "$models/mlsd_320x320_tiny.onnx" "$data/images"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
(cd "$src" && /usr/bin/python3 -m training.export "$models/mlsd_320x320_tiny.onnx" "$tmp/exported.onnx" >/dev/null)
img="$data/images/building.jpg"
"$cli" --model "$tmp/exported.onnx" --input "$img" --json "$tmp/exported.json" >/dev/null
"$cli" --model "$models/mlsd_320x320_tiny.onnx" --input "$img" --json "$tmp/official.json" >/dev/null
strip() { sed 's/"model": "[^"]*"//' "$1"; }
n=$(grep -o '\], \[' "$tmp/exported.json" | wc -l)
if [ "$(strip "$tmp/exported.json")" = "$(strip "$tmp/official.json")" ]; then
  echo "PASS: the PyTorch export gives the official model's $((n + 1)) segments exactly"
else
  /usr/bin/python3 - "$tmp/exported.json" "$tmp/official.json" <<'PY'
import json, sys
a, b = (json.load(open(p))["lines"] for p in sys.argv[1:3])
d = max((max(abs(x - y) for x, y in zip(p[:4], q[:4])) for p, q in zip(a, b)), default=0.0)
ok = len(a) == len(b) and d <= 0.05
print(("PASS" if ok else "FAIL") + ": exported %d segments, official %d, max end-point difference %.4f px" % (len(a), len(b), d))
sys.exit(0 if ok else 1)
PY
fi
