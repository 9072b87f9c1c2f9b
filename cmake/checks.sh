#!/usr/bin/env bash
# The checks beyond the plain suite, as CI runs them (README, "Checks"): the safety-relevant
# tests under AddressSanitizer and UndefinedBehaviorSanitizer, then every libFuzzer target for
# FURROW_FUZZ_SECONDS each. A crash found by a fuzzer is listed with what to do with it.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake/bootstrap.sh
cmake --preset sanitize && cmake --build --preset sanitize && ctest --preset sanitize
cmake --preset fuzz && cmake --build --preset fuzz
if ! ctest --preset fuzz; then
  echo "checks: a fuzz target failed; its input is in:" >&2
  find build/fuzz/fuzz/artifacts -type f -printf '  %p\n' >&2
  echo "reproduce with build/fuzz/fuzz/fuzz_<target> <file>; once fixed, commit the file to" \
       "tests/fuzz/regressions/<target>/ (the plain suite replays it)" >&2
  exit 1
fi
