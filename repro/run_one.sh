#!/usr/bin/env bash
# One run of the pipeline, as the Makefile and the Slurm back end call it (repro/Makefile,
# repro/slurm.sh):
#   run_one.sh TSV STAMP SCENE BIN -- SIMULATE_ARGS...
# writes TSV (the record), TSV minus .tsv + .h5 (the run file) and .series.tsv. Idempotent:
# a record newer than its stamp and scene means done, and nothing runs. A run file newer than
# them without a record is an interrupted run (SIGTERM/SIGINT wrote its checkpoint, exit 3),
# and is resumed bit for bit instead of restarted. The record appears atomically (.tmp, then
# rename); a failure leaves TSV.exit holding simulate's exit code (3 = interrupted,
# resumable; 1 or 2 = failed) for the Slurm back end's status.
#   run_one.sh TSV STAMP SCENE BIN --extend T_MAX
# continues the censored run of TSV to T_MAX from its run file (the adaptive campaign's
# extensions; done when the record's t_max has reached T_MAX).
set -u
tsv=$1 stamp=$2 scene=$3 bin=$4
shift 4
[ "${1:-}" = "--" ] && shift
base=${tsv%.tsv}
fresh() { [ -s "$1" ] && [ "$1" -nt "$stamp" ] && [ "$1" -nt "$scene" ]; }
extend_to=""
if [ "${1:-}" = "--extend" ]; then
    extend_to=${2:?run_one.sh: --extend needs T_MAX}
    bash "$(dirname "$0")/record.sh" reached "$bin" "$tsv" "$extend_to" && exit 0
else
    fresh "$tsv" && exit 0
fi
mkdir -p "$(dirname "$tsv")"
# simulate gets the signal too (same process group) and checkpoints; wait for its exit code.
trap ':' TERM INT
if [ -n "$extend_to" ]; then
    "$bin/simulate" --resume "$base.h5" --t-max "$extend_to" --timeseries "$base.series.tsv" > "$tsv.tmp" &
elif fresh "$base.h5"; then
    "$bin/simulate" --resume "$base.h5" --timeseries "$base.series.tsv" > "$tsv.tmp" &
else
    "$bin/simulate" "$@" --out "$base.h5" --timeseries "$base.series.tsv" > "$tsv.tmp" &
fi
pid=$!
rc=0
while :; do
    wait "$pid"
    rc=$?
    kill -0 "$pid" 2> /dev/null || break # wait returned for a trapped signal, not the exit
done
if [ "$rc" -ne 0 ]; then
    echo "$rc" > "$tsv.exit"
    rm -f "$tsv.tmp"
    exit "$rc"
fi
rm -f "$tsv.exit"
mv "$tsv.tmp" "$tsv"
