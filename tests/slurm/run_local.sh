#!/usr/bin/env bash
# A Slurm cluster of one machine, for the cluster recipe in examples/slurm/:
#   tests/slurm/run_local.sh [AEROCAP_BINARY]
# installs Slurm 22.05 and munge from the Debian packages when missing (needs root), starts
# munged, slurmctld and slurmd in a scratch directory (no systemd, proctrack/linuxproc,
# task/none: no cgroups), submits a 4-task job array of a 20,000-case Monte Carlo and its merge
# (--dependency=afterok) through examples/slurm/submit.sh, requeues the merge job after a
# simulated interruption and after it finished, runs the same campaign as one
# process, and compares the two: cases.parquet row for row and bit for bit (metadata aside,
# which names the command) and summary.json byte for byte. It stops the daemons it started, by
# PID, and prints one summary line; exit 0 only if the results are equal.
# Environment: CASES (20000), SHARDS (4), SEED (2026), BATCH_CASES (2048), KEEP=1 keeps the
# scratch directory, VERBOSE=1 reports each step on stderr, SLURM_TIMEOUT_S (600) bounds the
# wait for the jobs.
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
CASES=${CASES:-20000}
SHARDS=${SHARDS:-4}
SEED=${SEED:-2026}
BATCH_CASES=${BATCH_CASES:-2048}
SLURM_TIMEOUT_S=${SLURM_TIMEOUT_S:-600}
t_start=$(date +%s)
say() { [[ "${VERBOSE:-0}" == 1 ]] && echo "slurm-local: $*" >&2 || true; }
fail() { echo "slurm-local: FAILED: $*"; exit 1; }

# --- the binary -----------------------------------------------------------------------------
bin=${1:-}
if [[ -z "$bin" ]]; then
    for b in "$repo/target/release/aerocap" "$repo/target/debug/aerocap"; do
        [[ -x "$b" ]] && { bin=$b; break; }
    done
fi
if [[ -z "$bin" ]]; then
    say "building aerocap (release)"
    (cd "$repo" && cargo build --release --quiet)
    bin=$repo/target/release/aerocap
fi
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")

# --- Slurm and munge ------------------------------------------------------------------------
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null \
    || ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
    [[ $(id -u) == 0 ]] || fail "Slurm is not installed and installing it needs root"
    say "installing slurmctld, slurmd, slurm-client, munge (Debian packages)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >/dev/null
    apt-get install -y -qq --no-install-recommends slurmctld slurmd slurm-client munge >/dev/null
fi

# --- a Python that reads Parquet, for the comparison ------------------------------------------
py=""
for p in "${PYTHON:-}" "$repo/.venv/bin/python" python3; do
    [[ -n "$p" ]] && "$p" -c 'import pyarrow' 2>/dev/null && { py=$p; break; }
done

# --- scratch directory and daemons ------------------------------------------------------------
W=$(mktemp -d /tmp/aerocap-slurm.XXXXXX)
chmod 755 "$W"
pids=()
cleanup() {
    for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
    for pid in "${pids[@]}"; do
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$pid" 2>/dev/null || true
    done
    if [[ "${KEEP:-0}" == 1 ]]; then say "kept $W"; else rm -rf "$W"; fi
}
trap cleanup EXIT
if [[ -z "$py" ]]; then
    say "creating a venv with pyarrow for the comparison"
    python3 -m venv "$W/venv"
    "$W/venv/bin/pip" install --quiet --disable-pip-version-check pyarrow
    py=$W/venv/bin/python
fi

mkdir -p "$W/munge" "$W/state" "$W/spool" "$W/logs" "$W/campaign"
chmod 711 "$W/munge"
dd if=/dev/urandom of="$W/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$W/munge/munge.key"
sock=$W/munge/munge.sock
munged --foreground --force --key-file="$W/munge/munge.key" --socket="$sock" \
    --pid-file="$W/munge/munged.pid" --log-file="$W/munge/munged.log" \
    --seed-file="$W/munge/munged.seed" >"$W/munge/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [[ -S "$sock" ]] && break; sleep 0.1; done
[[ -S "$sock" ]] || fail "munged did not start: $(tail -n 3 "$W/munge/munged.out" 2>/dev/null)"

host=$(hostname -s)
port=$((20000 + RANDOM % 20000))
cat > "$W/slurm.conf" <<CONF
ClusterName=aerocap-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/logs/slurmctld.log
SlurmdLogFile=$W/logs/slurmd.log
NodeName=localnode NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=localnode Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$W/slurm.conf
version=$(sbatch --version | awk '{print $2}')
slurmctld -D -c -f "$SLURM_CONF" >"$W/logs/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N localnode -f "$SLURM_CONF" >"$W/logs/slurmd.out" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 300); do
    state=$(sinfo -h -n localnode -o %T 2>/dev/null || true)
    [[ "$state" == idle* ]] && break
    sleep 0.2
