#!/usr/bin/env bash
# Cost per step of the stress-controlled cell against the prescribed-deformation driver on
# the standard scene (N = 10000, mu_s = 0.5, 1 thread): the two alternate R times in one
# session; prints the medians and their ratio.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bench="${FLOWARREST_BUILD_DIR:-$root/build}/bin/bench_core"
repeats="${1:-5}"
p=() s=()
for r in $(seq "$repeats"); do
    p+=("$("$bench" --driver prescribed 2>/dev/null | tail -1 | cut -f5)")
    s+=("$("$bench" --driver stress 2>/dev/null | tail -1 | cut -f5)")
done
median() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print (NR%2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
mp=$(median "${p[@]}") ms=$(median "${s[@]}")
printf 'driver\tmedian_seconds_5000_steps\nprescribed\t%s\nstress\t%s\nratio\t%s\n' "$mp" "$ms" \
    "$(awk -v a="$ms" -v b="$mp" 'BEGIN {printf "%.3f", a / b}')"
