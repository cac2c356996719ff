#!/usr/bin/env bash
# A one-node SLURM cluster on localhost, for tests: Debian's slurm-wlm and
# munge, started by hand (no systemd) with everything in one directory.
#
#   scripts/slurm-env.sh install          # apt-get install slurm-wlm munge, when missing
#   scripts/slurm-env.sh start DIR        # write DIR/slurm.conf, start munged, slurmctld, slurmd
#   scripts/slurm-env.sh stop DIR         # stop them, by the PIDs recorded in DIR/*.pid
#
# `start` installs first if needed, picks free ports, waits until the node is
# idle and prints `SLURM_CONF=DIR/slurm.conf`: export it for sbatch, squeue
# and scancel. The daemons' PIDs are in DIR/munged.pid, DIR/slurmctld.pid and
# DIR/slurmd.pid (tests/slurm.rs stops them by PID, also when a test fails).
set -euo pipefail

need() { command -v slurmctld >/dev/null && command -v slurmd >/dev/null \
    && command -v sbatch >/dev/null && command -v munged >/dev/null; }

install() {
    need && return 0
    if [ "$(id -u)" != 0 ]; then
        echo "slurm-env: slurm-wlm and munge are missing and installing them needs root (apt-get install slurm-wlm munge)" >&2
        exit 1
    fi
    echo "slurm-env: installing slurm-wlm and munge with apt-get" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >&2
    apt-get install -y -qq --no-install-recommends slurm-wlm munge >&2
    need
}

free_port() {
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])' 2>/dev/null \
        || echo $((20000 + RANDOM % 20000))
}

wait_for() { # seconds, command...
    local n=$(( $1 * 10 )); shift
    for _ in $(seq "$n"); do "$@" >/dev/null 2>&1 && return 0; sleep 0.1; done
    return 1
}

start() {
    local d; d="$(mkdir -p "$1" && cd "$1" && pwd)"
    install
    mkdir -p "$d/state" "$d/spool" "$d/munge"
    chmod 0755 "$d" "$d/munge"
    # munge: a fresh key, its own socket
    dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 status=none
    chmod 0400 "$d/munge/munge.key"
    munged --force --key-file="$d/munge/munge.key" --socket="$d/munge/munge.socket" \
        --pid-file="$d/munged.pid" --log-file="$d/munged.log" --seed-file="$d/munge/munge.seed"
    wait_for 10 test -S "$d/munge/munge.socket" || { echo "slurm-env: munged did not start (see $d/munged.log)" >&2; exit 1; }
    local cpus; cpus="$(nproc)"
    cat > "$d/slurm.conf" <<CONF
ClusterName=rmurestest
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/munge/munge.socket
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/slurmctld.log
SlurmdLogFile=$d/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
KillWait=5
MinJobAge=300
NodeName=localhost CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF="$d/slurm.conf"
    slurmctld -f "$SLURM_CONF"
    wait_for 20 test -s "$d/slurmctld.pid" || { echo "slurm-env: slurmctld did not start (see $d/slurmctld.log)" >&2; exit 1; }
    slurmd -f "$SLURM_CONF" -N localhost
    wait_for 20 test -s "$d/slurmd.pid" || { echo "slurm-env: slurmd did not start (see $d/slurmd.log)" >&2; exit 1; }
    if ! wait_for 60 sh -c 'sinfo -h -N -o %t | grep -qx idle'; then
        echo "slurm-env: the node did not become idle: $(sinfo -h -N -o '%t %E' 2>&1)" >&2
        exit 1
    fi
    echo "SLURM_CONF=$SLURM_CONF"
}

stop() {
    local d="$1"
    for p in slurmd slurmctld munged; do
        if [ -s "$d/$p.pid" ]; then
            local pid; pid="$(cat "$d/$p.pid")"
            kill "$pid" 2>/dev/null || true
            for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
            kill -9 "$pid" 2>/dev/null || true
        fi
    done
}

case "${1:-}" in
    install) install ;;
    start) start "${2:?usage: slurm-env.sh start DIR}" ;;
    stop) stop "${2:?usage: slurm-env.sh stop DIR}" ;;
    *) sed -n '2,13p' "$0" >&2; exit 2 ;;
esac
