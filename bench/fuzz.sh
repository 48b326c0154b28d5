#!/usr/bin/env bash
# Fuzzes the input readers with libFuzzer (docs/testing.md, "Fuzzing"): the table reader
# (TSV, CSV, plain numbers: postprocess, tabulate) and the HDF5 run-file readers (simulate
# --resume, postprocess ensemble). Installs clang and libFuzzer from Debian's packages if
# missing, builds the targets with ASan and UBSan into build-fuzz/, seeds each corpus with
# valid inputs, and runs each target for SECONDS (default 60). Crashing inputs are written to
# build-fuzz/crashes/<target>/; keep them as regression inputs under tests/data/fuzz/.
# Usage: bash bench/fuzz.sh [SECONDS]   (FUZZ_TARGETS="table runfile scene" selects targets)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds=${1:-60}
if ! command -v clang++ > /dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a > /dev/null 2>&1; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends clang libfuzzer-14-dev > /dev/null
fi
bash "$root/scripts/build.sh" > /dev/null # for the seed run files
out="$root/build-fuzz"
mkdir -p "$out"
flags=(-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
    -I"$root" -I"${FLOWARREST_BUILD_DIR:-$root/build}/generated" -I/usr/include/eigen3
    -I/usr/include/hdf5/serial -fopenmp)
clang++ "${flags[@]}" "$root/fuzz/table_fuzz.cpp" "$root/apps/table_io.cpp" -o "$out/table_fuzz"
mapfile -t sim_sources < <(ls "$root"/sim/*.cpp)
clang++ "${flags[@]}" "$root/fuzz/runfile_fuzz.cpp" "${sim_sources[@]}" \
    -L/usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5_cpp -lhdf5 -o "$out/runfile_fuzz"
clang++ "${flags[@]}" "$root/fuzz/scene_fuzz.cpp" "$root/apps/simulate_options.cpp" \
    "$root/apps/cli.cpp" "${sim_sources[@]}" -L/usr/lib/x86_64-linux-gnu/hdf5/serial \
    -lhdf5_cpp -lhdf5 -lboost_program_options -o "$out/scene_fuzz"
# Seeds: the repository's tables, and two small run files.
mkdir -p "$out/corpus/table" "$out/corpus/runfile" "$out/corpus/scene"
cp "$root"/tests/data/*.tsv "$out/corpus/table/"
cp "$root"/data/scenes/*.ini "$out/corpus/scene/"
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
"$bin/simulate" --n 20 --t-max 2 --out "$out/corpus/runfile/small.h5" > /dev/null
"$bin/simulate" --n 30 --t-max 4 --mu-s 0 --out "$out/corpus/runfile/frictionless.h5" > /dev/null
# The scene target's dictionary: every option name, so that mutations make keys it knows.
"$bin/simulate" --help | grep -o -- '^  --[a-z-]*' | sed 's/^  --\(.*\)/"\1 = "/' > "$out/scene.dict"
status=0
for target in ${FUZZ_TARGETS:-table runfile scene}; do
    mkdir -p "$out/crashes/$target"
    echo "fuzz.sh: $target for $seconds s" >&2
    dict=()
    [ -f "$out/$target.dict" ] && dict=(-dict="$out/$target.dict")
    "$out/${target}_fuzz" "${dict[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -artifact_prefix="$out/crashes/$target/" "$out/corpus/$target" \
        > "$out/$target.log" 2>&1 || status=1
    tail -3 "$out/$target.log" >&2
done
exit $status
