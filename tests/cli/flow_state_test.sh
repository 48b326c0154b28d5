#!/usr/bin/env bash
# repro/flow_state.sh on a synthetic run whose answers are known (ctest FlowState.*): gamma_dot
# rises as t to its peak at t_p = 10^(54/20) and falls as t^-2 after it, so the late window's
# log-slope is -2 (to the printed 3 decimals: it is exact on every sample); phi compacts at
# 0.1 per e-fold of t up to t_k = 10^(60/20) and at 0.005 after it, so the collapse has
# settled (d phi / d ln t < 0.02) at t_k (times are printed to 6 digits: 1e-5). A second run at another ratio checks the summary's
# grouping and collapse_time.sh's medians; a missing series is refused with one line and exit 2
# before any output.
# Usage: flow_state_test.sh ROOT BIN
set -euo pipefail
root=$1 bin=$2
dir=$(mktemp -d /tmp/flowarrest_flow_state.XXXXXX)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FlowState: FAILED: $*" >&2; exit 1; }
make_run() { # NAME TAU SEED
    printf '1\t%s\t1e-4\t1000\t%s\t1\t10000\t60000\t0.3\t0.59\t4\t1000\t1\n' "$2" "$3" > "$dir/$1.tsv"
    awk 'BEGIN {
        print "# synthetic"; print "t\tgamma_dot\tphi"
        tp = 10^(54 / 20); tk = 10^(60 / 20)
        for (k = 0; k <= 80; k++) {
            t = 10^(k / 20)
            g = t <= tp ? t / tp * 1e-3 : 1e-3 * (t / tp)^-2
            phi = t <= tk ? 0.3 + 0.1 * log(t) : 0.3 + 0.1 * log(tk) + 0.005 * log(t / tk)
            printf "%.17g\t%.17g\t%.17g\n", t, g, phi
        }
    }' > "$dir/$1.series.tsv"
}
make_run a 3e-5 1
make_run b 3.5e-5 2
out=$(bash "$root/repro/flow_state.sh" "$bin" "$dir/a.tsv")
row=$(tail -1 <<< "$out")
col() { awk -F'\t' -v name="$1" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } { print $c[name] }' <<< "$out"; }
[ "$(col log_slope)" = "-2.000" ] || fail "log_slope $(col log_slope), expected -2.000: $row"
awk -v got="$(col t_peak)" 'BEGIN { exit !(got > 10^(54/20) * (1 - 1e-5) && got < 10^(54/20) * (1 + 1e-5)) }' ||
    fail "t_peak $(col t_peak), expected 10^2.7 = 501.187: $row"
awk -v got="$(col t_settle)" 'BEGIN { exit !(got > 10^3 * (1 - 1e-5) && got < 10^3 * (1 + 1e-5)) }' ||
    fail "t_settle $(col t_settle), expected 1000: $row"
# A stricter threshold than the late compaction's 0.005 never settles: NA.
out=$(FLOW_SETTLE=0.001 bash "$root/repro/flow_state.sh" "$bin" "$dir/a.tsv")
[ "$(col t_settle)" = NA ] || fail "FLOW_SETTLE=0.001 gave t_settle $(col t_settle), expected NA"
summary=$(bash "$root/repro/flow_state.sh" --summary "$bin" "$dir/a.tsv" "$dir/b.tsv")
[ "$(grep -vc '^mu_s' <<< "$summary")" = 2 ] || fail "the summary has not one row per ratio: $summary"
grep -q $'\t501.2\t1000$' <<< "$summary" || fail "the summary's t_peak and t_settle medians: $summary"
# collapse_time.sh: the medians per friction, and the argument of powerlaw --fix-t0.
bash "$root/repro/flow_state.sh" "$bin" "$dir/a.tsv" "$dir/b.tsv" > "$dir/flow.tsv"
table=$(bash "$root/repro/collapse_time.sh" "$dir/flow.tsv")
grep -q $'^1\t2\t501.2\t501.2\t501.2\t2\t1000\t1000\t1000$' <<< "$table" || fail "collapse_time.sh: $table"
[ "$(bash "$root/repro/collapse_time.sh" --fix-t0 "$dir/flow.tsv")" = "1=1000" ] ||
    fail "collapse_time.sh --fix-t0: $(bash "$root/repro/collapse_time.sh" --fix-t0 "$dir/flow.tsv")"
[ "$(bash "$root/repro/collapse_time.sh" --t0-range "$dir/flow.tsv")" = "1=501.2:1000" ] ||
    fail "collapse_time.sh --t0-range: $(bash "$root/repro/collapse_time.sh" --t0-range "$dir/flow.tsv")"
# a collapse whose settling is not after its peak has no range: one line, exit 2
awk -F'\t' -v OFS='\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; print; next }
    { $c["t_settle"] = $c["t_peak"]; print }' "$dir/flow.tsv" > "$dir/flat_flow.tsv"
err=$(bash "$root/repro/collapse_time.sh" --t0-range "$dir/flat_flow.tsv" 2>&1 > /dev/null) && fail "collapse_time.sh --t0-range gave a range of one point"
grep -q "no range" <<< "$err" || fail "collapse_time.sh --t0-range: $err"
cut -f 1-11 "$dir/flow.tsv" > "$dir/old_flow.tsv" # a flow_state table from before t_peak
if bash "$root/repro/collapse_time.sh" "$dir/old_flow.tsv" > /dev/null 2>&1; then
    fail "collapse_time.sh accepted a table without t_peak / t_settle"
fi
rm "$dir/b.series.tsv"
if err=$(bash "$root/repro/flow_state.sh" "$bin" "$dir/a.tsv" "$dir/b.tsv" 2>&1 > "$dir/partial"); then
    fail "a run without its series was accepted"
fi
[ ! -s "$dir/partial" ] || fail "a refused input still printed: $(cat "$dir/partial")"
grep -q 'b.series.tsv' <<< "$err" || fail "the refusal does not name the missing series: $err"
echo "FlowState: passed (log_slope -2.000, t_peak 501.2, t_settle 1000, summary, collapse_time.sh, refusals)"
