#!/usr/bin/env bash
# Configures and builds flowarrest in build/ (Release). Runs setup first; safe to repeat.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
build_dir="${FLOWARREST_BUILD_DIR:-$root/build}"
extra=()
if [ "${CI:-}" = "true" ]; then extra+=(-DFLOWARREST_WERROR=ON); fi
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${extra[@]}" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
