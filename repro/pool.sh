#!/usr/bin/env bash
# A run taken from earlier records instead of being run again (the adaptive campaign's
# FLOWARREST_CAMPAIGN_POOL, docs/campaign.md): a run is a fixed function of its parameters and
# seed (bit for bit, whatever its t_max: an extension continues it exactly), so a record of
# the same run to a later time answers a request for it up to an earlier one.
#   pool.sh POOL TSV N MU_S TAU SEED T_MAX
# POOL: records files (simulate's columns, with header), ':'-separated, made with the same
# scene and options as the campaign (the caller's responsibility). Finds the record of
# (N, MU_S, TAU, SEED) that reaches furthest, and writes TSV (one row, as run_one.sh does) for
# the run to T_MAX:
#   - it arrested (or ran away, censored early) at t <= T_MAX: that record, its t_max T_MAX;
#   - otherwise, if it reached T_MAX: censored at T_MAX, its steps and wall time scaled by
#     T_MAX / t (the time step is fixed); its mu, phi and Z are those of the later time (the
#     planner and the ensemble read them only from arrested runs).
# Exit 0 when TSV was written, 1 when no record answers (run it), 2 on bad input.
set -euo pipefail
pool=$1 tsv=$2 n=$3 mu_s=$4 tau=$5 seed=$6 t_max=$7
IFS=: read -r -a files <<< "$pool"
for f in "${files[@]}"; do
    [ -r "$f" ] || { echo "pool.sh: cannot read the pool file $f" >&2; exit 2; }
done
# Columns by name from each file's header (files may differ in order, as the scripts of repro/
# read records).
row=$(awk -F'\t' -v n="$n" -v f="$mu_s" -v tau="$tau" -v seed="$seed" -v T="$t_max" '
    FNR == 1 {
        delete c
        for (i = 1; i <= NF; i++) c[$i] = i
        split("mu_s tau_a N seed arrested t_c t_max steps wall_s", need, " ")
        for (k in need) if (!(need[k] in c)) bad = FILENAME
        next
    }
    $c["mu_s"] == f && $c["N"] == n && $c["seed"] == seed && sqrt(($c["tau_a"] - tau)^2) <= 1e-9 * tau {
        t = $c["t_c"]
        ended = $c["arrested"] == 1 || t < $c["t_max"] # arrested, or censored early (runaway)
        reach = ended && t <= T ? 1e300 : t
        if (reach >= T && reach > best) {
            best = reach; line = $0; early = ended && t <= T
            ia = c["arrested"]; it = c["t_c"]; im = c["t_max"]; is = c["steps"]; iw = c["wall_s"]
        }
    }
    END {
        if (bad != "") { print "bad " bad; exit }
        if (line == "") exit
        nc = split(line, v, "\t")
        if (!early) { # censored at T, scaled back from t
            scale = T / v[it]
            v[ia] = 0; v[it] = T; v[is] = sprintf("%d", v[is] * scale + 0.5); v[iw] = v[iw] * scale
        }
        v[im] = T
        out = v[1]
        for (k = 2; k <= nc; ++k) out = out "\t" v[k]
        print out
    }' "${files[@]}")
case "$row" in
"") exit 1 ;;
"bad "*) echo "pool.sh: ${row#bad }: not simulate's records (no column mu_s, tau_a, N, seed, arrested, t_c, t_max, steps or wall_s)" >&2; exit 2 ;;
esac
mkdir -p "$(dirname "$tsv")"
printf '%s\n' "$row" > "$tsv.tmp"
mv "$tsv.tmp" "$tsv"
