#!/usr/bin/env bash
# Cell mass W and cell drag against the arrest threshold (docs/simulate.md, "Cell mass, drag
# and the arrest threshold"). N = 1000, mu_s = 1, seed 1, t_max = 2e4, the PRL's threshold
# 1e-9; for each (tau_a, W factor, drag): the simulate record, the first sampled time (every
# 20 tau0, after phi > 0.5) at which gamma_dot fell below 1e-6, 1e-7, 3e-8 and 1e-8, and the
# median gamma_dot over t > 1e4. About 6 minutes on 2 cores. Usage: bash bench/cell_sweep.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh" >&2
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cases="0:1:0 0:0.1:0 0:0.01:0 0:1:0.001 1e-5:1:0 1e-5:0.1:0 1e-5:0.01:0 1e-5:1:0.01"
run_case() {
    IFS=: read -r tau w drag <<< "$1"
    "$bin/simulate" --n 1000 --mu-s 1 --tau "$tau" --seed 1 --t-max 2e4 --cell-mass-factor "$w" \
        --cell-damping "$drag" --sampling linear --sample-interval 20 \
        --timeseries "$work/$1.series" > "$work/$1.rec"
}
export -f run_case
export bin work
printf '%s\n' $cases | xargs -P "${JOBS:-$(nproc)}" -I{} bash -c 'run_case {}'
printf 'tau_a\tW_factor\tdrag\tarrested\tt_c\tmu\tphi\tt_1e-6\tt_1e-7\tt_3e-8\tt_1e-8\tmedian_gamma_dot_after_1e4\n'
for c in $cases; do
    IFS=: read -r tau w drag <<< "$c"
    rec=$(cut -f6,7,9,10 "$work/$c.rec")
    cross=$(awk '!/^#/ && $1 != "t" { if ($5 > 0.5) mob = 1
        if (mob) { if (!a && $2 < 1e-6) a = $1; if (!b && $2 < 1e-7) b = $1
                   if (!c && $2 < 3e-8) c = $1; if (!d && $2 < 1e-8) d = $1 } }
        END { printf "%s\t%s\t%s\t%s", a ? a : "NA", b ? b : "NA", c ? c : "NA", d ? d : "NA" }' "$work/$c.series")
    median=$(awk '!/^#/ && $1 != "t" && $1 > 1e4 { print $2 }' "$work/$c.series" | sort -g |
        awk '{ v[NR] = $1 } END { if (NR) printf "%.2e", v[int((NR + 1) / 2)]; else printf "NA" }')
    printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$tau" "$w" "$drag" "$rec" "$cross" "$median"
done
