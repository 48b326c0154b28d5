#!/usr/bin/env bash
# ensemble.tsv as the Markdown tables of docs/reproduction.md, one per friction: the applied
# ratio, the measured mu of the arrested runs, runs and arrests, the mean t_c of the arrested
# runs and Delta = std/mean with their BCa 95% intervals, the censored log-normal mean with
# its 95% interval, and phi at arrest.
# Usage: bash repro/ensemble_md.sh ENSEMBLE.tsv
set -euo pipefail
file=${1:?usage: ensemble_md.sh ENSEMBLE.tsv}
[ -s "$file" ] || { echo "ensemble_md.sh: $file: no such file or empty" >&2; exit 2; }
awk -F'\t' '
/^#/ { next }
!h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
{
    if ($c["mu_s"] != last) {
        printf "%s**mu_s = %s**\n\n| ratio | mu (arrested) | runs | arrested | tbar [95%% BCa] | Delta [95%% BCa] | censored log-normal mean [95%%] | phi |\n|---|---|---|---|---|---|---|---|\n", (NR > 3 ? "\n" : ""), $c["mu_s"]
        last = $c["mu_s"]
    }
    ratio = $c["tau_a"] / 1e-4
    if ($c["n_arrested"] + 0 == 0) {
        printf "| %.3f | -- | %d | 0 | -- | -- | -- | -- |\n", ratio, $c["n"]
        next
    }
    ln = ($c["ln_mean"] == "NA") ? "--" : sprintf("%.0f [%.0f, %.0f]", $c["ln_mean"], $c["ln_mean_lo"], $c["ln_mean_hi"])
    tb = ($c["tbar_lo"] == "NA") ? sprintf("%.0f", $c["tbar"]) : sprintf("%.0f [%.0f, %.0f]", $c["tbar"], $c["tbar_lo"], $c["tbar_hi"])
    de = ($c["delta_lo"] == "NA") ? "--" : sprintf("%.2f [%.2f, %.2f]", $c["delta"], $c["delta_lo"], $c["delta_hi"])
    printf "| %.3f | %.3f | %d | %d | %s | %s | %s | %.4f |\n", ratio, $c["mu"], $c["n"], $c["n_arrested"], tb, de, ln, $c["phi"]
}' "$file"
