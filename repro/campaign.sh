#!/usr/bin/env bash
# The adaptive campaign (issue 14; docs/campaign.md): at one friction, asks
# `postprocess campaign` for the next round from the records so far, runs it (new runs through
# run_one.sh, extensions with simulate --resume), JOBS at a time, and repeats until the planner
# says done. State = the run files under DIR/runs/<tau>/<seed>.*: an interrupted campaign
# resumes where it stopped (finished runs are kept, an interrupted run resumes bit for bit).
# Then the grid pipeline's tables from the same records: runs.tsv, ensemble.tsv, powerlaw.tsv,
# powerlaw_lognormal.tsv, table.tsv, table_lognormal.tsv (the power law with the planner's t0). DIR/campaign.log has one line per
# round: what it ran, why, and mu_c with its interval.
# Rounds run JOBS at a time on this machine, or, with FLOWARREST_CAMPAIGN_EXECUTOR=slurm, as
# one Slurm array per round (repro/slurm.sh's task runner and settings).
# FLOWARREST_CAMPAIGN_T0=measured: before each round the collapse from the dilute start is
# measured on the campaign's own runs (flow_state.sh on their time series, collapse_time.sh
# --t0-range: the medians of t_peak and t_settle), and the planner fits t0 within that bracket
# (postprocess campaign --t0-range) once at least FLOWARREST_CAMPAIGN_T0_RUNS (default 4)
# runs have settled; unset: t0 free, or as CAMPAIGN_OPTIONS say.
# Usage: bash repro/campaign.sh DIR BIN SCENE N MU_S P_A JOBS "SIM_OPTIONS" "CAMPAIGN_OPTIONS"
set -euo pipefail
dir=$1 bin=$2 scene=$3 n=$4 mu_s=$5 p_a=$6 jobs=$7 sim_options=$8 campaign_options=$9
executor=${FLOWARREST_CAMPAIGN_EXECUTOR:-local}
t0_mode=${FLOWARREST_CAMPAIGN_T0:-}
t0_runs=${FLOWARREST_CAMPAIGN_T0_RUNS:-4}
case "$t0_mode" in "" | measured) ;; *)
    echo "campaign.sh: FLOWARREST_CAMPAIGN_T0 must be empty or 'measured' (got '$t0_mode')" >&2
    exit 2
    ;;
esac
# Records of earlier runs of this scene and options that answer requests instead of runs
# (':'-separated files; repro/pool.sh, "Replays" in docs/campaign.md).
pool=${FLOWARREST_CAMPAIGN_POOL:-}
case "$executor" in local | slurm) ;; *)
    echo "campaign.sh: FLOWARREST_CAMPAIGN_EXECUTOR must be local or slurm (got '$executor')" >&2
    exit 2
    ;;
esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mkdir -p "$dir/runs"
stamp="$dir/parameters"
params="scene=$scene n=$n mu_s=$mu_s p_a=$p_a options=$sim_options campaign=$campaign_options${t0_mode:+ t0=$t0_mode}"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$params" ]; then
    [ -z "$(ls -A "$dir/runs")" ] || {
        echo "campaign.sh: $dir holds runs made with other parameters ($stamp); remove it first" >&2
        exit 2
    }
    echo "$params" > "$stamp"
