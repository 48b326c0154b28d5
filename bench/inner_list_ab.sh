#!/usr/bin/env bash
# The two-level neighbour list (B: the default inner skin) against one list (A: --inner-skin
# 0), issue 11, on bench_core's standard scene, alternately in one sitting (bench/core_ab.sh).
# Both give the same bits; only the cost differs.
# Usage: bash bench/inner_list_ab.sh [REPEATS] [CELLS...]   (a cell is N:mu_s:threads)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
repeats=${1:-3}
shift || true
exec bash "$root/bench/core_ab.sh" "$repeats" "--inner-skin 0" "" "$@"
