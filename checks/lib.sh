# Sourced by every check (through run.sh): what they share.

# require_data PATH... skips the check (exit 77, CTest's SKIP_RETURN_CODE) when a path is missing,
# or fails it where OPENCV_TEST_REQUIRE_DATA=1, as cvtest::findDataFile does for the C++ tests.
require_data() {
  local p
  for p in "$@"; do
    [ -e "$p" ] && continue
    case ${OPENCV_TEST_REQUIRE_DATA:-0} in
      0|OFF|off|false|"") echo "SKIP: missing test data $p (set MLSD_TEST_DATA_PATH / MLSD_MODELS_DIR)"; exit 77 ;;
      *) echo "FAIL: missing test data $p (OPENCV_TEST_REQUIRE_DATA is set)"; exit 1 ;;
    esac
  done
}

# fail MESSAGE: the check's one FAIL line, exit 1.
fail() { echo "FAIL: $*"; exit 1; }

# check_refused DESCRIPTION TOOL COMMAND...: COMMAND must fail with one line on stderr that
# starts with "TOOL: " (kept in $out/err; the caller's $out is its work folder).
check_refused() {
  local what=$1 tool=$2; shift 2
  "$@" >/dev/null 2>"${out:?}/err" && fail "$what: exit 0"
  [ "$(wc -l <"$out/err")" -eq 1 ] || fail "$what: message is not one line: $(cat "$out/err")"
  grep -q "^$tool: " "$out/err" || fail "$what: unexpected message $(cat "$out/err")"
}
