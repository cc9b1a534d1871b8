#!/usr/bin/env bash
# test.sh -- the whole test suite: Release build, then the same tests under
# AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --sanitize
echo "== Release build =="
if [[ ${1:-} == --proof ]]; then # the whole diagnosis proof (docs/diagnosis.md), 40-60 min
  (cd build && ctest --output-on-failure -j2 -L proof)
  exit
fi
(cd build && ctest --output-on-failure -j2 -LE proof)
echo "== ASan + UBSan build =="
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build-asan && ctest --output-on-failure -j2 -LE "slow|proof")
