#!/usr/bin/env bash
# repro/pool_records.sh (ctest PoolRecords.*): one record per run (mu_s, N, tau_a, seed), the one
# with the largest t_max, the first file's on a tie; columns matched by name; --mu-s / --n
# filter; a file that is not records is refused in one line with exit 2.
# Usage: pool_records_test.sh ROOT
set -euo pipefail
root=$1
dir=$(mktemp -d /tmp/flowarrest_pool_records.XXXXXX)
trap 'rm -rf "$dir"' EXIT
fail() { echo "PoolRecords: FAILED: $*" >&2; exit 1; }
t=$'\t'
cat > "$dir/a.tsv" <<ROWS
mu_s${t}tau_a${t}N${t}seed${t}arrested${t}t_c${t}t_max
1${t}3e-05${t}1000${t}1${t}0${t}20000${t}20000
1${t}3e-05${t}1000${t}2${t}1${t}9000${t}20000
0.001${t}1e-05${t}1000${t}1${t}1${t}5000${t}20000
1${t}3e-05${t}500${t}1${t}1${t}7000${t}20000
ROWS
# The same runs, columns in another order: seed 1 extended (larger t_max, wins), seed 2 at the
# same t_max (a tie: a.tsv's row stays), seed 3 new.
cat > "$dir/b.tsv" <<ROWS
seed${t}t_max${t}t_c${t}arrested${t}N${t}tau_a${t}mu_s
1${t}60000${t}41000${t}1${t}1000${t}3e-05${t}1
2${t}20000${t}9999${t}1${t}1000${t}3e-05${t}1
3${t}60000${t}12000${t}1${t}1000${t}3.0e-05${t}1
ROWS
bash "$root/repro/pool_records.sh" "$dir/a.tsv" "$dir/b.tsv" > "$dir/all.tsv" 2> "$dir/err" || fail "exit $?: $(cat "$dir/err")"
[ "$(head -1 "$dir/all.tsv")" = "$(head -1 "$dir/a.tsv")" ] || fail "the header is not the first file's"
[ "$(awk 'NR > 1' "$dir/all.tsv" | wc -l)" -eq 5 ] || fail "expected 5 runs: $(cat "$dir/all.tsv")"
row() { awk -F'\t' -v m="$1" -v n="$2" -v s="$3" 'NR > 1 && $1 == m && $3 == n && $4 == s' "$dir/all.tsv"; }
[ "$(row 1 1000 1)" = "1${t}3e-05${t}1000${t}1${t}1${t}41000${t}60000" ] || fail "the extension did not supersede the run: $(row 1 1000 1)"
[ "$(row 1 1000 2 | cut -f6)" = "9000" ] || fail "a tie did not keep the first file's record: $(row 1 1000 2)"
[ "$(row 1 1000 3 | cut -f6,7)" = "12000${t}60000" ] || fail "the new run is missing or its columns are misplaced: $(row 1 1000 3)"
[ "$(row 1 500 1 | cut -f6)" = "7000" ] || fail "N = 500's run was merged with N = 1000's"
bash "$root/repro/pool_records.sh" --mu-s 1 --n 1000 "$dir/a.tsv" "$dir/b.tsv" > "$dir/some.tsv" 2> /dev/null
[ "$(awk 'NR > 1' "$dir/some.tsv" | wc -l)" -eq 3 ] || fail "--mu-s 1 --n 1000 kept $(awk 'NR > 1' "$dir/some.tsv" | wc -l) runs, not 3"
printf 'x\ty\n1\t2\n' > "$dir/bad.tsv"
rc=0
bash "$root/repro/pool_records.sh" "$dir/a.tsv" "$dir/bad.tsv" > /dev/null 2> "$dir/err2" || rc=$?
[ "$rc" -eq 2 ] || fail "a file that is not records gave exit $rc, not 2"
[ "$(wc -l < "$dir/err2")" -eq 1 ] && grep -q 'bad.tsv' "$dir/err2" || fail "the refusal is not one line naming the file: $(cat "$dir/err2")"
echo "PoolRecords: passed"
