#!/usr/bin/env bash
# Reads simulate's one-line records by column name (the names from simulate --record-columns,
# sim/run_record.hpp), so that no script depends on the column order.
#   record.sh column BIN NAME      the 1-based column of NAME
#   record.sh censored BIN TSV     exit 0 when TSV's run is censored at t_max (not arrested,
#                                  not ended early by a runaway flow): it can be extended
#   record.sh reached BIN TSV T    exit 0 when TSV's record has t_max >= T
set -u
column() {
    local k
    k=$("$1/simulate" --record-columns | tr '\t' '\n' | grep -nx -- "$2" | cut -d: -f1)
    if [ -z "$k" ]; then
        echo "record.sh: simulate's record has no column '$2'" >&2
        exit 2
    fi
    echo "$k"
}
case "${1:-}" in
column) column "$2" "$3" ;;
censored)
    a=$(column "$2" arrested) t=$(column "$2" t_c) m=$(column "$2" t_max)
    awk -F'\t' -v a="$a" -v t="$t" -v m="$m" '!/^#/ { exit !($a == 0 && $t >= $m) }' "$3" ;;
reached)
    m=$(column "$2" t_max)
    awk -F'\t' -v m="$m" -v t="$4" '!/^#/ { exit !($m >= t) }' "$3" 2> /dev/null ;;
*)
    echo "usage: record.sh column|censored|reached BIN ..." >&2
    exit 2 ;;
esac
