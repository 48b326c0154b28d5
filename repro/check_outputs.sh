#!/usr/bin/env bash
# Checks that a pipeline run produced every figure (PNG and PDF, non-empty) and the table
# (TSV with one row per friction, Markdown). Usage: repro/check_outputs.sh SCALE
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/repro/out/${1:-smoke}"
status=0
for f in fig2 fig3 fig4 fig5; do
    for ext in png pdf; do
        if [ ! -s "$out/$f.$ext" ]; then echo "check_outputs: missing or empty $out/$f.$ext" >&2; status=1; fi
    done
done
for f in table.tsv table.md ensemble.tsv powerlaw.tsv runs.tsv flow_state.tsv boundary_flow.tsv boundary_arrest.tsv \
         collapse_time.tsv powerlaw_t0.tsv table_t0.tsv table_t0.md powerlaw_t0_arrested.tsv table_t0_arrested.tsv; do
    if [ ! -s "$out/$f" ]; then echo "check_outputs: missing or empty $out/$f" >&2; status=1; fi
done
frictions=$(tail -n +3 "$out/table.tsv" | wc -l)
if [ "$frictions" -lt 2 ]; then echo "check_outputs: table.tsv has $frictions friction rows" >&2; status=1; fi
# The statistics redone from the records alone (repro/tables_from_records.sh) must give the
# same tables as the pipeline that made the runs.
# With the pipeline's measured collapse given as T0_RANGE, so are the fits with t0 in it.
redo=$(mktemp -d)
t0_range=$(bash "$root/repro/collapse_time.sh" --t0-range "$out/flow_state.tsv")
if bash "$root/repro/tables_from_records.sh" "${1:-smoke}" "$out/runs.tsv" "$redo" \
        "${FLOWARREST_BUILD_DIR:-$root/build}/bin" T0_RANGE="$t0_range" > "$redo.log" 2>&1; then
    for f in groups.tsv ensemble.tsv powerlaw.tsv table.tsv table.md powerlaw_t0.tsv table_t0.tsv table_t0.md \
             powerlaw_t0_arrested.tsv table_t0_arrested.tsv compare.md; do
        if ! cmp -s <(grep -v '^#' "$out/$f") <(grep -v '^#' "$redo/$f"); then
            echo "check_outputs: $f redone from runs.tsv differs from the pipeline's" >&2
            status=1
        fi
    done
else
    echo "check_outputs: repro/tables_from_records.sh failed (log: $redo.log)" >&2
    status=1
fi
rm -rf "$redo"
# And from the same file through records mode (make RECORDS=FILE records), which takes any
# records, not only the scale's runs.
redo=$(mktemp -d)
if make -s -C "$root/repro" SCALE="${1:-smoke}" RECORDS="$out/runs.tsv" OUT="$redo" T0_RANGE="$t0_range" \
        BIN="${FLOWARREST_BUILD_DIR:-$root/build}/bin" records > "$redo.log" 2>&1; then
    for f in ensemble.tsv table.tsv table_lognormal.tsv table_t0.tsv table_t0.md table_t0_arrested.tsv compare.md fig3.png fig4.png fig5.png; do
        [ -s "$redo/$f" ] || { echo "check_outputs: records mode made no $f" >&2; status=1; }
    done
    if ! cmp -s <(grep -v '^#' "$out/table.tsv") <(grep -v '^#' "$redo/table.tsv"); then
        echo "check_outputs: table.tsv from records mode differs from the pipeline's" >&2
        status=1
    fi
else
    echo "check_outputs: make RECORDS=... records failed (log: $redo.log)" >&2
    status=1
fi
rm -rf "$redo"
[ $status -eq 0 ] && echo "check_outputs: all figures and the table are in $out" >&2
exit $status
