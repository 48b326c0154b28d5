#!/usr/bin/env bash
# The divergence fit at each system size (docs/reproduction.md, session 18): for each set of
# records (one N), the runs at MU_S with applied ratio tau_a/p_a in [RATIO_LO, RATIO_HI] are
# grouped (`postprocess ensemble`) and fitted (`postprocess powerlaw`) both ways: the PRL's
# (mean t_c of the arrested runs, BCa intervals as weights, groups with at least half
# arrested) and the censored log-normal mean (profile intervals as weights, every group with an
# upper limit). The same ratio window at every N, so that the sizes are compared on equal terms.
# Prints one TSV row per size and estimator: N, estimator, points, mu_c, its 95% profile
# interval, alpha +- se, t0, chi2/dof, dof, status.
# Usage: bash bench/fit_by_size.sh MU_S RATIO_LO RATIO_HI BIN N=RECORDS[,RECORDS...] ...
#   RESAMPLES (environment, default 2000): bootstrap resamples of the group means.
set -euo pipefail
[ $# -ge 5 ] || { echo "usage: fit_by_size.sh MU_S RATIO_LO RATIO_HI BIN N=RECORDS[,RECORDS...] ..." >&2; exit 2; }
mu_s=$1 lo=$2 hi=$3 bin=$4
shift 4
for spec in "$@"; do # every input checked before the first line is printed
    [ "${spec%%=*}" != "$spec" ] || { echo "fit_by_size.sh: '$spec' is not N=RECORDS" >&2; exit 2; }
    IFS=, read -r -a list <<< "${spec#*=}"
    for f in "${list[@]}"; do
        [ -r "$f" ] || { echo "fit_by_size.sh: cannot read $f" >&2; exit 2; }
    done
done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
printf 'N\testimator\tpoints\tmu_c\tmu_c_lo\tmu_c_hi\talpha\talpha_se\tt0\treduced_chi2\tdof\tstatus\n'
for spec in "$@"; do
    n=${spec%%=*} files=${spec#*=}
    IFS=, read -r -a list <<< "$files"
    # One header, then the rows of every file at this friction and in the window (columns by name).
    awk -F'\t' -v f="$mu_s" -v lo="$lo" -v hi="$hi" '
        FNR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; if (NR == 1) print; next }
        $c["mu_s"] == f { r = $c["tau_a"] / $c["p_a"]; if (r >= lo - 1e-12 && r <= hi + 1e-12) print }' \
        "${list[@]}" > "$tmp/runs.tsv"
    "$bin/postprocess" ensemble --resamples "${RESAMPLES:-2000}" "$tmp/runs.tsv" > "$tmp/ens.tsv"
    for estimator in arrested_mean lognormal_mean; do
        if [ "$estimator" = lognormal_mean ]; then
            args=(--tbar-column ln_mean --lo-column ln_mean_lo --hi-column ln_mean_hi --min-arrested-fraction 0)
        else
            args=()
        fi
        # A failed fit exits 1 and still prints its row (status, message): keep it.
        "$bin/postprocess" powerlaw "${args[@]}" "$tmp/ens.tsv" > "$tmp/fit.tsv" || true
        awk -F'\t' -v n="$n" -v e="$estimator" '
            /^#/ { next }
            !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
            { OFS = "\t"; print n, e, $c["n"], $c["mu_c"], $c["mu_c_lo"], $c["mu_c_hi"], $c["alpha"],
                  $c["se_alpha"], $c["t0"], $c["reduced_chi2"], $c["dof"], $c["status"] }' "$tmp/fit.tsv"
    done
done
