#!/usr/bin/env bash
# The stress-control modes side by side (docs/simulate.md, "Choosing the stress control").
# N = 1000, the laptop scene (p_a = 1e-4, threshold 1e-7). For each candidate cell:
#   flow:    mu_s = 1, tau_a = 0.5 p_a and mu_s = 0.001, tau_a = 0.3 p_a, seed 1, t_max 2e4
#   group:   mu_s = 1, tau_a = GROUP_TAU (0.25 p_a; 0.1 p_a for pk2, whose mu is ~2.6 tau_a/p_a),
#            seeds 1-4, t_max 3e4, held 5000 tau0 past t_c for the noise floor
#   density: mu_s = 1, seed 1, tau_a = 0 and 0.1 p_a (with the group's seed 1 and the flow)
# and, for the quenched candidates, bench/quench_bias on the two flows (second half of the
# run). About 50 minutes on 2 cores. Usage: bash bench/control_modes.sh [OUT_DIR] (the series
# are kept in OUT_DIR; a second call skips the runs already there and only remakes the table).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh" >&2
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
work="${1:-$(mktemp -d)}"
mkdir -p "$work"
scene="$root/data/scenes/laptop.ini"
# name | simulate options | group tau_a / p_a
candidates=(
    "pk2_old_default|--control pk2 --cell-mass-factor 1 --volume-quench off --volume-damping 0 --arrest-rate deviatoric --arrest-criterion first_crossing|0.1"
    "cauchy|--control cauchy --cell-mass-factor 1 --volume-quench off --volume-damping 0 --arrest-rate full --arrest-criterion sustained|0.25"
    "mixed_W1|--control mixed --cell-mass-factor 1 --volume-quench off --volume-damping 0 --arrest-rate full --arrest-criterion sustained|0.25"
    "mixed_W1_first|--control mixed --cell-mass-factor 1 --volume-quench first --volume-quench-count 1 --volume-damping 0 --arrest-rate full --arrest-criterion sustained|0.25"
    "mixed_W0.3_first|--control mixed --cell-mass-factor 0.3 --volume-quench first --volume-quench-count 1 --volume-damping 0 --arrest-rate full --arrest-criterion sustained|0.25"
    "mixed_W0.1_first|--control mixed --cell-mass-factor 0.1 --volume-quench first --volume-quench-count 1 --volume-damping 0 --arrest-rate full --arrest-criterion sustained|0.25"
    "mixed_W0.3_first_damped|--control mixed --cell-mass-factor 0.3 --volume-quench first --volume-quench-count 1 --volume-damping 0.05 --arrest-rate full --arrest-criterion sustained|0.25"
    "default|--control mixed --cell-mass-factor 0.3 --volume-mass-factor 1 --volume-quench first --volume-quench-count 2 --volume-damping 0 --arrest-rate deviatoric --arrest-criterion sustained --sustain-time 100|0.25"
    "mixed_Wv0.1|--control mixed --cell-mass-factor 0.3 --volume-mass-factor 0.1 --volume-quench first --volume-quench-count 2 --volume-damping 0 --arrest-rate deviatoric --arrest-criterion sustained --sustain-time 100|0.25"
    "mixed_Wv0.01|--control mixed --cell-mass-factor 0.3 --volume-mass-factor 0.01 --volume-quench first --volume-quench-count 2 --volume-damping 0 --arrest-rate deviatoric --arrest-criterion sustained --sustain-time 100|0.25"
    "mixed_Wv0.001|--control mixed --cell-mass-factor 0.3 --volume-mass-factor 0.001 --volume-quench first --volume-quench-count 2 --volume-damping 0 --arrest-rate deviatoric --arrest-criterion sustained --sustain-time 100|0.25"
)
jobs_file="$work/jobs"
: > "$jobs_file"
for c in "${candidates[@]}"; do
    IFS='|' read -r name opts group <<< "$c"
    printf '%s\n' "$opts" > "$work/$name.options"
    add() { # key mu_s tau/p seed t_max hold
        local tau
        tau=$(awk -v r="$3" 'BEGIN { printf "%g", r * 1e-4 }')
        echo "$bin/simulate --scene $scene $opts --mu-s $2 --tau $tau --seed $4 --t-max $5 --hold-time $6 --sampling linear --sample-interval 20 --timeseries $work/$name.$1.series > $work/$name.$1.rec 2> $work/$name.$1.err" >> "$jobs_file"
    }
    add flow_mu1 1 0.5 1 2e4 0
    add flow_mu0.001 0.001 0.3 1 2e4 0
    for s in 1 2 3 4; do add "group_$s" 1 "$group" "$s" 3e4 5000; done
    add density_0 1 0 1 2e4 0
    add density_0.1 1 0.1 1 2e4 0
    quench=$(sed -n 's/.*--volume-quench \([^ ]*\).*/\1/p' <<< "$opts")
    if [ "$quench" != off ]; then
        w=$(sed -n 's/.*--cell-mass-factor \([^ ]*\).*/\1/p' <<< "$opts"); w=${w:-1}
        damp=$(sed -n 's/.*--volume-damping \([^ ]*\).*/\1/p' <<< "$opts"); damp=${damp:-0}
        count=$(sed -n 's/.*--volume-quench-count \([^ ]*\).*/\1/p' <<< "$opts"); count=${count:-2}
        wv=$(sed -n 's/.*--volume-mass-factor \([^ ]*\).*/\1/p' <<< "$opts"); wv=${wv:-1}
        echo "$bin/quench_bias 1 0.5 1 $w $wv 2e4 1000 $quench $damp $count > $work/$name.bias_mu1" >> "$jobs_file"
        echo "$bin/quench_bias 0.001 0.3 1 $w $wv 2e4 1000 $quench $damp $count > $work/$name.bias_mu0.001" >> "$jobs_file"
    fi
done
# Skip what a previous call into the same OUT_DIR already produced (resumable).
while read -r job; do
    target=$(awk '{ for (i = 1; i < NF; i++) if ($i == ">") { print $(i + 1); exit } }' <<< "$job")
    [ -s "$target" ] || printf '%s\n' "$job"
done < "$jobs_file" | xargs -P "${JOBS:-$(nproc)}" -I{} sh -c '{}'
"${PYTHON:-/usr/bin/python3}" "$root/bench/control_modes_table.py" "$work" "${candidates[@]%%|*}"
