#!/usr/bin/env bash
# Per (mu_s, tau_a) group of a runs.tsv (simulate's records): runs, arrested, censored at
# t_max, runaway (censored earlier), mean/min/max mu and mean phi of the arrested runs, and
# the mean wall time. Usage: bash repro/summarize_runs.sh repro/out/laptop/runs.tsv
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: summarize_runs.sh RUNS.tsv" >&2; exit 2; }
[ -r "$1" ] || { echo "summarize_runs.sh: cannot read $1" >&2; exit 2; }
printf 'mu_s\ttau_a\truns\tarrested\tcensored_t_max\trunaway\tmu_arrested\tmu_min\tmu_max\tphi_arrested\twall_s\n'
awk -F'\t' '
    $1 == "mu_s" || /^#/ { next }
    {
        k = $1 "\t" $2
        if (!(k in n)) order[++groups] = k
        n[k]++; wall[k] += $13
        if ($6 == 1) {
            a[k]++; mu[k] += $9; phi[k] += $10
            if (!(k in lo) || $9 < lo[k]) lo[k] = $9
            if (!(k in hi) || $9 > hi[k]) hi[k] = $9
        } else if ($7 + 0 < $8 + 0) runaway[k]++
        else censored[k]++
    }
    END {
        for (g = 1; g <= groups; g++) {
            k = order[g]
            if (a[k]) printf "%s\t%d\t%d\t%d\t%d\t%.4f\t%.4f\t%.4f\t%.4f\t%.0f\n", k, n[k], a[k], censored[k], runaway[k], mu[k] / a[k], lo[k], hi[k], phi[k] / a[k], wall[k] / n[k]
            else printf "%s\t%d\t0\t%d\t%d\tNA\tNA\tNA\tNA\t%.0f\n", k, n[k], censored[k], runaway[k], wall[k] / n[k]
        }
    }' "$1" | sort -t "$(printf '\t')" -k1,1g -k2,2g
