#!/usr/bin/env bash
# The adaptive campaign's driver end to end on a tiny budget (ctest CampaignDriver.*): it plans,
# runs and re-plans until the budget, logs every round, writes the grid pipeline's records
# and tables, and a second call resumes from its run files without starting a run.
# Usage: campaign_driver_test.sh ROOT BIN
set -euo pipefail
root=$1 bin=$2
dir=$(mktemp -d /tmp/flowarrest_campaign.XXXXXX)
trap 'rm -rf "$dir"' EXIT
fail() { echo "CampaignDriver: FAILED: $*" >&2; exit 1; }
options="--ratio-lo 0.1 --ratio-hi 0.6 --bracket-seeds 1 --bracket-width 0.3 --design-seeds 2 --max-runs 8 --run-t-max 3000"
bash "$root/repro/campaign.sh" "$dir/c" "$bin" "$root/data/scenes/small.ini" 100 1 1e-4 2 \
    "--gamma-dot-min 5e-7" "$options" 2> "$dir/err" || { cat "$dir/err"; fail "the driver exited nonzero"; }
rounds=$(grep -c '^round ' "$dir/c/campaign.log")
[ "$rounds" -ge 3 ] || fail "expected >= 3 logged rounds (bracket, design, done), got $rounds"
grep -q 'phase done' "$dir/c/campaign.log" || fail "the log has no final 'phase done' line"
runs=$(awk 'NR > 1' "$dir/c/runs.tsv" | wc -l)
# The budget counts runs started; the design round may go past it (its ratios come in one round).
[ "$runs" -ge 8 ] || fail "expected >= 8 records, got $runs"
head -1 "$dir/c/runs.tsv" | grep -q "^mu_s	tau_a" || fail "runs.tsv has no record header"
[ -s "$dir/c/ensemble.tsv" ] || fail "no ensemble.tsv"
[ -s "$dir/c/table.tsv" ] || [ -s "$dir/c/table_lognormal.tsv" ] || fail "no table"
before=$(find "$dir/c/runs" -name '*.h5' | wc -l)
bash "$root/repro/campaign.sh" "$dir/c" "$bin" "$root/data/scenes/small.ini" 100 1 1e-4 2 \
    "--gamma-dot-min 5e-7" "$options" 2> "$dir/err2" || fail "the second call exited nonzero"
after=$(find "$dir/c/runs" -name '*.h5' | wc -l)
[ "$before" -eq "$after" ] || fail "the second call started runs ($before -> $after run files)"
grep -q 'running 0' "$dir/err2" || fail "the second call did not find the campaign done"
# Other parameters into the same folder are refused in one line.
if bash "$root/repro/campaign.sh" "$dir/c" "$bin" "$root/data/scenes/small.ini" 200 1 1e-4 2 \
    "" "$options" 2> "$dir/err3"; then fail "a changed N was accepted"; fi
[ "$(wc -l < "$dir/err3")" -eq 1 ] || fail "the refusal is not one line: $(cat "$dir/err3")"
# run_one.sh --extend continues a censored run to a later t_max, once.
e="$dir/e"
mkdir -p "$e"
echo stamp > "$e/parameters"
bash "$root/repro/run_one.sh" "$e/1.tsv" "$e/parameters" "$root/data/scenes/small.ini" "$bin" -- \
    --scene "$root/data/scenes/small.ini" --n 100 --tau 6e-5 --t-max 50 || fail "the short run failed"
[ "$(cut -f6,8 "$e/1.tsv")" = "0	50" ] || fail "expected a censored record at t_max 50: $(cat "$e/1.tsv")"
cp "$e/1.tsv" "$e/at50.tsv"
bash "$root/repro/run_one.sh" "$e/1.tsv" "$e/parameters" "$root/data/scenes/small.ini" "$bin" --extend 100 ||
    fail "the extension failed"
[ "$(cut -f8 "$e/1.tsv")" = "100" ] || fail "the extended record's t_max is not 100: $(cat "$e/1.tsv")"
touch -d '1 hour ago' "$e/1.h5"
bash "$root/repro/run_one.sh" "$e/1.tsv" "$e/parameters" "$root/data/scenes/small.ini" "$bin" --extend 100 ||
    fail "the repeated extension failed"
