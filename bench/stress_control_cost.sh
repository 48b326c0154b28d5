#!/usr/bin/env bash
# Cost of the stress-controlled cell per step, against the prescribed-deformation driver, on
# the standard scene (N = 10000, mu_s = 0.5, 1 thread). The two drivers leave the packing in
# different states (the Parrinello-Rahman cell relaxes the sheared packing), so their force
# loops differ; what the driver adds is measured where it runs, in the integration part of
# the step (cell half kicks, stress), and quoted relative to the whole prescribed step.
# The drivers alternate R times in one session; medians.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bench="${FLOWARREST_BUILD_DIR:-$root/build}/bin/bench_core"
repeats="${1:-3}"
tmp="$(mktemp)"
trap 'rm -f "$tmp"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
pt=() pi=() si=()
for r in $(seq "$repeats"); do
    "$bench" --driver prescribed 2> "$tmp" | tail -1 | cut -f5 > "$tmp.total"
    pt+=("$(cat "$tmp.total")")
    pi+=("$(sed -n 's/.*integration \([0-9.]*\).*/\1/p' "$tmp")")
    "$bench" --driver stress 2> "$tmp" > /dev/null
    si+=("$(sed -n 's/.*integration \([0-9.]*\).*/\1/p' "$tmp")")
done
rm -f "$tmp.total"
mt=$(printf '%s\n' "${pt[@]}" | median) mi=$(printf '%s\n' "${pi[@]}" | median)
ms=$(printf '%s\n' "${si[@]}" | median)
printf 'quantity\tmedian_seconds_per_5000_steps\n'
printf 'prescribed_step_total\t%s\nprescribed_integration\t%s\nstress_integration\t%s\n' "$mt" "$mi" "$ms"
awk -v t="$mt" -v a="$mi" -v b="$ms" 'BEGIN {printf "stress_control_overhead\t%.3f\n", (b - a) / t}'
