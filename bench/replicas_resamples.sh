#!/usr/bin/env bash
# Replicas per ratio and bootstrap resamples B against what they buy (issue 12), from runs
# already made (no simulation): a file of simulate records with several ratios at one friction.
#   bash bench/replicas_resamples.sh [RUNS.tsv [MU_S [TAU_A]]]
# (defaults: docs/results/laptop_mixed/runs.tsv, mu_s = 1, the B study at tau_a = 3.4e-5)
# Table 1, replicas: the first n seeds of every ratio (n = 3, 6, 12, 24; a ratio with fewer
# seeds keeps them all): runs, particle-steps, the median relative half-width of the censored
# log-normal mean's 95% interval over the ratios, and mu_c with its 95% half-width from the
# censored log-normal power law (the default fit of repro/, docs/statistics.md).
# Table 2, resamples: postprocess bootstrap of the group at TAU_A with B = 1e2 .. 1e6, each
# with 10 bootstrap seeds: the median 95% BCa interval of the mean t_c, the Monte Carlo
# spread (standard deviation over the seeds) of its endpoints, and the median wall time.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
source "$root/bench/lib.sh"
runs=${1:-$root/docs/results/laptop_mixed/runs.tsv}
mu_s=${2:-1}
tau=${3:-3.4e-5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "# replicas: $runs, mu_s = $mu_s"
printf 'seeds\truns\tparticle_steps\tmedian_rel_half_width\tmu_c\tmu_c_half_width\tfit\n'
for n in 3 6 12 24; do
    awk -F'\t' -v m="$mu_s" -v n="$n" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; print; next }
        $c["mu_s"] == m && $c["seed"] <= n' "$runs" > "$work/sub.tsv"
    "$bin/postprocess" ensemble --resamples 1000 "$work/sub.tsv" > "$work/ens.tsv"
    "$bin/postprocess" powerlaw --tbar-column ln_mean --lo-column ln_mean_lo --hi-column ln_mean_hi \
        --min-arrested-fraction 0 "$work/ens.tsv" > "$work/fit.tsv" 2> /dev/null || true
    cost=$(awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        { r++; s += $c["N"] * $c["steps"] } END { printf "%d\t%.3g", r, s }' "$work/sub.tsv")
    width=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
        $c["ln_mean_hi"] != "NA" { print ($c["ln_mean_hi"] - $c["ln_mean_lo"]) / (2 * $c["ln_mean"]) }' \
        "$work/ens.tsv" | median)
    fit=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
        { if ($c["status"] == "ok" && $c["se_mu_c"] != "NA") printf "%.3f\t%.3f\tok", $c["mu_c"], 1.96 * $c["se_mu_c"];
          else if ($c["status"] == "ok") printf "%.3f\tNA\tno dof", $c["mu_c"];
          else printf "NA\tNA\t%s", $c["status"] }' "$work/fit.tsv")
    printf '%s\t%s\t%.3f\t%s\n' "$n" "$cost" "$width" "${fit:-NA	NA	failed}"
done

echo "# resamples: postprocess bootstrap, mu_s = $mu_s, tau_a = $tau"
awk -F'\t' -v m="$mu_s" -v t="$tau" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; print; next }
    $c["mu_s"] == m && $c["tau_a"] == t' "$runs" > "$work/group.tsv"
printf 'B\tarrested\tbca_low\tbca_high\tmc_sd_low\tmc_sd_high\tmc_sd_rel_width\twall_s\n'
for b in 100 1000 10000 100000 1000000; do
    : > "$work/b.txt"
    for s in $(seq 1 10); do
        start=$(date +%s.%N)
        "$bin/postprocess" bootstrap --resamples "$b" --seed "$s" "$work/group.tsv" |
            awk -F'\t' '$1 == "mean" { printf "%s %s %s", $6, $7, $8 }' >> "$work/b.txt"
        end=$(date +%s.%N)
        echo " $(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" >> "$work/b.txt"
    done
    lo=$(awk '{ print $1 }' "$work/b.txt" | median)
    hi=$(awk '{ print $2 }' "$work/b.txt" | median)
    wall=$(awk '{ print $4 }' "$work/b.txt" | median)
    awk -v B="$b" -v lo="$lo" -v hi="$hi" -v wall="$wall" '
        { n++; a[n] = $1; z[n] = $2; w[n] = $2 - $1; k = $3; sa += $1; sz += $2; sw += $2 - $1 }
        END { ma = sa / n; mz = sz / n; mw = sw / n
              for (i = 1; i <= n; i++) { va += (a[i] - ma)^2; vz += (z[i] - mz)^2; vw += (w[i] - mw)^2 }
              printf "%d\t%d\t%.0f\t%.0f\t%.1f\t%.1f\t%.4f\t%.3f\n", B, k, lo, hi,
                  sqrt(va / (n - 1)), sqrt(vz / (n - 1)), sqrt(vw / (n - 1)) / mw, wall }' "$work/b.txt"
done