[ "$(stat -c %Y "$e/1.h5")" -lt "$(date -d '30 minutes ago' +%s)" ] || fail "a done extension ran again"
# The pool (repro/pool.sh): the record to 100 answers a request to 50 with the record a run to 50
# wrote (censored at 50, the same steps), and no record answers a request past what it reached.
{ "$bin/simulate" --record-columns; cat "$e/1.tsv"; } > "$e/pool.tsv"
bash "$root/repro/pool.sh" "$e/pool.tsv" "$e/p50.tsv" 100 1 6e-5 1 50 || fail "the pool did not answer t_max 50"
[ "$(cut -f1-8,12 "$e/p50.tsv")" = "$(cut -f1-8,12 "$e/at50.tsv")" ] ||
    fail "the pooled record to 50 is not the run's: $(cat "$e/p50.tsv") against $(cat "$e/at50.tsv")"
rc=0
bash "$root/repro/pool.sh" "$e/pool.tsv" "$e/p200.tsv" 100 1 6e-5 1 200 || rc=$?
[ "$rc" -eq 1 ] && [ ! -e "$e/p200.tsv" ] || fail "the pool answered a request past its record (exit $rc)"
# A replay of the campaign from its own records: the same records, and not one run made.
FLOWARREST_CAMPAIGN_POOL="$dir/c/runs.tsv" bash "$root/repro/campaign.sh" "$dir/r" "$bin" \
    "$root/data/scenes/small.ini" 100 1 1e-4 2 "--gamma-dot-min 5e-7" "$options" 2> "$dir/err4" ||
    { cat "$dir/err4"; fail "the replay exited nonzero"; }
[ "$(find "$dir/r/runs" -name '*.h5' | wc -l)" -eq 0 ] || fail "the replay ran a simulation"
[ "$(awk 'NR > 1' "$dir/r/runs.tsv" | cut -f1-8 | sort)" = "$(awk 'NR > 1' "$dir/c/runs.tsv" | cut -f1-8 | sort)" ] ||
    fail "the replay's records differ from the campaign's"
[ "$(wc -l < "$dir/r/pooled.txt")" -ge "$runs" ] || fail "pooled.txt does not list the $runs runs"
# FLOWARREST_CAMPAIGN_T0=measured: the planner fits t0 within the collapse measured on the
# campaign's own runs, and the log says so; a campaign folder made without it refuses it.
FLOWARREST_CAMPAIGN_T0=measured bash "$root/repro/campaign.sh" "$dir/m" "$bin" "$root/data/scenes/small.ini" \
    100 1 1e-4 2 "--gamma-dot-min 5e-7" "$options" 2> "$dir/err5" || { cat "$dir/err5"; fail "the measured-t0 campaign exited nonzero"; }
grep -q '(t0 in [0-9.e+-]*:[0-9.e+-]*)' "$dir/m/campaign.log" || fail "no round planned with the measured t0: $(cat "$dir/m/campaign.log")"
[ "$(cut -f1 "$dir/m/flow_state.tsv" | sort -u | grep -c '^1$')" -eq 1 ] || fail "no flow_state.tsv of the campaign's runs"
# Its tables are fitted with the range of its last round, the planner's own t0.
last_range=$(grep -o '(t0 in [^)]*)' "$dir/m/campaign.log" | tail -1 | sed 's/(t0 in \(.*\))/\1/')
for table in powerlaw powerlaw_lognormal; do
    [ -s "$dir/m/$table.tsv" ] || fail "the measured-t0 campaign wrote no $table.tsv"
    comment=$(head -1 "$dir/m/$table.tsv")
    [[ "$comment" == *"t0_range="* ]] || fail "$table.tsv was not fitted with the planner's t0 range: $comment"
    range=$(sed 's/.*t0_range=\([^ ]*\).*/\1/' <<< "$comment")
    awk -v a="$range" -v b="$last_range" 'BEGIN { split(a, x, ":"); split(b, y, ":")
        exit !(x[1] - y[1] <= 1e-6 * y[2] && y[1] - x[1] <= 1e-6 * y[2] && x[2] - y[2] <= 1e-6 * y[2] && y[2] - x[2] <= 1e-6 * y[2]) }' ||
        fail "$table.tsv's t0 range $range is not the last round's $last_range"
done
if FLOWARREST_CAMPAIGN_T0=measured bash "$root/repro/campaign.sh" "$dir/c" "$bin" "$root/data/scenes/small.ini" \
    100 1 1e-4 2 "--gamma-dot-min 5e-7" "$options" 2> /dev/null; then fail "a campaign made with t0 free took t0 measured"; fi
echo "CampaignDriver: passed ($rounds rounds, $runs runs; t0 measured: $(grep -c '(t0 in' "$dir/m/campaign.log") rounds with its range)"
