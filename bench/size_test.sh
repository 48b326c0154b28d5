#!/usr/bin/env bash
# The finite-size test of docs/reproduction.md (session 12-13): at each applied ratio held by
# both record files (one friction), the censored log-normal's mean log arrest time m at the
# small and the large N, and the growth m(large) - m(small) with its standard error
# (sqrt(se_small^2 + se_large^2)) and its size in standard errors. Above mu_c an arrest is a
# finite-size fluctuation, so t_c grows with N; below it, it does not.
# Usage: bash bench/size_test.sh SMALL.tsv LARGE.tsv MU_S [BIN]
set -euo pipefail
export LC_ALL=C # join and sort must agree on the order
small=$1 large=$2 mu_s=$3 bin=${4:-build/bin}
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
join "$tmp/small" "$tmp/large" | sort -g |
    awk 'BEGIN { OFS = "\t"; print "ratio", "small_arrested", "small_m", "small_se", "large_arrested",
                 "large_m", "large_se", "growth", "growth_se", "growth_in_se" }
         { d = $8 - $4; se = sqrt($5 * $5 + $9 * $9)
           printf "%s\t%d/%d\t%.3f\t%.3f\t%d/%d\t%.3f\t%.3f\t%+.3f\t%.3f\t%+.1f\n",
                  $1, $3, $2, $4, $5, $7, $6, $8, $9, d, se, (se > 0 ? d / se : 0) }'
