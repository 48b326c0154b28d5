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
row=$(awk -F'\t' -v n="$n" -v f="$mu_s" -v tau="$tau" -v seed="$seed" -v T="$t_max" '
    FNR == 1 { if ($1 != "mu_s" || $7 != "t_c" || $8 != "t_max" || $12 != "steps") bad = FILENAME; next }
    $1 == f && $4 == n && $5 == seed && sqrt(($2 - tau)^2) <= 1e-9 * tau {
        ended = $6 == 1 || $7 < $8 # arrested, or censored early (runaway)
        if (ended && $7 <= T) { reach = 1e300 } else { reach = $7 }
        if (reach >= T && reach > best) { best = reach; line = $0 }
    }
    END {
        if (bad != "") { print "bad " bad; exit }
        if (line == "") exit
        split(line, c, "\t")
        ended = c[6] == 1 || c[7] < c[8]
        if (!(ended && c[7] <= T)) { # censored at T, scaled back from t
            scale = T / c[7]
            c[6] = 0; c[7] = T; c[12] = sprintf("%d", c[12] * scale + 0.5); c[13] = c[13] * scale
        }
        c[8] = T
        out = c[1]
        for (k = 2; k <= length(c); ++k) out = out "\t" c[k]
        print out
    }' "${files[@]}")
case "$row" in
"") exit 1 ;;
"bad "*) echo "pool.sh: ${row#bad }: not simulate's records (columns mu_s ... t_c t_max ... steps)" >&2; exit 2 ;;
esac
mkdir -p "$(dirname "$tsv")"
printf '%s\n' "$row" > "$tsv.tmp"
mv "$tsv.tmp" "$tsv"
