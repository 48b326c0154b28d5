#!/usr/bin/env bash
# What `--preset fast` saves per run against the default, measured as a ratio in one sitting
# (issue 12): the laptop scene at one friction and ratio, the same seeds, the two presets run
# alternately (default, fast, default, fast, ...) so that the machine's state is shared by
# both. Writes the two record files to OUT_DIR and prints compare_settings.sh's row (errors
# and the cost ratio in steps and in wall time per run, default / fast), then the wall time
# per step of each (median over the seeds) and their ratio.
#   bash bench/preset_cost.sh OUT_DIR [MU_S] [RATIO] [SEEDS...]    (defaults: 1, 0.3, 1-8)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
out=${1:?usage: preset_cost.sh OUT_DIR [MU_S] [RATIO] [SEEDS...]}
mu_s=${2:-1}
ratio=${3:-0.3}
shift $(($# < 3 ? $# : 3))
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=($(seq 1 8))
source "$root/bench/lib.sh"
tau=$(awk -v r="$ratio" 'BEGIN {printf "%.6g", r * 1e-4}')
mkdir -p "$out"
for preset in default fast; do "$bin/simulate" --record-columns > "$out/$preset.tsv.tmp"; done
for seed in "${seeds[@]}"; do
    for preset in default fast; do
        "$bin/simulate" --scene "$root/data/scenes/laptop.ini" --preset "$preset" --mu-s "$mu_s" \
            --tau "$tau" --seed "$seed" >> "$out/$preset.tsv.tmp"
    done
done
for preset in default fast; do mv "$out/$preset.tsv.tmp" "$out/$preset.tsv"; done
bash "$root/bench/compare_settings.sh" "$out/default.tsv" "$out/fast.tsv"
per_step() { awk -F'\t' 'NR > 1 { print $13 / $12 * 1e6 }' "$1" | median; }
a=$(per_step "$out/default.tsv")
b=$(per_step "$out/fast.tsv")
awk -v a="$a" -v b="$b" 'BEGIN {printf "wall per step (us, median): default %.2f, fast %.2f, ratio fast / default %.3f\n", a, b, b / a}'
