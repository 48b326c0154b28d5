#!/usr/bin/env bash
# The Slurm back end of repro/ against a real Slurm (docs/testing.md, "Slurm"):
#  1. installs slurmctld, slurmd, the Slurm client and MUNGE from Debian's packages if missing;
#  2. writes a single-node slurm.conf for this machine into a temporary folder and starts
#     munged (when not running), slurmctld and slurmd;
#  3. runs SCALE=smoke with plain make and through `make slurm`, and checks that the records
#     are the same apart from wall_s and that the tables and figures are identical;
#  4. sends SIGTERM to one running array task (scancel --signal=TERM), and checks that the run
#     was interrupted, its task requeued and resumed, and its record equals the plain one;
#  5. runs a tiny adaptive campaign with Slurm as its executor (repro/campaign.sh);
#  6. stops the daemons it started.
# Usage: bash scripts/test-slurm.sh [WORK_DIR]   (about 5-10 minutes on 2 cores)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="${1:-$(mktemp -d /tmp/flowarrest-slurm.XXXXXX)}"
mkdir -p "$work"
log() { echo "test-slurm: $*" >&2; }
fail() {
    log "FAILED: $*"
    exit 1
}

# 1. packages
if ! command -v slurmctld > /dev/null || ! command -v slurmd > /dev/null ||
    ! command -v sbatch > /dev/null || ! command -v munged > /dev/null; then
    log "installing slurmctld slurmd slurm-client munge"
    export DEBIAN_FRONTEND=noninteractive
    sudo_cmd=()
    [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
    "${sudo_cmd[@]}" apt-get install -y --no-install-recommends slurmctld slurmd slurm-client munge > "$work/apt.log" 2>&1 ||
        {
            "${sudo_cmd[@]}" apt-get update > /dev/null &&
                "${sudo_cmd[@]}" apt-get install -y --no-install-recommends slurmctld slurmd slurm-client munge > "$work/apt.log" 2>&1
        } || fail "could not install Slurm (see $work/apt.log)"
fi
[ "$(id -u)" -eq 0 ] || fail "slurmd must run as root in this test (run it as root, e.g. in CI)"

bash "$root/scripts/build.sh" >&2
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"

# 2. daemons
started_munge=0
if ! munge -n > /dev/null 2>&1; then
    mkdir -p /run/munge /var/log/munge /var/lib/munge
    chown munge:munge /run/munge /var/log/munge /var/lib/munge
    [ -s /etc/munge/munge.key ] || { mungekey --create --force && chown munge:munge /etc/munge/munge.key; }
    runuser -u munge -- /usr/sbin/munged
    started_munge=1
    for _ in $(seq 50); do munge -n > /dev/null 2>&1 && break; sleep 0.1; done
    munge -n > /dev/null 2>&1 || fail "munged did not start"
fi
host=$(hostname -s)
cpus=$(nproc)
mem=$(awk '/MemTotal/ { printf "%d", $2 / 1024 * 0.8 }' /proc/meminfo)
port=$((16800 + RANDOM % 100))
conf="$work/slurm.conf"
mkdir -p "$work/state" "$work/spool"
cat > "$conf" << EOF
ClusterName=flowarrest-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
SlurmctldPort=$port
SlurmdPort=$((port + 100))
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MaxArraySize=1001
KillWait=30
MinJobAge=600
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$conf"
stop_daemons() {
    scontrol shutdown > /dev/null 2>&1 || true
    sleep 1
    for f in "$work/slurmd.pid" "$work/slurmctld.pid"; do
        [ -s "$f" ] && kill "$(cat "$f")" 2> /dev/null || true
    done
    [ "$started_munge" = 1 ] && pkill -x munged 2> /dev/null || true
}
trap stop_daemons EXIT
slurmctld -f "$conf"
slurmd -f "$conf"
for _ in $(seq 100); do
    sinfo -h -o '%T' 2> /dev/null | grep -qx idle && break
    sleep 0.2
done
sinfo -h -o '%T' | grep -qx idle || fail "the node did not come up (see $work/slurmd.log, $work/slurmctld.log)"
log "slurm is up ($host, $cpus CPUs, conf $conf)"

# 3. the same scale both ways
plain="$work/plain"
cluster="$work/slurm"
make -s -C "$root/repro" SCALE=smoke OUT="$plain" BIN="$bin" -j "$cpus" all > "$work/plain.log" 2>&1 ||
    fail "plain make SCALE=smoke (see $work/plain.log)"
log "plain make done"
export FLOWARREST_SLURM_TIME=00:30:00 FLOWARREST_SLURM_MEM=500M
make -s -C "$root/repro" SCALE=smoke OUT="$cluster" BIN="$bin" slurm | tee "$work/submit.log"
array=$(awk '{ for (i = 1; i < NF; i++) if ($i == "job" && $(i - 1) == "array") print $(i + 1) }' "$work/submit.log")
[ -n "$array" ] || fail "no array job submitted"

# 4. SIGTERM to one running task while its simulate runs (a smoke run lasts seconds: when
# the signal comes too late for one task, try the next)
killed=""
task_log=""
for attempt in $(seq 8); do
    candidate=""
    for _ in $(seq 600); do
        while read -r task; do
            [ -n "$task" ] || continue
            if squeue -h -s -j "$task" -o '%i' 2> /dev/null | grep -q "\.0$"; then
                candidate=$task
                break
            fi
        done < <(squeue -h -r -t R -j "$array" -o '%i')
        [ -n "$candidate" ] && break
        sleep 0.1
    done
    [ -n "$candidate" ] || break
    sleep 0.5
    # scancel can report "Job can not be altered now, try again later" (and retry for a minute)
    # although the signal reached the step: the task's trap requeues it while scancel still
    # works on the array record. Its exit status therefore decides nothing; the task's log does.
    timeout 10 scancel --signal=TERM "$candidate" 2> "$work/scancel.err" ||
        log "attempt $attempt: scancel on $candidate: $(head -1 "$work/scancel.err" | grep . || echo "no answer within 10 s")"
    log "attempt $attempt: sent SIGTERM to task $candidate"
    # wait until the task has left the RUNNING state (finished, or requeued)
    for _ in $(seq 300); do
        squeue -h -r -t R -j "$array" -o '%i' | grep -qx "$candidate" || break
        sleep 0.2
    done
    task_log=$(ls "$cluster"/slurm/*."${candidate#*_}".log 2> /dev/null | head -1)
    if [ -n "$task_log" ] && grep -q "interrupted" "$task_log"; then
        killed=$candidate
        break
    fi
done
[ -n "$killed" ] || fail "no task could be interrupted while its run was under way"
log "task $killed was interrupted (its log: $(grep interrupted "$task_log"))"
make -s -C "$root/repro" SCALE=smoke OUT="$cluster" BIN="$bin" slurm-status > "$work/status-during.tsv" || true
for _ in $(seq 1800); do
    [ -z "$(squeue -h -u root -o '%i')" ] && break
    sleep 1
done
[ -z "$(squeue -h -u root -o '%i')" ] || fail "jobs still queued after 30 minutes"
make -s -C "$root/repro" SCALE=smoke OUT="$cluster" BIN="$bin" slurm-status | tee "$work/status-after.tsv"
awk -F'\t' 'NR > 1 && ($3 + $4 + $5 + $6 + $7) > 0 { bad = 1 } END { exit bad }' "$work/status-after.tsv" ||
    fail "slurm-status reports runs not done"

# records: equal apart from wall_s (the last column)
strip_wall() { grep -v '^#' "$1" | awk -F'\t' 'BEGIN { OFS = "\t" } { NF--; print }'; }
diff <(strip_wall "$plain/runs.tsv") <(strip_wall "$cluster/runs.tsv") > "$work/runs.diff" ||
    fail "records differ (see $work/runs.diff)"
diff <(strip_wall "$plain/groups.tsv") <(strip_wall "$cluster/groups.tsv") > /dev/null ||
    fail "groups.tsv differs (beyond the mean wall time) between plain make and slurm"
for f in ensemble.tsv powerlaw.tsv table.tsv table.md; do
    diff <(grep -v '^#' "$plain/$f") <(grep -v '^#' "$cluster/$f") > /dev/null ||
        fail "$f differs between plain make and slurm"
done
for f in fig2.png fig3.png fig4.png fig5.png; do
    cmp -s "$plain/$f" "$cluster/$f" || fail "$f differs between plain make and slurm"
done
# the interrupted run: resumed (its record is among the equal ones above) after a requeue
interrupted_run=$(sed -n 's/.*interrupted (checkpoint written): //p' "$task_log" | head -1)
[ -s "$interrupted_run" ] || fail "the interrupted run $interrupted_run has no record"
[ ! -e "$interrupted_run.exit" ] || fail "the interrupted run still has its exit marker"
log "the interrupted run ${interrupted_run#"$cluster"/runs/} finished after the requeue"
log "records (apart from wall_s), tables and figures equal; interrupted run resumed"

# 5. the adaptive campaign with Slurm as its executor (one array per round), tiny budget
campaign="$work/campaign"
FLOWARREST_CAMPAIGN_EXECUTOR=slurm bash "$root/repro/campaign.sh" "$campaign" "$bin" \
    "$root/data/scenes/small.ini" 100 1 1e-4 2 "--gamma-dot-min 5e-7" \
    "--ratio-lo 0.1 --ratio-hi 0.6 --bracket-seeds 1 --bracket-width 0.3 --design-seeds 2 --max-runs 8 --run-t-max 3000" \
    > "$work/campaign.log" 2>&1 || fail "the campaign through Slurm failed (see $work/campaign.log)"
grep -q 'phase done' "$campaign/campaign.log" || fail "the campaign did not finish (see $campaign/campaign.log)"
arrays=$(find "$campaign/slurm" -name 'round-*.job' -size +0 | wc -l)
[ "$arrays" -ge 2 ] || fail "expected one Slurm array per round, found $arrays"
[ -s "$campaign/table.tsv" ] || [ -s "$campaign/table_lognormal.tsv" ] || fail "the campaign made no table"
log "campaign through Slurm: $arrays arrays, $(awk 'NR > 1' "$campaign/runs.tsv" | wc -l) runs, tables made"
log "passed"
