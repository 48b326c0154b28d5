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
bash "$root/repro/run_one.sh" "$e/1.tsv" "$e/parameters" "$root/data/scenes/small.ini" "$bin" --extend 100 ||
    fail "the extension failed"
[ "$(cut -f8 "$e/1.tsv")" = "100" ] || fail "the extended record's t_max is not 100: $(cat "$e/1.tsv")"
touch -d '1 hour ago' "$e/1.h5"
bash "$root/repro/run_one.sh" "$e/1.tsv" "$e/parameters" "$root/data/scenes/small.ini" "$bin" --extend 100 ||
    fail "the repeated extension failed"
[ "$(stat -c %Y "$e/1.h5")" -lt "$(date -d '30 minutes ago' +%s)" ] || fail "a done extension ran again"
echo "CampaignDriver: passed ($rounds rounds, $runs runs)"
