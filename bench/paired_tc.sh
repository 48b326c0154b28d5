#!/usr/bin/env bash
# Two settings on the same seeds where the trajectories are the same until one of them stops
# (the arrest threshold: it changes when arrest is declared, not the dynamics): per seed the
# ratio of t_c (candidate / reference), then the median and range over the seeds both have,
# the ratio of steps, and the mean change of mu and phi. Usage: bash bench/paired_tc.sh REF.tsv CAND.tsv
# (files of simulate records with a header line, e.g. docs/results/speed-accuracy/*threshold*.tsv)
set -euo pipefail
ref=${1:?usage: paired_tc.sh REF.tsv CAND.tsv}
cand=${2:?usage: paired_tc.sh REF.tsv CAND.tsv}
awk -F'\t' '
    FNR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; file++; next }
    file == 1 { t[$c["seed"]] = $c["t_c"]; s[$c["seed"]] = $c["steps"]; m[$c["seed"]] = $c["mu"]
                p[$c["seed"]] = $c["phi"]; a[$c["seed"]] = $c["arrested"]; next }
    ($c["seed"] in t) { k = $c["seed"]; n++; r[n] = $c["t_c"] / t[k]; steps += $c["steps"] / s[k]
                        dm += $c["mu"] - m[k]; dp += $c["phi"] - p[k]; both += (a[k] && $c["arrested"]) }
    END {
        for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (r[j] < r[i]) { x = r[i]; r[i] = r[j]; r[j] = x }
        med = (n % 2) ? r[(n + 1) / 2] : (r[n / 2] + r[n / 2 + 1]) / 2
        printf "seeds\tboth_arrested\tt_c_ratio_median\tt_c_ratio_min\tt_c_ratio_max\tsteps_ratio\tmean_d_mu\tmean_d_phi\n"
        printf "%d\t%d\t%.3f\t%.3f\t%.3f\t%.3f\t%+.4f\t%+.5f\n", n, both, med, r[1], r[n], steps / n, dm / n, dp / n
    }' "$ref" "$cand"
