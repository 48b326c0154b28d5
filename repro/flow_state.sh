#!/usr/bin/env bash
# Was a run still decelerating when it arrested, or flowing steadily? (docs/reproduction.md,
# session 18.) Below mu_c no steady flow exists: the strain rate falls all the way from the
# collapse to the arrest. Above it the flow settles at a steady rate, and an arrest is a
# fluctuation out of that flow (rarer as N grows). The log-slope of the strain rate over the
# run's late window tells the two apart: for each run, the least-squares slope of ln gamma_dot
# against ln t over [t_end / 4, t_end / 1.25] (t_end = t_c, or t_max when censored; the final
# drop to arrest lies after the window), the median gamma_dot and phi there, and the slope of
# phi against ln t (a creeping flow that still compacts, against a steady one at constant phi).
# Reads each run's record (RUN.tsv, one line, simulate's record columns) and its time series
# (RUN.series.tsv, log-spaced samples). Prints one TSV row per run; with --summary, one row per
# (mu_s, ratio, N): runs, arrested, the median, smallest and largest slope, how many runs have
# a slope above -1 (gamma_dot falling by less than a factor 1.8 over the window's half decade),
# and the medians over runs of the window's median gamma_dot and phi.
# Usage: bash repro/flow_state.sh [--summary] BIN RUN.tsv...
set -euo pipefail
# FLOW_SETTLE: d phi / d ln t below which the collapse from the dilute start has ended.
settle=${FLOW_SETTLE:-0.02}
summary=0
if [ "${1:-}" = --summary ]; then summary=1; shift; fi
[ $# -ge 2 ] || { echo "usage: flow_state.sh [--summary] BIN RUN.tsv..." >&2; exit 2; }
bin=$1
shift
for run in "$@"; do # every input checked before the first line is printed
    [ -r "$run" ] || { echo "flow_state.sh: cannot read $run" >&2; exit 2; }
    [ -r "${run%.tsv}.series.tsv" ] ||
        { echo "flow_state.sh: cannot read ${run%.tsv}.series.tsv (the run's time series)" >&2; exit 2; }
done
columns=$("$bin/simulate" --record-columns)
# The awk functions both passes use (and collapse_time.sh): an insertion sort and a median.
stats=$(cat "$(dirname "${BASH_SOURCE[0]}")/median.awk")
per_run() {
printf 'mu_s\tratio\tN\tseed\tarrested\tt_end\twindow_samples\tlog_slope\tgamma_dot_median\tphi_median\tphi_log_slope\tt_peak\tt_settle\n'
for run in "$@"; do
    series=${run%.tsv}.series.tsv
    { echo "$columns"; cat "$run"; } | awk -F'\t' -v series="$series" -v settle="$settle" "$stats"'
        NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        NR == 2 {
            arrested = $c["arrested"]; t_end = arrested ? $c["t_c"] : $c["t_max"]
            lo = t_end / 4; hi = t_end / 1.25; n = 0
            while ((getline line < series) > 0) {
                if (line ~ /^#/) continue
                split(line, f, "\t")
                if (f[1] == "t") { for (i = 1; i in f; i++) s[f[i]] = i; continue }
                t = f[s["t"]] + 0; g = f[s["gamma_dot"]] + 0
                # The collapse: the largest gamma_dot, and the first step after it where phi
                # grows by less than settle per e-fold of t (the compaction has become slow).
                if (g > g_peak) { g_peak = g; t_peak = t; t_settle = ""; t_prev = "" }
                if (t_peak != "" && t_settle == "" && t_prev != "" && t > t_prev &&
                    (f[s["phi"]] - phi_prev) / log(t / t_prev) < settle) t_settle = t_prev
                t_prev = t > 0 ? t : ""; phi_prev = f[s["phi"]] + 0
                if (t < lo || t > hi || g <= 0) continue
                n++; x[n] = log(t); y[n] = log(g); gs[n] = g; ph[n] = f[s["phi"]] + 0
            }
            if (n < 3) { printf "flow_state.sh: %s: %d samples in [%g, %g], need 3\n", series, n, lo, hi > "/dev/stderr"; exit 1 }
            for (k = 1; k <= n; k++) { mx += x[k]; my += y[k]; mp += ph[k] }
            mx /= n; my /= n; mp /= n
            for (k = 1; k <= n; k++) {
                sxy += (x[k] - mx) * (y[k] - my); sxx += (x[k] - mx)^2; sxp += (x[k] - mx) * (ph[k] - mp)
            }
            phi_slope = sxp / sxx
            printf "%s\t%.4g\t%s\t%s\t%s\t%s\t%d\t%.3f\t%.3g\t%.4f\t%.5f\t%s\t%s\n", $c["mu_s"], $c["tau_a"] / $c["p_a"],
                   $c["N"], $c["seed"], arrested, t_end, n, sxy / sxx, median(gs, n), median(ph, n), phi_slope,
                   t_peak, (t_settle == "" ? "NA" : t_settle)
        }'
done
}
rows=$(per_run "$@") # all rows first: a run that fails leaves no partial table
if [ "$summary" = 0 ]; then
    printf '%s\n' "$rows"
    exit 0
fi
printf 'mu_s\tratio\tN\truns\tarrested\tslope_median\tslope_min\tslope_max\tslope_above_-1\tgamma_dot_median\tphi_median\tphi_log_slope_median\tt_peak_median\tt_settle_median\n'
printf '%s\n' "$rows" | tail -n +2 | sort -t$'\t' -k1,1g -k3,3n -k2,2g | awk -F'\t' "$stats"'
    function flush() {
        if (!n) return
        m = median(sl, n); lo = sl[1]; hi = sl[n]
        printf "%s\t%s\t%s\t%d\t%d\t%.2f\t%.2f\t%.2f\t%d\t%.3g\t%.4f\t%.4f\t%.4g\t%s\n", key_mu, key_r, key_n, n, arr, m, lo, hi,
               above, median(g, n), median(p, n), median(ps, n), median(tp, n), (ns ? sprintf("%.4g", median(ts, ns)) : "NA")
        n = 0; arr = 0; above = 0; ns = 0
    }
    { key = $1 SUBSEP $2 SUBSEP $3
      if (key != last) { flush(); last = key; key_mu = $1; key_r = $2; key_n = $3 }
      n++; sl[n] = $8; g[n] = $9; p[n] = $10; ps[n] = $11; tp[n] = $12; arr += $5; if ($8 > -1) above++
      if ($13 != "NA") ts[++ns] = $13 }
    END { flush() }'
