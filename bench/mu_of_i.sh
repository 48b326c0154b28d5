#!/usr/bin/env bash
# Steady flows above mu_c and the mu(I) rheology they trace (issue 10's independent estimate
# of the critical state): simulate at stress ratios above mu_c (laptop scene, one friction),
# each run's strain rate, pressure and phi averaged over its steady part (t >= SKIP), the
# inertial number I = gamma_dot d sqrt(rho_p / p) (d = 1, rho_p = 6 / (pi <D^3>)), and the
# fits the field uses (GDR MiDi 2004; Jop, Forterre, Pouliquen 2006; da Cruz et al. 2005):
#   mu(I) = mu_1 + (mu_2 - mu_1) / (1 + I_0 / I)        phi(I) = phi_1 - b I
# mu_1 and phi_1 (the I -> 0 limits) are where steady flow stops, to set beside the arrest
# study's mu_c and phi_c. Runs that arrest are listed and left out of the fit, and so are
# flows above I_MAX (default 0.5: the dense regime of those fits; above it the flow dilates
# towards a gas, phi 0.33 at I = 1.3).
#   bash bench/mu_of_i.sh OUT_DIR MU_S RATIO...     (env: SEEDS="1 2", T_MAX=12000, SKIP=4000,
#                                                    N=1000, I_MAX=0.5,
#                                                    SCENE=data/scenes/laptop.ini,
#                                                    OPTIONS="--gamma-n 0.609", TAG=en0.5)
# OPTIONS are passed to every simulate run (a variant of the scene); TAG names the variant's
# files, so that variants share OUT_DIR without mixing.
# Resumable: a run whose time series exists in OUT_DIR is not run again.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
out=${1:?usage: mu_of_i.sh OUT_DIR MU_S RATIO...}
mu_s=${2:?usage: mu_of_i.sh OUT_DIR MU_S RATIO...}
shift 2
[ $# -gt 0 ] || { echo "mu_of_i.sh: no ratios given" >&2; exit 2; }
seeds=${SEEDS:-1 2}
t_max=${T_MAX:-12000}
skip=${SKIP:-4000}
i_max=${I_MAX:-0.5}
n=${N:-1000}
scene=${SCENE:-$root/data/scenes/laptop.ini}
options=${OPTIONS:-}
tag=${TAG:+_$TAG}
[ -z "$options" ] || [ -n "$tag" ] || { echo "mu_of_i.sh: OPTIONS given without a TAG" >&2; exit 2; }
p_a=1e-4
mkdir -p "$out"
for ratio in "$@"; do
    tau=$(awk -v r="$ratio" -v p="$p_a" 'BEGIN {printf "%.6g", r * p}')
    for seed in $seeds; do
        base="$out/mu${mu_s}${tag}_ratio${ratio}_n${n}_seed${seed}"
        [ -s "$base.tsv" ] && continue
        "$bin/simulate" --scene "$scene" --n "$n" --mu-s "$mu_s" --tau "$tau" --seed "$seed" \
            --t-max "$t_max" $options --sampling linear --sample-interval 20 --timeseries "$base.series.tmp" \
            > "$base.record.tmp"
        mv "$base.series.tmp" "$base.series.tsv"
        mv "$base.record.tmp" "$base.tsv"
    done
done
table="$out/mu_of_i_mu${mu_s}${tag}_n${n}.tsv"
{
    printf 'ratio\tseed\tarrested\tI\tI_se\tphi\tmu_measured\tp\tsamples\n'
    for ratio in "$@"; do
        for seed in $seeds; do
            base="$out/mu${mu_s}${tag}_ratio${ratio}_n${n}_seed${seed}"
            arrested=$(cut -f6 "$base.tsv")
            # mean over t >= skip; the error of I from 10 consecutive blocks
            awk -F'\t' -v skip="$skip" -v r="$ratio" -v s="$seed" -v a="$arrested" '
                /^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
                $c["t"] >= skip { k++; g[k] = $c["gamma_dot"]; P[k] = $c["p"]; f[k] = $c["phi"]; m[k] = $c["mu"] }
                END {
                    rho = 6 / (3.141592653589793 * 1.01)
                    for (j = 1; j <= k; j++) { I[j] = g[j] * sqrt(rho / P[j]); sI += I[j]; sf += f[j]; sm += m[j]; sp += P[j] }
                    b = int(k / 10)
                    for (q = 0; q < 10; q++) { x = 0; for (j = q * b + 1; j <= (q + 1) * b; j++) x += I[j]; B[q] = x / b; sb += B[q] }
                    mb = sb / 10; for (q = 0; q < 10; q++) v += (B[q] - mb)^2
                    printf "%s\t%s\t%s\t%.6g\t%.2g\t%.5f\t%.4f\t%.4g\t%d\n", r, s, a, sI / k, sqrt(v / 9 / 10), sf / k, sm / k, sp / k, k }' \
                "$base.series.tsv"
        done
    done
} > "$table.tmp"
mv "$table.tmp" "$table"
cat "$table"
# The fits, over the runs that kept flowing (bench/mu_of_i_fit.sh).
bash "$root/bench/mu_of_i_fit.sh" "$table" "$i_max"
