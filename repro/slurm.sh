#!/usr/bin/env bash
# The Slurm back end of repro/ (docs/reproduction.md, "On a cluster"). An orchestration layer
# over the executables: nothing about Slurm is in the libraries.
#   bash repro/slurm.sh submit SCALE OUT BIN    (make -C repro SCALE=... slurm)
#   bash repro/slurm.sh status SCALE OUT BIN    (make -C repro SCALE=... slurm-status)
#   bash repro/slurm.sh task LIST CHUNK         (inside an array task; not for users)
#   bash repro/slurm.sh finish SCALE OUT BIN    (the dependent job: tables and figures)
#   bash repro/slurm.sh options                 (the sbatch options of the settings below)
# submit lists the runs that are not done with `make -n` (one `repro/run_one.sh` line each,
# the very command the Makefile runs), leaves out those still pending or running in an
# earlier submission and those that failed (RETRY_FAILED=1 retries them), writes the lines to
# OUT/slurm/<stamp>.lines and submits one array (one task per CHUNK lines, chunked so that
# the array fits MaxArraySize) and a job that depends on it and runs the analysis.
# Each task runs its lines through srun (so `scancel --signal=TERM` reaches simulate, which
# writes its checkpoint and exits 3); a task with an interrupted run requeues itself, and the
# requeued task resumes it from its run file. A run that fails (exit 1 or 2) keeps its exit
# code beside the record (<run>.tsv.exit) and is reported by key, not retried.
#
# Settings, from the environment or from a file of KEY=value lines
# ($FLOWARREST_SLURM_CONFIG, else repro/slurm.env when present):
#   FLOWARREST_SLURM_TIME (default 04:00:00), FLOWARREST_SLURM_MEM (1G),
#   FLOWARREST_SLURM_CPUS (1), FLOWARREST_SLURM_PARTITION, FLOWARREST_SLURM_ACCOUNT,
#   FLOWARREST_SLURM_CHUNK (runs per array task; default: 1, or more when the array would
#   exceed MaxArraySize), FLOWARREST_SLURM_EXTRA (more sbatch options, word-split).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
command=${1:-}
shift || true

die() {
    echo "slurm.sh: $*" >&2
    exit 2
}

load_settings() {
    local config=${FLOWARREST_SLURM_CONFIG:-$here/slurm.env}
    if [ -n "${FLOWARREST_SLURM_CONFIG:-}" ] && [ ! -r "$config" ]; then
        die "FLOWARREST_SLURM_CONFIG=$config: cannot read it"
    fi
    if [ -r "$config" ]; then
        local line key
        local n=0
        while IFS= read -r line || [ -n "$line" ]; do
            n=$((n + 1))
            case "$line" in '' | '#'*) continue ;; esac
            key=${line%%=*}
            case "$key" in
            FLOWARREST_SLURM_TIME | FLOWARREST_SLURM_MEM | FLOWARREST_SLURM_CPUS | \
                FLOWARREST_SLURM_PARTITION | FLOWARREST_SLURM_ACCOUNT | FLOWARREST_SLURM_CHUNK | \
                FLOWARREST_SLURM_EXTRA)
                # the environment wins over the file
                [ -z "${!key:-}" ] && export "$key=${line#*=}"
                ;;
            *) die "$config line $n: unknown setting '$key'" ;;
            esac
        done < "$config"
    fi
    : "${FLOWARREST_SLURM_TIME:=04:00:00}" "${FLOWARREST_SLURM_MEM:=1G}"
    : "${FLOWARREST_SLURM_CPUS:=1}"
    case "${FLOWARREST_SLURM_CPUS}" in '' | *[!0-9]* | 0) die "FLOWARREST_SLURM_CPUS must be a positive integer (got '$FLOWARREST_SLURM_CPUS')" ;; esac
    if [ -n "${FLOWARREST_SLURM_CHUNK:-}" ]; then
        case "$FLOWARREST_SLURM_CHUNK" in *[!0-9]* | 0) die "FLOWARREST_SLURM_CHUNK must be a positive integer (got '$FLOWARREST_SLURM_CHUNK')" ;; esac
    fi
}

sbatch_options() {
    local opts=(--time="$FLOWARREST_SLURM_TIME" --mem="$FLOWARREST_SLURM_MEM"
        --cpus-per-task="$FLOWARREST_SLURM_CPUS")
    [ -n "${FLOWARREST_SLURM_PARTITION:-}" ] && opts+=(--partition="$FLOWARREST_SLURM_PARTITION")
    [ -n "${FLOWARREST_SLURM_ACCOUNT:-}" ] && opts+=(--account="$FLOWARREST_SLURM_ACCOUNT")
    # shellcheck disable=SC2206 # word splitting is the point
    [ -n "${FLOWARREST_SLURM_EXTRA:-}" ] && opts+=(${FLOWARREST_SLURM_EXTRA})
    printf '%s\n' "${opts[@]}"
}

make_args() { # SCALE OUT BIN
    echo "-s -f $root/repro/Makefile SCALE=$1 OUT=$2 BIN=$3"
}

