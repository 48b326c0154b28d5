#!/usr/bin/env bash
# The finite-size test of docs/reproduction.md (session 12-13): at each applied ratio held by
# both record files (one friction), the censored log-normal's mean log arrest time m at the
# small and the large N, and the growth m(large) - m(small) with its standard error
# (sqrt(se_small^2 + se_large^2)) and its size in standard errors. Above mu_c an arrest is a
# finite-size fluctuation, so t_c grows with N; below it, it does not.
# With CONTROL (a ratio held by both files, far below mu_c), also the growth relative to the
# control's (growth - growth_control, its se from both): what t_c does with N at every ratio
# (the collapse from the dilute start, say) cancels, what grows only near mu_c stays.
# Usage: bash bench/size_test.sh SMALL.tsv LARGE.tsv MU_S [BIN] [CONTROL]
set -euo pipefail
export LC_ALL=C # join and sort must agree on the order
small=$1 large=$2 mu_s=$3 bin=${4:-build/bin} control=${5:-}
[ -r "$small" ] || { echo "size_test.sh: cannot read $small" >&2; exit 2; }
[ -r "$large" ] || { echo "size_test.sh: cannot read $large" >&2; exit 2; }
# The records' columns by name (simulate's header), as the scripts of repro/ read them.
header='NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i }
'
# One line per group: ratio n n_arrested m se_m, from postprocess lognormal.
groups() {
    local file=$1
    awk -F'\t' -v f="$mu_s" "$header"'NR > 1 && $c["mu_s"] == f { print $c["tau_a"] / $c["p_a"] }' "$file" |
        sort -gu | while read -r ratio; do
            row=$(awk -F'\t' -v f="$mu_s" -v r="$ratio" "$header"'
                NR == 1 || ($c["mu_s"] == f && sqrt(($c["tau_a"] / $c["p_a"] - r)^2) < 1e-9)' "$file" |
                "$bin/postprocess" lognormal 2> /dev/null | awk 'NR == 3 { print $1, $2, $3, $5 }') ||
                continue
            if [ -n "$row" ]; then echo "$ratio $row"; fi
        done
}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
groups "$small" | sort -k1,1 > "$tmp/small"
groups "$large" | sort -k1,1 > "$tmp/large"
join "$tmp/small" "$tmp/large" | sort -g > "$tmp/joined"
if [ -n "$control" ] && ! awk -v c="$control" '($1 - c)^2 < 1e-18 { found = 1 } END { exit !found }' "$tmp/joined"; then
    echo "size_test.sh: control ratio $control is not held by both files" >&2
    exit 2
fi
awk -v c="$control" '
    { d[NR] = $8 - $4; se[NR] = sqrt($5 * $5 + $9 * $9); line[NR] = $0
      if (c != "" && ($1 - c)^2 < 1e-18) { dc = d[NR]; sec = se[NR] } }
    END {
        OFS = "\t"
        printf "ratio\tsmall_arrested\tsmall_m\tsmall_se\tlarge_arrested\tlarge_m\tlarge_se\tgrowth\tgrowth_se\tgrowth_in_se"
        if (c != "") printf "\tvs_control\tvs_control_se\tvs_control_in_se"
        printf "\n"
        for (k = 1; k <= NR; k++) {
            split(line[k], f, " ")
            printf "%s\t%d/%d\t%.3f\t%.3f\t%d/%d\t%.3f\t%.3f\t%+.3f\t%.3f\t%+.1f", f[1], f[3], f[2],
                   f[4], f[5], f[7], f[6], f[8], f[9], d[k], se[k], (se[k] > 0 ? d[k] / se[k] : 0)
            if (c != "") {
                r = d[k] - dc; rs = sqrt(se[k]^2 + sec^2)
                if ((f[1] - c)^2 < 1e-18) printf "\t--\t--\t--"
                else printf "\t%+.3f\t%.3f\t%+.1f", r, rs, (rs > 0 ? r / rs : 0)
            }
            printf "\n"
        }
    }' "$tmp/joined"