fi
log="$dir/campaign.log"
collect() { # every finished record, with the header
    "$bin/simulate" --record-columns > "$dir/runs.tsv.tmp"
    find "$dir/runs" -name '[0-9]*.tsv' ! -name '*.series.tsv' -print0 | sort -z |
        xargs -0 -r cat >> "$dir/runs.tsv.tmp"
    mv "$dir/runs.tsv.tmp" "$dir/runs.tsv"
}
# The --t0-range of the collapse measured on the runs with a time series (pooled records have
# none), or nothing while fewer than t0_runs have settled.
measured_t0_range() {
    local runs=()
    mapfile -t runs < <(find "$dir/runs" -name '[0-9]*.series.tsv' | sed 's/\.series\.tsv$/.tsv/' |
        while read -r r; do [ -s "$r" ] && echo "$r"; done | sort)
    [ "${#runs[@]}" -ge "$t0_runs" ] || return 0
    bash "$root/repro/flow_state.sh" "$bin" "${runs[@]}" > "$dir/flow_state.tsv.tmp"
    mv "$dir/flow_state.tsv.tmp" "$dir/flow_state.tsv"
    local settled
    settled=$(awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "t_settle") c = i; next }
        $c != "NA" { n++ } END { print n + 0 }' "$dir/flow_state.tsv")
    [ "$settled" -ge "$t0_runs" ] || return 0
    local range
    range=$(bash "$root/repro/collapse_time.sh" --t0-range "$dir/flow_state.tsv" 2> "$dir/t0.err") ||
        { echo "campaign.sh: t0 left free this round: $(cat "$dir/t0.err")" >&2; return 0; }
    echo "--t0-range ${range#*=}"
}
# A resumed campaign continues the numbering of its log.
round=$(grep -c '^round ' "$log" 2> /dev/null || true)
round=${round:-0}
while :; do
    collect
    t0_option=
    [ "$t0_mode" != measured ] || t0_option=$(measured_t0_range)
    # shellcheck disable=SC2086
    "$bin/postprocess" campaign --mu-s "$mu_s" $campaign_options $t0_option --out "$dir/plan.tsv" \
        "$dir/runs.tsv" 2> "$dir/plan.err" || { cat "$dir/plan.err" >&2; exit 1; }
    round=$((round + 1))
    planned=$(awk 'NR > 2' "$dir/plan.tsv" | wc -l)
    echo "round $round: $(sed 's/^postprocess: campaign: //' "$dir/plan.err")${t0_option:+ (t0 in ${t0_option#--t0-range })}; running $planned" | tee -a "$log" >&2
    [ "$planned" -gt 0 ] || break
    awk -v p="$p_a" 'NR > 2 { printf "%.10g %s %s %s\n", $1 * p, $2, $3, $4 }' "$dir/plan.tsv" |
        while read -r tau seed t_max extend; do
            base="$dir/runs/$tau/$seed"
            run="bash $root/repro/run_one.sh $base.tsv $stamp $scene $bin -- --scene $scene --n $n --mu-s $mu_s --p $p_a --tau $tau --seed $seed --t-max $t_max $sim_options"
            if [ "$extend" = 1 ]; then
                run_extension="bash $root/repro/run_one.sh $base.tsv $stamp $scene $bin --extend $t_max"
                # A pooled run has no run file to continue: the run from the start is the same run.
                [ -z "$pool" ] || run_extension="if [ -e $base.h5 ]; then $run_extension; else rm -f $base.tsv; $run; fi"
                run=$run_extension
            fi
            if [ -n "$pool" ]; then
                # Taken from the pool when a record there answers it (exit 0), run when none does (1).
                echo "bash $root/repro/pool.sh '$pool' $base.tsv $n $mu_s $tau $seed $t_max && echo $tau $seed $t_max >> $dir/pooled.txt || { [ \$? -eq 1 ] && { $run; }; }"
            else
                echo "$run"
            fi
        done > "$dir/round.sh"
    before=$(find "$dir/runs" -name '[0-9]*.tsv' ! -name '*.series.tsv' -newer "$dir/plan.tsv" | wc -l)
    if [ "$executor" = slurm ]; then
        # One array per round through the Slurm back end's task runner (srun per run; an
        # interrupted task requeues itself and resumes from the run files); wait for it.
        mkdir -p "$dir/slurm"
        mapfile -t opts < <(bash "$root/repro/slurm.sh" options)
        sbatch --wait --parsable --job-name="fa-campaign-$round" --array="0-$((planned - 1))" \
            --requeue --open-mode=append --output="$dir/slurm/round-$round.%a.log" "${opts[@]}" \
            --wrap "bash $root/repro/slurm.sh task $dir/round.sh 1" > "$dir/slurm/round-$round.job" || true
    else
        while IFS= read -r command; do
            while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
            bash -c "$command" &
        done < "$dir/round.sh"
        wait || true
    fi
    done_now=$(find "$dir/runs" -name '[0-9]*.tsv' ! -name '*.series.tsv' -newer "$dir/plan.tsv" | wc -l)
    # A round whose runs all failed would be proposed again: stop and name the failures.
    if [ "$((done_now - before))" -eq 0 ]; then
        echo "campaign.sh: no run of round $round finished (exit codes in $dir/runs/*/*.tsv.exit)" >&2
        exit 1
    fi
done
# The grid pipeline's tables from the campaign's records, with the interval of the group means
# the campaign planned with (its --mean-interval and --mean-min-arrested, when given).
read -r -a mean_options <<< "$(grep -oE -- '--mean-(interval|min-arrested)[ =][^ ]+' <<< "$campaign_options" | tr '\n' ' ')"
# The power law with the t0 the planner fitted with (its --fix-t0 or --t0-range, or the last
# round's measured range): a free fit of a bracketed campaign's records can stay undetermined
# where the planner's is not (docs/campaign.md, session 21).
read -r -a t0_fit_options <<< "$(grep -oE -- '--(fix-t0|t0-range)[ =][^ ]+' <<< "$campaign_options $t0_option" | tr '\n' ' ')"
"$bin/postprocess" ensemble --resamples 20000 "${mean_options[@]}" --out "$dir/ensemble.tsv" "$dir/runs.tsv"
"$bin/postprocess" powerlaw "${t0_fit_options[@]}" --out "$dir/powerlaw.tsv" "$dir/ensemble.tsv" || true
"$bin/postprocess" powerlaw --tbar-column ln_mean --lo-column ln_mean_lo --hi-column ln_mean_hi \
    --min-arrested-fraction 0 "${t0_fit_options[@]}" --out "$dir/powerlaw_lognormal.tsv" "$dir/ensemble.tsv" || true
for v in "" _lognormal; do
    [ -s "$dir/powerlaw$v.tsv" ] && "$bin/tabulate" --out "$dir/table$v.tsv" "$dir/ensemble.tsv" "$dir/powerlaw$v.tsv"
done
[ -s "$dir/table.tsv" ] || [ -s "$dir/table_lognormal.tsv" ] ||
    { echo "campaign.sh: no table could be made (see $log)" >&2; exit 1; }
echo "campaign.sh: done after $round rounds; $(awk 'NR > 1' "$dir/runs.tsv" | wc -l) runs; tables in $dir" >&2