done
[[ "$state" == idle* ]] || fail "the node is '$state', not idle; see $W/logs (KEEP=1)"
say "Slurm $version up (slurmctld, slurmd, munged: pids ${pids[*]})"

# --- the cluster run: job array + merge through the example scripts ----------------------------
export CAMPAIGN=$W/campaign AEROCAP=$bin CASES SEED BATCH_CASES
export SBATCH_ARGS="--chdir=$W/logs"
t_jobs=$(date +%s)
submitted=$("$repo/examples/slurm/submit.sh" "$SHARDS")
say "$submitted"
merge_job=$(sed -E 's/.*merge job ([0-9]+).*/\1/' <<<"$submitted")
deadline=$((t_jobs + SLURM_TIMEOUT_S))
while [[ -n "$(squeue -h -j "$merge_job" 2>/dev/null)" ]]; do
    (( $(date +%s) < deadline )) || fail "jobs still queued after ${SLURM_TIMEOUT_S} s"
    sleep 0.5
done
t_cluster=$(( $(date +%s) - t_jobs ))
[[ -f "$CAMPAIGN/merged/summary.json" ]] \
    || fail "no merged result; logs: $(tail -n 3 "$W"/logs/*.log 2>/dev/null | tr '\n' ' ')"

# --- the merge job requeued: once after an interruption, once after it finished --------------------
# What a kill of the merge leaves (its manifest not complete, a temporary of a process that is
# gone), then the same merge job again; then once more on the finished directory (verified and
# left alone). Both must exit 0, the temporary must be gone, and the result is compared below.
rerun_merge() {
    local job
    job=$(sbatch --parsable $SBATCH_ARGS --export=ALL "$repo/examples/slurm/merge.sbatch")
    job=${job%%;*}
    while [[ -n "$(squeue -h -j "$job" 2>/dev/null)" ]]; do
        (( $(date +%s) < deadline )) || fail "merge job $job still queued after ${SLURM_TIMEOUT_S} s"
        sleep 0.5
    done
    [[ -s "$CAMPAIGN/merged.json" ]] || fail "requeued merge job $job wrote no report"
}
"$py" - "$CAMPAIGN/merged/manifest.json" <<'PY'
import json, sys
p = sys.argv[1]
m = json.load(open(p))
m["complete"] = False
json.dump(m, open(p, "w"), indent=2)
PY
dead=4000000
while [[ -e /proc/$dead ]]; do dead=$((dead + 1)); done
stale=$CAMPAIGN/merged/cases.parquet.aerocap-tmp-$dead
echo partial > "$stale"
rm -f "$CAMPAIGN/merged.json"
rerun_merge
[[ ! -e "$stale" ]] || fail "the requeued merge left the interrupted merge's temporary"
grep -q '"already_complete": false' "$CAMPAIGN/merged.json" || fail "the requeued merge did not redo the merge"
rm -f "$CAMPAIGN/merged.json"
rerun_merge
grep -q '"already_complete": true' "$CAMPAIGN/merged.json" || fail "the merge of a finished directory did not leave it alone"
say "merge requeued twice (interrupted, finished): both exit 0"

# --- the same campaign as one process -----------------------------------------------------------
"$bin" montecarlo --cases "$CASES" --seed "$SEED" --batch-cases "$BATCH_CASES" \
    --out "$W/one" --quiet --json > "$W/one.json"

# --- compare ------------------------------------------------------------------------------------
verdict=$("$py" - "$CAMPAIGN/merged/cases.parquet" "$W/one/cases.parquet" <<'PY'
import sys
import pyarrow as pa, pyarrow.parquet as pq

def ipc(path):
    # The data alone, in one chunk per column: equal bytes = equal bits.
    t = pq.read_table(path).replace_schema_metadata(None).combine_chunks()
    sink = pa.BufferOutputStream()
    with pa.ipc.new_stream(sink, t.schema) as w:
        w.write_table(t)
    return t.num_rows, sink.getvalue().to_pybytes()

(na, a), (nb, b) = ipc(sys.argv[1]), ipc(sys.argv[2])
print(f"{na} {nb} {'equal' if a == b and na == nb else 'different'}")
PY
)
read -r rows_cluster rows_one data <<<"$verdict"
if cmp -s "$CAMPAIGN/merged/summary.json" "$W/one/summary.json"; then summary=identical; else summary=different; fi
total=$(( $(date +%s) - t_start ))
line="Slurm $version, $SHARDS-task array of $CASES cases (seed $SEED) + merge (afterok) in ${t_cluster} s, merge requeued after an interruption and after finishing: merged $rows_cluster rows vs one process $rows_one rows, data $data, summary.json $summary (${total} s in all)"
if [[ "$data" == equal && "$summary" == identical && "$rows_cluster" == "$CASES" ]]; then
    echo "slurm-local: PASS: $line"
else
    echo "slurm-local: FAIL: $line"
    exit 1
fi