# The run_one.sh lines of the runs that are not done, one per line.
pending_lines() { # SCALE OUT BIN
    # shellcheck disable=SC2046
    make $(make_args "$@") stamps > /dev/null
    # shellcheck disable=SC2046
    make $(make_args "$@") -n STAMPS_FROZEN=1 runs | grep -E "^bash [^ ]*/repro/run_one\.sh " || true
}

line_target() { awk '{ print $3 }' <<< "$1"; }

# Array tasks of our submissions still pending or running: "jobid<TAB>task<TAB>state".
active_tasks() { # OUT
    local subs=$1/slurm/submissions
    [ -s "$subs" ] || return 0
    local ids
    ids=$(awk '{ print $1 }' "$subs" | paste -sd, -)
    squeue -h -r -j "$ids" -o '%F	%K	%T' 2> /dev/null || true
}

# The lines of the runs a task of a submission handles.
task_lines() { # LINES_FILE CHUNK TASK
    awk -v c="$2" -v t="$3" 'NR > t * c && NR <= (t + 1) * c' "$1"
}

# The run keys (targets) in pending or running tasks, one per line.
active_targets() { # OUT
    local out=$1 jobid task state lines chunk
    while IFS=$'\t' read -r jobid task state; do
        [ -n "$jobid" ] || continue
        read -r lines chunk < <(awk -v j="$jobid" '$1 == j { print $2, $3 }' "$out/slurm/submissions")
        [ -n "$lines" ] || continue
        task_lines "$lines" "$chunk" "$task" | awk -v s="$state" '{ print $3 "\t" s }'
    done < <(active_tasks "$out")
}

submit() {
    local scale=$1 out=$2 bin=$3
    command -v sbatch > /dev/null || die "sbatch not found: is this a Slurm login node?"
    load_settings
    mkdir -p "$out/slurm"
    local all active todo
    all=$(mktemp)
    active=$(mktemp)
    todo=$(mktemp)
    trap 'rm -f "$all" "$active" "$todo"' RETURN
    pending_lines "$scale" "$out" "$bin" > "$all"
    active_targets "$out" | cut -f1 > "$active"
    local failed=0 line target code
    while IFS= read -r line; do
        target=$(line_target "$line")
        grep -qxF "$target" "$active" && continue
        if [ -s "$target.exit" ] && [ "${RETRY_FAILED:-0}" != 1 ]; then
            code=$(cat "$target.exit")
            if [ "$code" != 3 ]; then
                failed=$((failed + 1))
                echo "slurm.sh: not resubmitted (failed with exit $code; RETRY_FAILED=1 retries): ${target#"$out"/runs/}" >&2
                continue
            fi
        fi
        printf '%s\n' "$line" >> "$todo"
    done < "$all"
    local n
    n=$(wc -l < "$todo")
    if [ "$n" -eq 0 ]; then
        echo "slurm.sh: nothing to submit ($(wc -l < "$active") runs pending or running, $failed failed)"
        # Nothing left to run: make the tables now if no task is still at work.
        [ -s "$active" ] || [ "$failed" -gt 0 ] || finish "$scale" "$out" "$bin"
        return 0
    fi
    local max chunk tasks stamp lines
    max=$(scontrol show config 2> /dev/null | awk '$1 == "MaxArraySize" { print $3 }')
    max=${max:-1001}
    chunk=${FLOWARREST_SLURM_CHUNK:-$(((n + max - 2) / (max - 1)))}
    [ "$chunk" -ge 1 ] || chunk=1
    tasks=$(((n + chunk - 1) / chunk))
    [ "$tasks" -le $((max - 1)) ] ||
        die "$n runs in chunks of $chunk need $tasks array tasks, more than MaxArraySize - 1 = $((max - 1)); raise FLOWARREST_SLURM_CHUNK"
    stamp=$(date +%Y%m%d-%H%M%S)-$$
    lines=$out/slurm/$stamp.lines
    cp "$todo" "$lines"
    mapfile -t opts < <(sbatch_options)
    local array_id final_id
    array_id=$(sbatch --parsable --job-name="fa-$scale" --array="0-$((tasks - 1))" --requeue --open-mode=append \
        --output="$out/slurm/$stamp.%a.log" "${opts[@]}" \
        --wrap "bash $here/slurm.sh task $lines $chunk")
    array_id=${array_id%%;*}
    printf '%s\t%s\t%s\n' "$array_id" "$lines" "$chunk" >> "$out/slurm/submissions"
    final_id=$(sbatch --parsable --job-name="fa-$scale-tables" --dependency="afterany:$array_id" \
        --output="$out/slurm/$stamp.finish.log" --time="$FLOWARREST_SLURM_TIME" --mem="$FLOWARREST_SLURM_MEM" \
        --cpus-per-task=1 ${FLOWARREST_SLURM_PARTITION:+--partition="$FLOWARREST_SLURM_PARTITION"} \
        ${FLOWARREST_SLURM_ACCOUNT:+--account="$FLOWARREST_SLURM_ACCOUNT"} \
        --wrap "bash $here/slurm.sh finish $scale $out $bin")
    final_id=${final_id%%;*}
    echo "slurm.sh: submitted $n runs as array job $array_id ($tasks tasks of $chunk); tables: job $final_id"
}

