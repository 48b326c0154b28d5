#!/usr/bin/env bash
# The sanitizer step of CI (issue 15): builds every target with AddressSanitizer and
# UndefinedBehaviorSanitizer (-DFLOWARREST_SANITIZE=address,undefined; UBSan fatal) in
# build-asan/ (or $FLOWARREST_ASAN_BUILD_DIR) and runs the ctest suite apart from the label
# `validate` and the long tests listed in tests/sanitizer_skip.txt. Any ASan or UBSan
# report fails the test that triggers it. About 7 minutes on 2 idle cores.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
build_dir="${FLOWARREST_ASAN_BUILD_DIR:-$root/build-asan}"
# -O1 -g1: line tables for the reports, and a faster build than -O2 -g.
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DFLOWARREST_NATIVE=OFF \
    -DFLOWARREST_SANITIZE=address,undefined > /dev/null
cmake --build "$build_dir" -j "$(nproc)"
skip="$(grep -v '^#' "$root/tests/sanitizer_skip.txt" | grep . | paste -sd '|')"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir "$build_dir" --output-on-failure -LE validate -E "^(${skip})\$" -j "$(nproc)" "$@"
