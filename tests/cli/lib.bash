# lib.sh -- shared helpers for the command-line tests (sourced, not run).
# Every test is called as: bash test.sh AUTOBAL_BINARY SOURCE_DIR
set -u
AUTOBAL=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
failures=0

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_error NAME EXPECTED_TEXT... -- COMMAND...: non-zero exit, stderr has every text.
expect_error() {
  local name=$1; shift
  local texts=()
  while [[ $1 != -- ]]; do texts+=("$1"); shift; done
  shift
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  if [[ $rc -eq 0 ]]; then fail "$name: exit 0, expected an error"; return; fi
  for t in "${texts[@]}"; do
    [[ $err == *"$t"* ]] || fail "$name: message lacks '$t': $err"
  done
  echo "ok: $name (exit $rc): $err"
}

finish() {
  if [[ $failures -gt 0 ]]; then echo "$failures failed"; exit 1; fi
  echo "all passed"
}

# expect_exit NAME CODE EXPECTED_TEXT... -- COMMAND...: exit status CODE, stderr has every text.
expect_exit() {
  local name=$1 code=$2; shift 2
  local texts=()
  while [[ $1 != -- ]]; do texts+=("$1"); shift; done
  shift
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  if [[ $rc -ne $code ]]; then fail "$name: exit $rc, expected $code: $err"; return; fi
  for t in "${texts[@]}"; do
    [[ $err == *"$t"* ]] || fail "$name: message lacks '$t': $err"
  done
  echo "ok: $name (exit $rc)"
}

# expect_ok NAME -- COMMAND...: exit 0 (stdout discarded).
expect_ok() {
  local name=$1; shift 2
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  if [[ $rc -ne 0 ]]; then fail "$name: exit $rc: $err"; return; fi
  echo "ok: $name"
}
