#!/bin/bash
# The job after the array (sbatch --dependency=afterok:ARRAY_JOB): merges the tasks' JSON-lines
# files OUTPUT/parts/part-*-of-n.jsonl into OUTPUT/lines.jsonl (sorted by image) and checks that
# every image below INPUT has exactly one line there, or was reported unreadable by its task
# (those are listed in OUTPUT/unreadable.txt).
#
#   sbatch --dependency=afterok:ARRAY_JOB samples/slurm/mlsd_merge.sbatch INPUT OUTPUT n
#
# Exit 0 when every image is accounted for (unreadable files are reported, not fatal, as in
# mlsd_detect); 1 when a part is missing or incomplete, an image has no line or two, or a line
# names a file that is not below INPUT; 2 on bad arguments. Both files are written under a
# temporary name and renamed; a file whose content would not change is left as it is, so merging
# twice changes nothing. It can also be run by hand (bash mlsd_merge.sbatch ...) while no task runs.
#SBATCH --job-name=mlsd-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
set -euo pipefail
me=mlsd_merge
die() { echo "$me: $*" >&2; exit "${2:-1}"; }
[ $# -eq 3 ] && [[ $3 =~ ^[1-9][0-9]*$ ]] || die "usage: mlsd_merge.sbatch INPUT OUTPUT n (n: the array's task count)" 2
[ -d "$1" ] || die "input folder '$1' does not exist" 2
input=$(realpath "$1") output=$(realpath -m "$2") n=$3
parts=$output/parts
export LC_ALL=C

tmp=$(mktemp -d)
trap 'rm -rf "$tmp" "$output/lines.jsonl.mlsd-partial" "$output/unreadable.txt.mlsd-partial"' EXIT
for ((i = 0; i < n; i++)); do
  p=$parts/part-$i-of-$n.jsonl
  [ -f "$p" ] || die "$p is missing: task $i has not run"
  [ ! -s "$p" ] || [ -z "$(tail -c 1 "$p")" ] || die "$p ends in a partial line: task $i did not finish"
  [ -f "$parts/part-$i-of-$n.unreadable" ] || die "$parts/part-$i-of-$n.unreadable is missing: task $i did not finish"
done

# The images mlsd_detect lists: files below INPUT (symbolic links followed) with an image
# extension, but those inside OUTPUT.
find -L "$input" -path "$output" -prune -o -type f -print |
  awk -v skip=$((${#input} + 2)) '{ print substr($0, skip) }' |
  { grep -i '\.\(jpg\|jpeg\|png\|webp\|bmp\)$' || [ $? -eq 1 ]; } | sort >"$tmp/expected"

# The "image" of each line, JSON escapes undone (mlsd_detect escapes '"', '\' and control characters).
names() {
  awk 'function unescape(s,   r, i, c) {
         if (index(s, "\\") == 0) return s
         for (i = 1; i <= length(s); i++) {
           c = substr(s, i, 1)
           if (c == "\\") {
             c = substr(s, ++i, 1)
             if (c == "u") { c = sprintf("%c", hex(substr(s, i + 1, 4))); i += 4 }
           }
           r = r c
         }
         return r
       }
       function hex(h,   v, k) {
         v = 0
         for (k = 1; k <= 4; k++) v = v * 16 + index("0123456789abcdef", tolower(substr(h, k, 1))) - 1
         return v
       }
       match($0, /^\{"image": "([^"\\]|\\.)*"/) { print unescape(substr($0, 12, RLENGTH - 12)); next }
       { print "bad line " NR > "/dev/stderr"; bad = 1 }
       END { exit bad }' "$@"
}
cat "$parts"/part-*-of-"$n".jsonl | sort >"$tmp/merged"
names "$tmp/merged" >"$tmp/got" || die "a line of $parts/part-*-of-$n.jsonl is not one of mlsd_detect's"
sort -u "$parts"/part-*-of-"$n".unreadable >"$tmp/unreadable"
sort "$tmp/got" | uniq -d >"$tmp/twice"
sort -u "$tmp/got" "$tmp/unreadable" | comm -23 "$tmp/expected" - >"$tmp/missing"
sort -u "$tmp/got" | comm -13 "$tmp/expected" - >"$tmp/extra"

report() {  # file, what
  [ -s "$1" ] || return 0
  echo "$me: $(wc -l <"$1") images $2, e.g. $(head -n 3 "$1" | tr '\n' ' ')" >&2
  failed=1
}
failed=0
report "$tmp/twice" "have more than one line"
report "$tmp/missing" "have no line and were not reported unreadable"
report "$tmp/extra" "have a line but are not below $input"
[ "$failed" -eq 0 ] || die "$output/lines.jsonl not written"

publish() {  # temporary file, destination: renamed into place unless the content is the same
  if cmp -s "$1" "$2"; then rm -f "$1"; else mv "$1" "$2"; fi
}
cp "$tmp/merged" "$output/lines.jsonl.mlsd-partial"
publish "$output/lines.jsonl.mlsd-partial" "$output/lines.jsonl"
cp "$tmp/unreadable" "$output/unreadable.txt.mlsd-partial"
publish "$output/unreadable.txt.mlsd-partial" "$output/unreadable.txt"
echo "$me: $(wc -l <"$tmp/expected") images below $input: $(wc -l <"$tmp/got") lines in $output/lines.jsonl," \
     "one each; $(wc -l <"$tmp/unreadable") unreadable (listed in $output/unreadable.txt)"
while IFS= read -r f; do echo "$me: unreadable: $f"; done <"$tmp/unreadable"
