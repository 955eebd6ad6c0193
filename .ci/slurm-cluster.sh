#!/usr/bin/env bash
# A one-node SLURM cluster on this machine, for tests/workflow/test_slurm.py: munged, slurmctld and
# slurmd started by hand, everything (config, keys, state, logs, pid files) in one folder.
#
#   .ci/slurm-cluster.sh start DIR   # start the daemons; then SLURM_CONF=DIR/slurm.conf for clients
#   .ci/slurm-cluster.sh stop DIR    # cancel its jobs, stop its daemons (by their pid files)
#
# Ports: SLURMCTLD_PORT (6817) and SLURMD_PORT (6818). Needs root (slurmd runs jobs as their
# user) and Debian's slurmctld, slurmd, slurm-client and munge (.ci/system-packages.sh).
# Exit status 3: this machine cannot run the cluster (the reason is the last line of stderr).
#
# The node is this host with its CPUs and memory (`slurmd -C`), one default partition, munge
# authentication on a private socket, no accounting database (the executor then polls squeue,
# which needs finished jobs to stay listed: MinJobAge). Commands inside a job (the executor's
# `srun`) run without SLURM_CONF and look for /etc/slurm/slurm.conf, then /run/slurm/conf/ (where
# a "configless" slurmd keeps its copy): the script links /run/slurm/conf to DIR while the cluster
# runs, touching nothing else outside DIR.
set -euo pipefail

usage() { echo "usage: $0 start|stop DIR" >&2; exit 2; }
cannot() { echo "slurm-cluster: cannot run a SLURM cluster here: $*" >&2; exit 3; }
[ $# -eq 2 ] || usage
action=$1
dir=$(realpath -m "$2")
ctld_port=${SLURMCTLD_PORT:-6817}
slurmd_port=${SLURMD_PORT:-6818}
export SLURM_CONF="$dir/slurm.conf"

# The pid in a pid file, if that process is alive (and not a zombie).
running() { local state; state=$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null) && [ "$state" != Z ]; }
alive() { local pid; pid=$(cat "$1" 2>/dev/null) && running "$pid" && echo "$pid"; }

show_logs() {
    for log in "$dir"/log/*.log; do
        [ -f "$log" ] && { echo "--- $log" >&2; tail -n 20 "$log" >&2; }
    done
}

start() {
    for tool in munged slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
        command -v "$tool" > /dev/null || cannot "$tool is not installed" \
            "(Debian: apt-get install slurmctld slurmd slurm-client munge)"
    done
    [ "$(id -u)" -eq 0 ] || cannot "slurmd must run as root (it starts jobs as their user)"
    [ ! -e "$dir/slurmctld.pid" ] || { echo "slurm-cluster: $dir is in use; stop it first" >&2; exit 1; }
    # /etc/slurm/slurm.conf or a live /run/slurm/conf: a real cluster here, which jobs would use
    [ ! -e /etc/slurm/slurm.conf ] || cannot "/etc/slurm/slurm.conf exists (a cluster is set up here)"
    [ ! -e /run/slurm/conf ] || cannot "/run/slurm/conf exists (a configless slurmd runs here)"
    local user host node
    user=$(id -un)
    host=$(hostname -s)
    # this host as slurmd sees it: NodeName=... CPUs=... RealMemory=...
    node=$(slurmd -C | head -n 1)
    [[ $node == NodeName=* ]] || cannot "slurmd -C printed no node line: $node"
    mkdir -p "$dir"/{log,state,spool,munge,munge-key}
    # munged: its socket's folders open to all (clients connect), its key's to no one else
    chmod 755 "$dir" "$dir/munge"
    chmod 700 "$dir/munge-key"
    dd if=/dev/urandom of="$dir/munge-key/munge.key" bs=1024 count=1 status=none
    chmod 400 "$dir/munge-key/munge.key"
    munged --socket="$dir/munge/munge.socket.2" --key-file="$dir/munge-key/munge.key" \
        --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" \
        --seed-file="$dir/munge-key/munged.seed"

    cat > "$SLURM_CONF" <<EOF
# Written by .ci/slurm-cluster.sh: a one-node cluster for the tests.
ClusterName=hexapod-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket.2
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
# The executor's squeue polling sees a finished job only while slurmctld lists it.
MinJobAge=300
# A cancelled job's processes get SIGTERM, then SIGKILL this many seconds later.
KillWait=5
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=main Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF

    [ -d /run/slurm ] || { mkdir -p /run/slurm && touch "$dir/made-run-slurm"; }
    ln -sfn "$dir" /run/slurm/conf
    slurmctld -f "$SLURM_CONF" -i
    slurmd -N "$host" -f "$SLURM_CONF"
    local state=""
    for _ in $(seq 60); do
        state=$(sinfo -h -o %T 2>/dev/null || true)
        [ "$state" = idle ] && { echo "slurm-cluster: node $host idle ($dir)"; return 0; }
        sleep 0.5
    done
    show_logs
    stop
    cannot "the node did not come up (state: ${state:-none})"
}

stop() {
    # Jobs first: a job's processes (slurmstepd) outlive slurmd.
    if [ -n "$(alive "$dir/slurmctld.pid")" ]; then
        scancel --full --user="$(id -un)" 2>/dev/null || true
        for _ in $(seq 40); do
            [ -z "$(squeue -h -t running,completing,pending 2>/dev/null)" ] && break
            sleep 0.5
        done
    fi
    local pid
    for daemon in slurmd slurmctld munged; do
        pid=$(alive "$dir/$daemon.pid") || continue
        kill "$pid"
        for _ in $(seq 40); do running "$pid" || break; sleep 0.25; done
        if running "$pid"; then kill -9 "$pid"; fi
    done
    rm -f "$dir"/{slurmd,slurmctld,munged}.pid
    # the link for commands inside jobs, if it points here
    if [ "$(readlink /run/slurm/conf 2>/dev/null)" = "$dir" ]; then rm -f /run/slurm/conf; fi
    if [ -e "$dir/made-run-slurm" ]; then rmdir /run/slurm 2>/dev/null || true; rm -f "$dir/made-run-slurm"; fi
    echo "slurm-cluster: stopped ($dir)"
}

case $action in
    start) start ;;
    stop) stop ;;
    *) usage ;;
esac
