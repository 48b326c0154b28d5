#!/usr/bin/env bash
# The divergence exponent alpha with mu_c held at a critical point measured another way
# (issue 10): postprocess powerlaw --fix-mu-c at the low end, the middle and the high end of
# that value's interval, for both means of an ensemble table (the PRL's mean t_c of the
# arrested runs, and the censored log-normal mean, as in repro/Makefile). The uncertainty of
# the held mu_c is carried by the refits at its ends: `interval` is the union of the three
# fits' profile-likelihood intervals of alpha (powerlaw's alpha_lo/hi with --pdg-scale: the
# threshold z^2 max(1, chi^2/dof), as for the campaign's interval of mu_c, so a poor fit
# widens it), so it holds both the fit's error and mu_c's. (Before session 20 it was the
# union of alpha +- z S se_alpha, which misplaces the limits where t0 sits on its bound.)
# With --hold t0 the held parameter is t0 instead (powerlaw --fix-t0; mu_c is fitted): t0
# measured another way, as the end of the collapse from the dilute start (repro/flow_state.sh's
# t_peak and t_settle; docs/reproduction.md, session 20).
#   bash bench/alpha_at_mu_c.sh [--hold mu_c|t0] ENSEMBLE.tsv MU_S=LO:MID:HI [MU_S=LO:MID:HI ...] [BIN]
# e.g. bash bench/alpha_at_mu_c.sh docs/results/laptop_cauchy/ensemble.tsv 1=0.351:0.355:0.359
#      bash bench/alpha_at_mu_c.sh --hold t0 ensemble.tsv 1=562:680:794
# Output: TSV, one row per (mu_s, mean, held mu_c), then the interval row per (mu_s, mean)
# (its upper end "open" when a profile has no upper limit up to alpha = 20).
set -euo pipefail
usage() { echo "usage: alpha_at_mu_c.sh [--hold mu_c|t0] ENSEMBLE.tsv MU_S=LO:MID:HI [...] [BIN]" >&2; exit 2; }
hold=mu_c
if [ "${1:-}" = --hold ]; then
    hold=${2:-}
    [ "$hold" = mu_c ] || [ "$hold" = t0 ] || { echo "alpha_at_mu_c.sh: --hold takes mu_c or t0, not '$hold'" >&2; usage; }
    shift 2
fi
fix=--fix-mu-c
[ "$hold" = t0 ] && fix=--fix-t0
ensemble=${1:-}
[ -n "$ensemble" ] && [ -r "$ensemble" ] || { echo "alpha_at_mu_c.sh: ENSEMBLE '${ensemble}' cannot be read" >&2; usage; }
shift
specs=()
bin=
for a in "$@"; do
    if [[ "$a" == *=*:*:* ]]; then specs+=("$a"); else bin=$a; fi
done
[ "${#specs[@]}" -ge 1 ] || { echo "alpha_at_mu_c.sh: no MU_S=LO:MID:HI given" >&2; usage; }
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin=${bin:-$root/build/bin}
pp="$bin/postprocess"
[ -x "$pp" ] || { echo "alpha_at_mu_c.sh: $pp is not an executable (build first, or pass BIN)" >&2; exit 2; }

printf 'mu_s\tmean\t%s\tn\talpha\tse_alpha\tt0\treduced_chi2\tstatus\texcluded\talpha_lo\talpha_hi\n' "$hold"
for spec in "${specs[@]}"; do
    mu_s=${spec%%=*}
    IFS=: read -r lo mid hi <<< "${spec#*=}"
    for mean in arrested lognormal; do
        if [ "$mean" = arrested ]; then cols=(); else
            cols=(--tbar-column ln_mean --lo-column ln_mean_lo --hi-column ln_mean_hi --min-arrested-fraction 0); fi
        rows=$(for mc in "$lo" "$mid" "$hi"; do
            # The other frictions of the table get the same value (unused rows below).
            "$pp" powerlaw "${cols[@]}" --pdg-scale "$fix" "$mc" "$ensemble" 2>/dev/null |
                awk -F'\t' -v s="$mu_s" -v m="$mean" -v mc="$mc" '
                    /^#/ { next }
                    $1 == "mu_s" { for (i = 1; i <= NF; i++) c[$i] = i; next }
                    $c["mu_s"] == s { printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n", s, m, mc, $c["n"],
                        $c["alpha"], $c["se_alpha"], $c["t0"], $c["reduced_chi2"], $c["status"], $c["excluded"],
                        $c["alpha_lo"], $c["alpha_hi"] }'
        done)
        [ -n "$rows" ] || { echo "alpha_at_mu_c.sh: no fit for mu_s = $mu_s in $ensemble" >&2; exit 1; }
        printf '%s\n' "$rows"
        printf '%s\n' "$rows" | awk -F'\t' -v s="$mu_s" -v m="$mean" '
            { ok = ok && $9 == "ok" && $11 != "NA"
              if (NR == 1 || $11 < lo) lo = $11
              if ($12 == "NA") open = 1; else if (NR == 1 || $12 > hi) hi = $12
              if (NR == 2) a = $5 }
            BEGIN { ok = 1; open = 0 }
            END { if (ok) printf "%s\t%s\tinterval\t\t%.3f\t[%.3f, %s]\t\t\tok\t\t\t\n", s, m, a, lo, (open ? "open" : sprintf("%.3f", hi))
                  else printf "%s\t%s\tinterval\t\tNA\tNA\t\t\tnot every fit ok\t\t\t\n", s, m }'
    done
done
