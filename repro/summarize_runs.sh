#!/usr/bin/env bash
# Per (mu_s, tau_a) group of a runs.tsv (simulate's records): runs, arrested, censored at
# t_max, runaway (censored earlier), mean/min/max mu and mean phi of the arrested runs, and
# the mean wall time. Columns are found by name in the header line. Usage: bash repro/summarize_runs.sh repro/out/laptop/runs.tsv
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: summarize_runs.sh RUNS.tsv" >&2; exit 2; }
[ -r "$1" ] || { echo "summarize_runs.sh: cannot read $1" >&2; exit 2; }
# Computed first, printed after: a bad file leaves no partial table on stdout.
body=$(awk -F'\t' '
    /^#/ { next }
    !header {
        # Columns by name, from the header line (simulate --header; the Makefile writes it).
        if ($1 != "mu_s") {
            print "summarize_runs.sh: " FILENAME ": line " NR ": no header line naming the columns" > "/dev/stderr"
            bad = 1; exit 2
        }
        for (i = 1; i <= NF; i++) col[$i] = i
        split("mu_s tau_a arrested t_c t_max mu phi wall_s", need, " ")
        for (i in need) if (!(need[i] in col)) {
            print "summarize_runs.sh: " FILENAME ": no column " need[i] > "/dev/stderr"
            bad = 1; exit 2
        }
        header = 1; next
    }
    $1 == "mu_s" { next }
    {
        k = $col["mu_s"] "\t" $col["tau_a"]
        if (!(k in n)) order[++groups] = k
        n[k]++; wall[k] += $col["wall_s"]
        m = $col["mu"]
        if ($col["arrested"] == 1) {
            a[k]++; mu[k] += m; phi[k] += $col["phi"]
            if (!(k in lo) || m < lo[k]) lo[k] = m
            if (!(k in hi) || m > hi[k]) hi[k] = m
        } else if ($col["t_c"] + 0 < $col["t_max"] + 0) runaway[k]++
        else censored[k]++
    }
    END {
        if (bad) exit 2
        for (g = 1; g <= groups; g++) {
            k = order[g]
            if (a[k]) printf "%s\t%d\t%d\t%d\t%d\t%.4f\t%.4f\t%.4f\t%.4f\t%.0f\n", k, n[k], a[k], censored[k], runaway[k], mu[k] / a[k], lo[k], hi[k], phi[k] / a[k], wall[k] / n[k]
            else printf "%s\t%d\t0\t%d\t%d\tNA\tNA\tNA\tNA\t%.0f\n", k, n[k], censored[k], runaway[k], wall[k] / n[k]
        }
    }' "$1" | sort -t "$(printf '\t')" -k1,1g -k2,2g)
printf 'mu_s\ttau_a\truns\tarrested\tcensored_t_max\trunaway\tmu_arrested\tmu_min\tmu_max\tphi_arrested\twall_s\n'
if [ -n "$body" ]; then printf '%s\n' "$body"; fi
