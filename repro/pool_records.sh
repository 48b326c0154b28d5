#!/usr/bin/env bash
# Pools files of simulate's records (several sessions' or campaigns' runs of one scene) into one
# file for `make RECORDS=...`: one record per run (mu_s, N, tau_a, seed), the one with the
# largest t_max, the first file's on a tie (an extension supersedes the run it continues, and a
# campaign that took a record from the pool holds the same record again). The choice reads the
# protocol (t_max), never the outcome, so it does not select runs by their t_c. Columns are
# matched by name (files may differ in order); the output has the first file's. Rows with a
# comment mark (#) are skipped.
#   bash repro/pool_records.sh [--mu-s X] [--n N] FILE... > POOLED.tsv
# --mu-s / --n keep only those runs. On stderr: records read, runs kept, per file.
set -euo pipefail
mu_s= n=
while [ $# -gt 0 ]; do
    case "$1" in
        --mu-s) mu_s=${2:?pool_records.sh: --mu-s needs a value}; shift 2 ;;
        --n) n=${2:?pool_records.sh: --n needs a value}; shift 2 ;;
        --) shift; break ;;
        -*) echo "pool_records.sh: unknown option $1" >&2; exit 2 ;;
        *) break ;;
    esac
done
[ $# -gt 0 ] || { echo "usage: pool_records.sh [--mu-s X] [--n N] FILE..." >&2; exit 2; }
for f in "$@"; do
    [ -r "$f" ] || { echo "pool_records.sh: cannot read $f" >&2; exit 2; }
done
awk -F'\t' -v OFS='\t' -v want_mu="$mu_s" -v want_n="$n" '
    FNR == 1 {
        file++; name[file] = FILENAME
        delete c
        for (i = 1; i <= NF; i++) c[$i] = i
        split("mu_s tau_a N seed t_max", need, " ")
        for (k in need) if (!(need[k] in c)) { printf "pool_records.sh: %s: no column %s (not a file of records)\n", FILENAME, need[k] > "/dev/stderr"; bad = 1; exit 2 }
        if (file == 1) { header = $0; ncol = NF; for (i = 1; i <= NF; i++) out_col[i] = $i }
        else for (i = 1; i <= ncol; i++) if (!(out_col[i] in c)) { printf "pool_records.sh: %s: no column %s of the first file\n", FILENAME, out_col[i] > "/dev/stderr"; bad = 1; exit 2 }
        next
    }
    /^#/ || NF == 0 { next }
    {
        if (want_mu != "" && $c["mu_s"] + 0 != want_mu + 0) next
        if (want_n != "" && $c["N"] + 0 != want_n + 0) next
        read[file]++
        key = sprintf("%.10g|%d|%.10g|%d", $c["mu_s"], $c["N"], $c["tau_a"], $c["seed"])
        t = $c["t_max"] + 0
        if (key in best && t <= best[key]) next
        if (!(key in best)) order[++nkeys] = key
        best[key] = t; from[key] = file
        line = $(c[out_col[1]])
        for (i = 2; i <= ncol; i++) line = line OFS $(c[out_col[i]])
        row[key] = line
    }
    END {
        if (bad) exit 2
        print header
        for (k = 1; k <= nkeys; k++) { print row[order[k]]; kept[from[order[k]]]++ }
        for (f = 1; f <= file; f++) printf "pool_records.sh: %s: %d records, %d kept\n", name[f], read[f], kept[f] > "/dev/stderr"
        printf "pool_records.sh: %d runs\n", nkeys > "/dev/stderr"
    }
' "$@"
