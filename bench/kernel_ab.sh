#!/usr/bin/env bash
# The compacting contact kernel (B) against the reference kernel (A), issue 11, on bench_core's
# standard scene, alternately in one sitting (bench/core_ab.sh).
# Usage: bash bench/kernel_ab.sh [REPEATS] [CELLS...]   (a cell is N:mu_s:threads)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
repeats=${1:-3}
shift || true
exec bash "$root/bench/core_ab.sh" "$repeats" "--kernel reference" "--kernel compact" "$@"
