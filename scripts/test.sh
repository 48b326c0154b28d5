#!/usr/bin/env bash
# The README's test command: set-up, build, then the whole ctest suite except the long
# validations (label "validate"; run them with `ctest --test-dir build -L validate`).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
build_dir="${FLOWARREST_BUILD_DIR:-$root/build}"
ctest --test-dir "$build_dir" --output-on-failure -LE validate -j "$(nproc)" "$@"
