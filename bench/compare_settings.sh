#!/usr/bin/env bash
# A cheaper setting against the reference on the same seeds (issue 12): two files of simulate
# records (the same scene, ratio and seeds, one knob changed). Prints one TSV row: runs and
# arrested of each; phi and mu of the arrested runs (reference mean with its 95% interval,
# candidate mean, and whether it lies inside); the median and log-spread of t_c; the exact
# two-sample KS distance of t_c with its p-value (postprocess ks); the cost ratio in steps
# and in wall time per run (reference / candidate).
# Usage: bash bench/compare_settings.sh REFERENCE.tsv CANDIDATE.tsv
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
ref=${1:?usage: compare_settings.sh REFERENCE.tsv CANDIDATE.tsv}
cand=${2:?usage: compare_settings.sh REFERENCE.tsv CANDIDATE.tsv}
ks=$("$bin/postprocess" ks "$ref" "$cand" | awk -F'\t' 'NR == 3 { print $5 "\t" $6 }')
stats() { # FILE -> n arrested phi_mean phi_se mu_mean mu_se median_tc sd_log_tc steps wall
    awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        { n++; steps += $c["steps"]; wall += $c["wall_s"]
          if ($c["arrested"] == 1) { a++; p[a] = $c["phi"]; m[a] = $c["mu"]; t[a] = $c["t_c"] } }
        END {
            for (k = 1; k <= a; k++) { sp += p[k]; sm += m[k]; sl += log(t[k]) }
            mp = sp / a; mm = sm / a; ml = sl / a
            for (k = 1; k <= a; k++) { vp += (p[k] - mp)^2; vm += (m[k] - mm)^2; vl += (log(t[k]) - ml)^2 }
            # median of t_c
            for (i = 1; i <= a; i++) for (j = i + 1; j <= a; j++) if (t[j] < t[i]) { x = t[i]; t[i] = t[j]; t[j] = x }
            med = (a % 2) ? t[(a + 1) / 2] : (t[a / 2] + t[a / 2 + 1]) / 2
            printf "%d %d %.5f %.5f %.4f %.4f %.0f %.3f %.0f %.1f\n", n, a, mp, sqrt(vp / (a - 1) / a),
                mm, sqrt(vm / (a - 1) / a), med, sqrt(vl / (a - 1)), steps, wall
        }' "$1"
}
read -r rn ra rp rpse rm rmse rmed rsl rsteps rwall <<< "$(stats "$ref")"
read -r cn ca cp cpse cm cmse cmed csl csteps cwall <<< "$(stats "$cand")"
printf 'runs\tarrested\tphi_ref [95%%]\tphi\tinside\tmu_ref [95%%]\tmu\tinside\tmedian_tc ref/cand\tsd_ln_tc ref/cand\tks_D\tks_p\tsteps_ratio\twall_ratio\n'
awk -v rn="$rn" -v ra="$ra" -v cn="$cn" -v ca="$ca" -v rp="$rp" -v rpse="$rpse" -v cp="$cp" \
    -v rm="$rm" -v rmse="$rmse" -v cm="$cm" -v rmed="$rmed" -v cmed="$cmed" -v rsl="$rsl" \
    -v csl="$csl" -v ks="$ks" -v rs="$rsteps" -v cs="$csteps" -v rw="$rwall" -v cw="$cwall" 'BEGIN {
    split(ks, k, "\t")
    inside_p = (cp >= rp - 1.96 * rpse && cp <= rp + 1.96 * rpse) ? "yes" : "no"
    inside_m = (cm >= rm - 1.96 * rmse && cm <= rm + 1.96 * rmse) ? "yes" : "no"
    printf "%d/%d\t%d/%d\t%.4f [%.4f, %.4f]\t%.4f\t%s\t%.4f [%.4f, %.4f]\t%.4f\t%s\t%.0f/%.0f\t%.3f/%.3f\t%.3f\t%.3g\t%.2f\t%.2f\n",
        rn, cn, ra, ca, rp, rp - 1.96 * rpse, rp + 1.96 * rpse, cp, inside_p,
        rm, rm - 1.96 * rmse, rm + 1.96 * rmse, cm, inside_m, rmed, cmed, rsl, csl, k[1], k[2],
        (rs / rn) / (cs / cn), (rw / rn) / (cw / cn) }'
