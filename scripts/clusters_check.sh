#!/usr/bin/env bash
# Issue 36's engines for real, as docs/clusters.md shows them: a single-node Slurm cluster
# (Debian's slurm-wlm and munge, started here on 127.0.0.1) runs examples/clusters/sweep.sbatch as
# a 4-task array and merges it with a job that depends on it, exactly the commands of the docs;
# the Kubernetes Indexed Job's container command (examples/clusters/sweep-indexed-job.yaml) runs in
# 4 local processes with JOB_COMPLETION_INDEX 0 to 3. Each merge must equal the one-machine sweep
# of the same file and N: sweep.csv, sweep.parquet, the histogram, runs/ and the summary (its wall
# time aside). Every daemon it started is stopped on exit, also when it fails.
#
#   scripts/clusters_check.sh BIN_DIR      (the folder of a built gvdeploy)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$(cd "${1:-$root/target/debug}" && pwd)"
export PATH="$bin:$PATH"
work="$(mktemp -d /tmp/gvdeploy-clusters.XXXXXX)"
started_munge=""
stop() {
    local code=$?
    for pid in "$work/slurmd.pid" "$work/slurmctld.pid"; do
        [ -f "$pid" ] && kill "$(cat "$pid")" 2>/dev/null || true
    done
    if [ -n "$started_munge" ] && [ -f /run/munge/munged.pid ]; then
        kill "$(cat /run/munge/munged.pid)" 2>/dev/null || true
    fi
    sleep 0.5
    if [ "$code" -ne 0 ]; then
        echo "clusters_check: failed ($code); the daemons' logs:" >&2
        tail -n 20 "$work"/*.log >&2 2>/dev/null || true
    fi
    rm -rf "$work"
    exit "$code"
}
trap stop EXIT

# a small sweep: the paper's agents on point masses, faults drawn, some runs unsafe
cp "$root/crates/gvdeploy-cli/tests/data/sweep_beyond.toml" "$work/small.toml"
runs=10
code=0
gvdeploy sweep "$work/small.toml" --runs $runs --keep unsafe --out "$work/one" --quiet >/dev/null 2>&1 || code=$?
[ "$code" -eq 0 ] || [ "$code" -eq 3 ] || { echo "clusters_check: the one-machine sweep failed ($code)" >&2; exit 1; }

same() { # same DIR: DIR equals the one-machine sweep
    for f in sweep.csv sweep.parquet margins.svg margins.png; do cmp "$work/one/$f" "$1/$f"; done
    diff -r "$work/one/runs" "$1/runs"
    python3 - "$work/one/sweep_summary.json" "$1/sweep_summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for s in (a, b):
    s.pop("wall_time_s")
assert a == b, (a, b)
PY
}

# --- Slurm: munge, slurmctld and slurmd on this machine, only inside a network namespace whose
# one interface is the loopback (scripts/test.sh runs this under `unshare -n`): slurmctld listens
# on every interface
if ip -o link show | grep -qv ': lo:'; then
    echo "clusters_check: skipped: Slurm runs only in a private network namespace (unshare -n), where nothing but the loopback can reach its daemons" >&2
    exit 0
fi
# --- Slurm: munge, slurmctld and slurmd on this machine. In a network namespace of only the
# loopback, glibc's getaddrinfo (AI_ADDRCONFIG, as Slurm asks) finds no address without a second
# one besides 127.0.0.1: 127.0.0.2 on lo, still the loopback
if ! ip -4 addr show | grep -v "inet 127.0.0.1/" | grep -q "inet "; then
    ip addr add 127.0.0.2/8 dev lo
fi
mkdir -p /run/munge && chown munge:munge /run/munge
if ! pgrep -x munged >/dev/null; then
    runuser -u munge -- /usr/sbin/munged
    started_munge=1
fi
mkdir -p "$work/state" "$work/spool"
host="$(hostname -s)"
node="$(slurmd -C | head -n 1)"
cat > "$work/slurm.conf" <<CONF
ClusterName=gvdeploy-check
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
# slurmd binds 127.0.0.1 (its NodeAddr), not every interface; slurmctld 22.05 binds every
# interface whatever it is told, hence the private network namespace above
CommunicationParameters=NoInAddrAny
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=check Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld
slurmd
deadline=$((SECONDS + 30))
while [ $SECONDS -lt $deadline ]; do
    timeout 5 sinfo -h -o %T 2>/dev/null | grep -q idle && break
    sleep 0.2
done
timeout 5 sinfo -h -o %T | grep -q idle || { echo "clusters_check: the Slurm node never became idle" >&2; exit 1; }
mkdir -p "$work/slurm" && cd "$work/slurm"
export SCENARIO="$work/small.toml" RUNS=$runs OUT=campaign
# docs/clusters.md, "Slurm", as written
jobid=$(sbatch --parsable "$root/examples/clusters/sweep.sbatch")
merged=0
sbatch --wait --quiet --output=merge.log --dependency=afterany:$jobid --wrap 'gvdeploy sweep merge campaign/shard-* --out campaign/merged' || merged=$?
[ "$merged" -eq "$code" ] || { echo "clusters_check: the Slurm merge exited $merged, the one-machine sweep $code" >&2; cat merge.log sweep-*.log >&2; exit 1; }
ls -d campaign/shard-* | wc -l | grep -qx 4
grep -l "from SLURM_ARRAY_TASK_ID=" sweep-*.log | wc -l | grep -qx 4
same "$work/slurm/campaign/merged"
echo "clusters_check: Slurm: 4 array tasks (job $jobid) merged equal the one-machine sweep of $runs runs (exit $code)"

# --- Kubernetes: the Indexed Job's container command, in 4 local processes
mkdir -p "$work/k8s/scenario" && cp "$work/small.toml" "$work/k8s/scenario/paper.toml"
command=$(python3 -c '
import json, re, sys
t = open(sys.argv[1]).read()
print(json.loads(re.search(r"command: (\[.*\])", t).group(1))[2])' "$root/examples/clusters/sweep-indexed-job.yaml")
command=${command//\/scenario/$work/k8s/scenario}
command=${command//\/campaign/$work/k8s/campaign}
command=${command//--runs 1000/--runs $runs}
for i in 0 1 2 3; do JOB_COMPLETION_INDEX=$i sh -c "$command" 2>/dev/null >/dev/null; done
merged=0
gvdeploy sweep merge "$work"/k8s/campaign/shard-* --out "$work/k8s/merged" >/dev/null 2>&1 || merged=$?
[ "$merged" -eq "$code" ]
same "$work/k8s/merged"
echo "clusters_check: Kubernetes: 4 pods' command with JOB_COMPLETION_INDEX 0-3 merged equal the one-machine sweep (exit $code)"