# Inside one array task: run its lines; requeue the task if one was interrupted.
task() {
    local lines=$1 chunk=$2
    local id=${SLURM_ARRAY_TASK_ID:?task runs inside a Slurm array task}
    local interrupted=0 failed=0 line target rc
    trap ':' TERM # time limit or preemption: let the runs write their checkpoints
    while IFS= read -r line; do
        target=$(line_target "$line")
        rc=0
        srun --ntasks=1 --cpus-per-task="${SLURM_CPUS_PER_TASK:-1}" bash -c "$line" &
        local pid=$!
        while :; do
            wait "$pid" && rc=0 || rc=$?
            kill -0 "$pid" 2> /dev/null || break
        done
        if [ "$rc" -ne 0 ]; then
            code=$(cat "$target.exit" 2> /dev/null || echo "$rc")
            if [ "$code" = 3 ]; then
                interrupted=1
                echo "task $id: interrupted (checkpoint written): $target" >&2
                break # the allocation is ending: leave the rest to the requeued task
            fi
            failed=1
            echo "task $id: failed with exit $code: $target" >&2
        fi
    done < <(task_lines "$lines" "$chunk" "$id")
    if [ "$interrupted" = 1 ]; then
        scontrol requeue "$SLURM_JOB_ID" || echo "task $id: could not requeue; the next submit resumes it" >&2
        exit 3
    fi
    [ "$failed" = 0 ]
}

# The dependent job: every run done -> make the tables and figures; else say what is missing.
finish() {
    local scale=$1 out=$2 bin=$3
    local missing
    missing=$(pending_lines "$scale" "$out" "$bin" | awk '{ print $3 }')
    if [ -n "$missing" ]; then
        echo "slurm.sh: $(wc -l <<< "$missing") runs not done; tables not made (see slurm-status):" >&2
        sed "s|^$out/runs/|  |" <<< "$missing" >&2
        return 1
    fi
    # shellcheck disable=SC2046
    make $(make_args "$scale" "$out" "$bin") all
}

# done / running / pending / interrupted / failed / todo per (friction, ratio) group.
status() {
    local scale=$1 out=$2 bin=$3
    local states
    states=$(mktemp)
    trap 'rm -f "$states"' RETURN
    active_targets "$out" > "$states"
    # every run of the scale, from the Makefile's list
    local runs
    # shellcheck disable=SC2046
    runs=$(make $(make_args "$scale" "$out" "$bin") print-runs)
    local pending
    pending=$(pending_lines "$scale" "$out" "$bin" | awk '{ print $3 }')
    {
        printf 'group\tdone\trunning\tpending\tinterrupted\tfailed\ttodo\n'
        while IFS= read -r target; do
            [ -n "$target" ] || continue
            local key=${target#"$out"/runs/}
            local group=${key%/*}
            local state=done
            if grep -qxF "$target" <<< "$pending"; then
                state=$(awk -F'\t' -v t="$target" '$1 == t { print $2; exit }' "$states")
                case "$state" in
                RUNNING | COMPLETING) state=running ;;
                PENDING | REQUEUED | REQUEUE_HOLD | CONFIGURING) state=pending ;;
                *)
                    if [ -s "$target.exit" ] && [ "$(cat "$target.exit")" != 3 ]; then
                        state=failed
                        echo "failed (exit $(cat "$target.exit")): $key" >&2
                    elif [ -s "${target%.tsv}.h5" ]; then
                        state=interrupted
                    else
                        state=todo
                    fi
                    ;;
                esac
            fi
            printf '%s\t%s\n' "$group" "$state"
        done <<< "$runs"
    } | awk -F'\t' 'NR == 1 { print; next }
        { n[$1, $2]++; if (!($1 in seen)) { seen[$1] = 1; order[++k] = $1 } }
        END { for (i = 1; i <= k; i++) { g = order[i]
                printf "%s\t%d\t%d\t%d\t%d\t%d\t%d\n", g, n[g, "done"], n[g, "running"],
                    n[g, "pending"], n[g, "interrupted"], n[g, "failed"], n[g, "todo"] } }'
}

case "$command" in
submit) [ $# -eq 3 ] || die "usage: slurm.sh submit SCALE OUT BIN"; submit "$@" ;;
status) [ $# -eq 3 ] || die "usage: slurm.sh status SCALE OUT BIN"; status "$@" ;;
task) [ $# -eq 2 ] || die "usage: slurm.sh task LINES CHUNK"; task "$@" ;;
finish) [ $# -eq 3 ] || die "usage: slurm.sh finish SCALE OUT BIN"; finish "$@" ;;
options) load_settings; sbatch_options ;; # the sbatch options of the settings, one per line (campaign.sh)
*) die "usage: slurm.sh submit|status|finish SCALE OUT BIN (see the header of repro/slurm.sh)" ;;
esac
