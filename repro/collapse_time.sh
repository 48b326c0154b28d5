#!/usr/bin/env bash
# The collapse from the dilute start, per friction (docs/reproduction.md, session 20): from
# flow_state.sh's rows, the medians over runs of t_peak (the largest gamma_dot) and t_settle
# (where phi's growth falls below FLOW_SETTLE per e-fold of t), with their ranges. The PRL's
# t0 is "the early-time transient ... during which the density also evolves to its
# close-packed steady value as a consequence of starting from a dilute state": t_settle is
# that time measured, and t_peak a lower bracket of it. With --fix-t0 it prints instead the
# argument of postprocess powerlaw --fix-t0 (MU_S=T_SETTLE,...), for the fit with t0 held;
# with --t0-range that of powerlaw --t0-range (MU_S=T_PEAK:T_SETTLE,...), for the fit with t0
# within the collapse's bracket.
# Usage: bash repro/collapse_time.sh [--fix-t0 | --t0-range] FLOW_STATE.tsv
set -euo pipefail
mode=table
if [ "${1:-}" = --fix-t0 ]; then mode=argument; shift; fi
if [ "${1:-}" = --t0-range ]; then mode=range; shift; fi
[ $# -eq 1 ] && [ -r "$1" ] || { echo "usage: collapse_time.sh [--fix-t0 | --t0-range] FLOW_STATE.tsv (readable)" >&2; exit 2; }
stats=$(cat "$(dirname "${BASH_SOURCE[0]}")/median.awk")
awk -F'\t' -v mode="$mode" -v file="$1" "$stats"'
    /^#/ { next }
    !have { for (i = 1; i <= NF; i++) c[$i] = i; have = 1
            if (!("t_peak" in c) || !("t_settle" in c)) { print "collapse_time.sh: " file ": no t_peak / t_settle columns (an older flow_state.sh?)" > "/dev/stderr"; bad = 1; exit 2 }
            next }
    { m = $c["mu_s"]; if (!(m in np)) order[++nf] = m
      tp[m, ++np[m]] = $c["t_peak"]
      if ($c["t_settle"] != "NA") ts[m, ++ns[m]] = $c["t_settle"] }
    END {
        if (bad) exit 2
        if (!nf) { print "collapse_time.sh: " file ": no runs" > "/dev/stderr"; exit 2 }
        if (mode == "table") printf "mu_s\truns\tt_peak_median\tt_peak_min\tt_peak_max\tsettled\tt_settle_median\tt_settle_min\tt_settle_max\n"
        sep = ""
        for (f = 1; f <= nf; f++) {
            m = order[f]; n = np[m]; k = ns[m]
            for (i = 1; i <= n; i++) a[i] = tp[m, i]
            p = median(a, n); plo = a[1]; phi = a[n]
            if (k) { for (i = 1; i <= k; i++) b[i] = ts[m, i]; s = median(b, k); slo = b[1]; shi = b[k] }
            if (mode == "table")
                printf "%s\t%d\t%.4g\t%.4g\t%.4g\t%d\t%s\t%s\t%s\n", m, n, p, plo, phi, k,
                       k ? sprintf("%.4g", s) : "NA", k ? sprintf("%.4g", slo) : "NA", k ? sprintf("%.4g", shi) : "NA"
            else if (k && mode == "argument") { printf "%s%s=%.4g", sep, m, s; sep = "," }
            else if (k) {
                if (!(sprintf("%.4g", s) + 0 > sprintf("%.4g", p) + 0)) {
                    print "collapse_time.sh: " file ": mu_s = " m ": the median t_settle " s " is not after the median t_peak " p ": no range" > "/dev/stderr"; exit 2 }
                printf "%s%s=%.4g:%.4g", sep, m, p, s; sep = "," }
        }
        if (mode != "table") { if (sep == "") { print "collapse_time.sh: " file ": no run settled" > "/dev/stderr"; exit 2 }; printf "\n" }
    }' "$1"
