#!/usr/bin/env bash
# t_max (the censoring time) against what it buys (issue 12), from runs already made: every
# run of one friction is cut at T (a run with t_c > T becomes censored at T, its cost
# steps * T / t_c), for T from 2500 up to the runs' own t_max, then both fits of repro/ are
# made: the censored log-normal power law (the default) and the PRL's mean of the arrested
# runs (points where fewer than half arrested left out).
#   bash bench/tmax_censoring.sh [RUNS.tsv [MU_S [T...]]]
# (defaults: docs/results/laptop_mixed/runs.tsv, mu_s = 1, T = 2500 5000 10000 15000 20000)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
runs=${1:-$root/docs/results/laptop_mixed/runs.tsv}
mu_s=${2:-1}
shift $(( $# > 2 ? 2 : $# ))
times=${*:-2500 5000 10000 15000 20000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fit() { # ENSEMBLE [powerlaw options] -> "mu_c half_width" or "NA status"
    local ens=$1
    shift
    "$bin/postprocess" powerlaw "$@" "$ens" 2> /dev/null |
        awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
            { if ($c["status"] == "ok" && $c["se_mu_c"] != "NA") printf "%.3f\t%.3f", $c["mu_c"], 1.96 * $c["se_mu_c"]
              else if ($c["status"] == "ok") printf "%.3f\tNA (dof %d)", $c["mu_c"], $c["dof"]
              else printf "NA\t%s", $c["status"] }' || printf 'NA\tfailed'
}
echo "# t_max: $runs, mu_s = $mu_s"
printf 't_max\truns\tarrested\tparticle_steps\tcost_relative\tmu_c_lognormal\thalf_width\tmu_c_arrested_mean\thalf_width\n'
full=$(awk -F'\t' -v m="$mu_s" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["mu_s"] == m { s += $c["N"] * $c["steps"] } END { print s }' "$runs")
for T in $times; do
    awk -F'\t' -v m="$mu_s" -v T="$T" 'BEGIN { OFS = "\t" }
        NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; print; next }
        $c["mu_s"] != m { next }
        $c["t_max"] < T { print "run of t_max " $c["t_max"] " < " T > "/dev/stderr"; exit 2 }
        $c["t_c"] > T { $c["steps"] = int($c["steps"] * T / $c["t_c"]); $c["t_c"] = T
                        $c["t_max"] = T; $c["arrested"] = 0 }
        { print }' "$runs" > "$work/cut.tsv"
    "$bin/postprocess" ensemble --resamples 10000 "$work/cut.tsv" > "$work/ens.tsv"
    count=$(awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        { n++; a += $c["arrested"]; s += $c["N"] * $c["steps"] }
        END { printf "%d\t%d\t%.3g\t%.2f", n, a, s, s / '"$full"' }' "$work/cut.tsv")
    ln=$(fit "$work/ens.tsv" --tbar-column ln_mean --lo-column ln_mean_lo --hi-column ln_mean_hi \
        --min-arrested-fraction 0)
    prl=$(fit "$work/ens.tsv")
    printf '%s\t%s\t%s\t%s\n' "$T" "$count" "$ln" "$prl"
done
