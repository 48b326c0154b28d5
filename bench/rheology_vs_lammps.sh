#!/usr/bin/env bash
# The standard scene under steady simple shear in LAMMPS and in flowarrest, the same contact
# model (gran/hooke/history, k_t = 2/7, gamma_n = 0.5, gamma_t = gamma_n / 2), time step and
# preparation protocol (../shared/lammps-bench/in.prep; bench/standard_scene.hpp), each code on
# its own packings (seeds): the mean pressure, shear stress, mu and Z after the start-up,
# averaged over the seeds with the seed-to-seed error (bench/rheology_table.py), for each cell
# N:mu_s:erate:strain. A physics cross-check, not a benchmark: the two codes' runs are
# independent samples of the same steady state, and should agree within their errors.
# Usage: LMP=/path/to/lmp bash bench/rheology_vs_lammps.sh [SKIP] [CELLS...]
#   default SKIP = 0.5 (strain), CELLS = 1000:0.5:1e-3:5 1000:0.001:1e-3:5; env SEEDS="1 2 3 4"
# With RHEOLOGY_REFERENCE=FILE, LAMMPS' row of each cell is also written to FILE (the format of
# tests/data/lammps_rheology.tsv; FILE is replaced), and with RHEOLOGY_SERIES_DIR=DIR both
# codes' time series are kept there.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
decks="${LAMMPS_BENCH_DIR:-$root/../shared/lammps-bench}"
lmp="${LMP:?set LMP to the LAMMPS binary}"
skip=${1:-0.5}
shift || true
cells=("$@")
[ ${#cells[@]} -gt 0 ] || cells=(1000:0.5:1e-3:5 1000:0.001:1e-3:5)
seeds=${SEEDS:-1 2 3 4}
reference=${RHEOLOGY_REFERENCE:-}
series_dir=${RHEOLOGY_SERIES_DIR:-}
[ -z "$reference" ] || reference=$(realpath -m "$reference")
[ -z "$series_dir" ] || { mkdir -p "$series_dir"; series_dir=$(realpath "$series_dir"); }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
if [ -n "$reference" ]; then
    {
        echo "# LAMMPS' steady-shear stresses of the standard scene, the reference of"
        echo "# tests/physics/lammps_rheology_test.cpp; made by SEEDS=\"$seeds\" bench/rheology_vs_lammps.sh $skip (docs/core.md)"
        echo "# with $("$lmp" -h | grep -m1 'Large-scale' | sed 's/^ *//'), one rank, one thread"
        python3 "$root/bench/rheology_table.py" --header
    } > reference.tsv
fi
for cell in "${cells[@]}"; do
    IFS=: read -r n mu erate strain <<< "$cell"
    nrun=$(awk -v g="$strain" -v e="$erate" 'BEGIN {printf "%d", g / (e * 0.02) + 0.5}')
    sample=$(awk -v e="$erate" 'BEGIN {s = int(0.01 / (e * 0.02) + 0.5); print (s < 1 ? 1 : s)}')
    tag="N${n}_mu${mu}_rate${erate}"
    lammps_files=() ours_files=()
    for seed in $seeds; do
        data="dense_N${n}_seed$seed.data"
        [ -f "$data" ] || OMP_NUM_THREADS=1 "$lmp" -in "$decks/in.prep" -var N "$n" \
            -var seed $((4320 + seed)) -var out "$data" -log prep.log -screen none
        OMP_NUM_THREADS=1 "$lmp" -in "$root/bench/lammps/in.rheology" -var N "$n" -var mu "$mu" \
            -var erate "$erate" -var nrun "$nrun" -var sample "$sample" -var data "$data" \
            -log rheo.log -screen none
        # thermo rows between the "Step" header and "Loop time": step strain p pxy Z
        awk 'BEGIN {print "strain\tp\tshear_stress\tZ"}
             /^ *Step/ {on = 1; next} /^Loop time/ {on = 0}
             on && NF == 5 {printf "%s\t%s\t%.9e\t%s\n", $2, $3, -$4, $5}' rheo.log \
            > "lammps_${tag}_seed$seed.tsv"
        "$bin/shear_rheology" --n "$n" --mu-s "$mu" --erate "$erate" --strain "$strain" \
            --sample "$sample" --seed "$seed" > "flowarrest_${tag}_seed$seed.tsv"
        lammps_files+=("lammps_${tag}_seed$seed.tsv")
        ours_files+=("flowarrest_${tag}_seed$seed.tsv")
    done
    echo "# N = $n, mu_s = $mu, erate = $erate, strain $skip to $strain, seeds $seeds"
    python3 "$root/bench/rheology_table.py" "$skip" LAMMPS "$(IFS=,; echo "${lammps_files[*]}")" \
        flowarrest "$(IFS=,; echo "${ours_files[*]}")"
    [ -z "$reference" ] || python3 "$root/bench/rheology_table.py" --row "$n" "$mu" "$erate" \
        "$skip" "$(IFS=,; echo "${lammps_files[*]}")" >> reference.tsv
    [ -z "$series_dir" ] || cp "${lammps_files[@]}" "${ours_files[@]}" "$series_dir/"
done
[ -z "$reference" ] || mv reference.tsv "$reference"
