#!/usr/bin/env bash
# The commands README.md, doc/*.md and training/README.md give: every build/apps/X and
# build/samples/X they name is a program of this build, every --flag they pass it is one its
# --help lists, and every scripts/X, apps/X, samples/X, checks/X path they name exists.
#   doc_commands.sh SOURCE_DIR BUILD_DIR
set -u
src=$1; build=$(cd "$2" && pwd) || exit 1
. "$(dirname "$0")/lib.sh"
cd "$src" || fail "no source folder $src"
docs=(README.md doc/*.md training/README.md)
help=$(mktemp -d); trap 'rm -rf "$help"' EXIT
n=0
# One command per match: the program's path and what follows it up to the end of the line or a backtick.
while IFS= read -r cmd; do
  prog=$(echo "$cmd" | grep -oE '^build[^ /`]*/(apps|samples)/[a-z_]+')
  kind=$(echo "$prog" | cut -d/ -f2); name=$(basename "$prog")
  exe=$build/$kind/$name
  # A program of the project: its source is apps/NAME/NAME.cpp or samples/NAME.cpp.
  { [ "$kind" = apps ] && [ -f "apps/$name/$name.cpp" ]; } || { [ "$kind" = samples ] && [ -f "samples/$name.cpp" ]; } ||
    fail "the docs run $prog, which is no program of this project: '$cmd'"
  if [ ! -x "$exe" ]; then
    # Not in this build (mlsd_video without videoio, MLSD_BUILD_APPS or MLSD_BUILD_SAMPLES off).
    echo "not built here, its flags unchecked: $prog"
    continue
  fi
  [ -s "$help/$name" ] || "$exe" --help >"$help/$name" 2>&1 || fail "$exe --help exited $?"
  for flag in $(echo "$cmd" | grep -oE '(^| )--[a-z][a-z0-9-]*' | tr -d ' '); do
    grep -qE -- "(^|[ ,	])$flag( |$)" "$help/$name" || fail "the docs pass $flag to $name, whose --help does not list it: '$cmd'"
  done
  n=$((n + 1))
done < <(grep -ohE 'build[^ /`]*/(apps|samples)/[a-z_]+[^`]*' "${docs[@]}" | sed 's/\\$//')
[ "$n" -ge 10 ] || fail "found only $n commands in ${docs[*]}"
m=0
for p in $(grep -ohE '(^|[ `(])(scripts|apps|samples|checks)/[A-Za-z0-9_./-]*[A-Za-z0-9_]' "${docs[@]}" | sed 's/^[ `(]//' | sort -u); do
  [ -e "$p" ] || fail "the docs name $p, which does not exist"
  m=$((m + 1))
done
echo "PASS: $n commands name programs of this build with flags they list; $m paths exist"
