#!/usr/bin/env bash
# The tables, fits, figures and comparison of a scale from a file of records alone (a
# committed runs.tsv, e.g. docs/results/laptop_mixed/runs.tsv), without the run files: each record
# is put where the scale's run would write it, then the pipeline runs on the runs present
# (make DONE_ONLY=1 STAMPS_FROZEN=1, every output but Fig. 2, which needs the time series). Records are matched to the scale's runs by
# (mu_s, tau_a, seed); a record outside the scale is reported and left out, so widen the
# scale (TAUS_..., SEEDS_... on the command line) to take it in.
#   bash repro/tables_from_records.sh SCALE RUNS.tsv OUT BIN [MAKE_VARIABLE=VALUE...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
scale=${1:?usage: tables_from_records.sh SCALE RUNS.tsv OUT BIN [VAR=VALUE...]}
records=${2:?usage: tables_from_records.sh SCALE RUNS.tsv OUT BIN [VAR=VALUE...]}
out=${3:?usage: tables_from_records.sh SCALE RUNS.tsv OUT BIN [VAR=VALUE...]}
bin=${4:?usage: tables_from_records.sh SCALE RUNS.tsv OUT BIN [VAR=VALUE...]}
shift 4
mk=(make -s -C "$root/repro" "SCALE=$scale" "OUT=$out" "BIN=$bin" "$@")
mkdir -p "$out"
"${mk[@]}" print-frictions > "$out/frictions.tmp"
"${mk[@]}" print-runs > "$out/paths.tmp"
"${mk[@]}" stamps
# friction name -> mu_s; path .../runs/<friction>/<tau>/<seed>.tsv -> key (mu_s, tau, seed)
awk -F'\t' -v out="$out" '
    FILENAME ~ /frictions.tmp$/ { split($0, f, " "); mu[f[1]] = f[2]; next }
    FILENAME ~ /paths.tmp$/ {
        n = split($0, part, "/"); seed = part[n]; sub(/\.tsv$/, "", seed)
        key = sprintf("%.10g|%.10g|%d", mu[part[n - 2]], part[n - 1], seed)
        path[key] = $0; next }
    /^#/ { next }
    !header { for (i = 1; i <= NF; i++) c[$i] = i; header = 1; next }
    { key = sprintf("%.10g|%.10g|%d", $c["mu_s"], $c["tau_a"], $c["seed"])
      if (key in path) { p = path[key]; d = p; sub(/\/[^\/]*$/, "", d)
          system("mkdir -p " d); print > p; close(p); placed++ }
      else { missing++; if (missing <= 5) printf "tables_from_records.sh: no run of the scale for mu_s %s, tau_a %s, seed %s: left out\n", $c["mu_s"], $c["tau_a"], $c["seed"] > "/dev/stderr" } }
    END { printf "tables_from_records.sh: %d records placed, %d left out\n", placed, missing > "/dev/stderr" }
' "$out/frictions.tmp" "$out/paths.tmp" "$records"
rm -f "$out/frictions.tmp" "$out/paths.tmp"
# Everything of `make all` but Fig. 2 and, unless T0_RANGE=... is given, the fits with t0 in the
# measured collapse, which read the runs' time series (not in the records).
"${mk[@]}" DONE_ONLY=1 STAMPS_FROZEN=1 NO_SERIES=1 \
    "$out/groups.tsv" "$out/table.tsv" "$out/table.md" "$out/table_lognormal.tsv" \
    "$out/compare.md" "$out/fig3.png" "$out/fig4.png" "$out/fig5.png"
