#!/bin/bash
# A throw-away single-node Slurm cluster for tests: munged, slurmctld and slurmd on this
# host, all state, sockets, logs and pid files under one folder, nothing in /etc.
#
#   slurm_test_cluster.sh up DIR     # start; prints `export SLURM_CONF=DIR/slurm.conf`
#   slurm_test_cluster.sh down DIR   # stop the daemons started by `up DIR`
#
# Needs Debian's `slurm-wlm` and `munge` packages, and root (slurmd runs jobs as the
# submitting user). Ports default to 6817/6818; override with SLURMCTLD_PORT and
# SLURMD_PORT. Accounting is off, so use `squeue` (not `sacct`) to follow jobs.
set -euo pipefail

cmd=${1:?usage: slurm_test_cluster.sh up|down DIR}
dir=${2:?usage: slurm_test_cluster.sh up|down DIR}

stop() {
    for d in slurmd slurmctld munged; do
        local pidfile="$dir/$d.pid"
        [[ -f "$pidfile" ]] || continue
        local pid
        pid=$(cat "$pidfile")
        if kill -0 "$pid" 2>/dev/null; then
            kill "$pid" || true
            for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
            kill -9 "$pid" 2>/dev/null || true
        fi
        rm -f "$pidfile"
    done
}

case "$cmd" in
down)
    stop
    exit 0
    ;;
up) ;;
*)
    echo "unknown command $cmd: expected up or down" >&2
    exit 2
    ;;
esac

for bin in munged slurmctld slurmd sbatch squeue sinfo; do
    command -v "$bin" >/dev/null || [[ -x "/usr/sbin/$bin" ]] || {
        echo "$bin not found: install the slurm-wlm and munge packages" >&2
        exit 3
    }
done
export PATH="$PATH:/usr/sbin"

mkdir -p "$dir"/{state,spool,munge}
dir=$(cd "$dir" && pwd)
host=$(hostname -s)
cpus=$(nproc)

# munge: a private key and socket, so the host's munge (if any) is untouched.
if [[ ! -f "$dir/munge/munge.key" ]]; then
    dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
fi
chmod 700 "$dir/munge"
chmod 400 "$dir/munge/munge.key"
munged --force \
    --socket="$dir/munge/munge.socket" \
    --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munged.pid" \
    --log-file="$dir/munged.log" \
    --seed-file="$dir/munge/munge.seed"

cat >"$dir/slurm.conf" <<CONF
ClusterName=impasto-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=${SLURMCTLD_PORT:-6817}
SlurmdPort=${SLURMD_PORT:-6818}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=impasto Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"

slurmctld -i -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"

# Wait until the node accepts work.
for _ in $(seq 300); do
    state=$(sinfo -h -N -o '%T' 2>/dev/null | head -n1 || true)
    if [[ "$state" == idle* || "$state" == mixed* ]]; then
        echo "export SLURM_CONF=$SLURM_CONF"
        exit 0
    fi
    sleep 0.1
done
echo "the test cluster did not come up (node state: ${state:-none}); logs in $dir:" >&2
tail -n 20 "$dir"/slurmctld.log "$dir"/slurmd.log "$dir"/munged.log >&2 || true
stop
exit 1
