#!/usr/bin/env bash
# bench_core against LAMMPS on the standard scene (issue 11), interleaved in one sitting:
# for each cell N:mu_s:threads, LAMMPS (in.shear of ../shared/lammps-bench, OpenMP threads
# via OMP_NUM_THREADS and `-sf omp` when threads > 1) and bench_core (compact kernel) run
# alternately REPEATS times. Prints medians in millions of particle-steps per second and
# their ratio. LAMMPS' rate is N * nrun / (the Loop time of the timed run).
# BENCH_OPTIONS (environment) adds bench_core options (e.g. "--inner-skin 0": one list).
# Usage: LMP=/path/to/lmp bash bench/lammps_ab.sh [REPEATS] [CELLS...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
decks="${LAMMPS_BENCH_DIR:-$root/../shared/lammps-bench}"
lmp="${LMP:?set LMP to the LAMMPS binary}"
repeats=${1:-3}
shift || true
cells=("$@")
[ ${#cells[@]} -gt 0 ] || cells=(10000:0.5:1 10000:0.001:1 1000:0.5:1 10000:0.5:2)
source "$root/bench/lib.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
printf 'N\tmu_s\tthreads\tlammps_Mps\tflowarrest_Mps\tratio\n'
for cell in "${cells[@]}"; do
    IFS=: read -r n mu threads <<< "$cell"
    nrun=$([ "$n" -ge 10000 ] && echo 5000 || echo 20000)
    [ -f "dense_N$n.data" ] || OMP_NUM_THREADS=1 "$lmp" -in "$decks/in.prep" -var N "$n" \
        -log prep.log -screen none
    sf=()
    [ "$threads" -gt 1 ] && sf=(-sf omp -pk omp "$threads")
    : > lmp.rate
    : > fa.rate
    for r in $(seq 1 "$repeats"); do
        OMP_NUM_THREADS=$threads "$lmp" "${sf[@]}" -in "$decks/in.shear" -var N "$n" \
            -var mu "$mu" -var nrun "$nrun" -log shear.log -screen none
        loop=$(grep '^Loop time' shear.log | tail -1 | awk '{print $4}')
        awk -v n="$n" -v s="$nrun" -v t="$loop" 'BEGIN {print n * s / t}' >> lmp.rate
        # shellcheck disable=SC2086 # a word list
        "$bin/bench_core" --n "$n" --mu-s "$mu" --threads "$threads" --steps "$nrun" \
            ${BENCH_OPTIONS:-} 2> /dev/null |
            tail -1 | cut -f6 >> fa.rate
    done
    a=$(median < lmp.rate)
    b=$(median < fa.rate)
    awk -v n="$n" -v mu="$mu" -v t="$threads" -v a="$a" -v b="$b" \
        'BEGIN {printf "%s\t%s\t%s\t%.2f\t%.2f\t%.2f\n", n, mu, t, a/1e6, b/1e6, b/a}'
done
