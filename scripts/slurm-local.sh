#!/usr/bin/env bash
# Start/stop a one-node SLURM cluster on this machine (for the SLURM profile and its test).
#
#   sudo apt-get install -y slurm-wlm munge      # Debian/Ubuntu packages, once
#   scripts/slurm-local.sh start                 # munged + slurmctld + slurmd, no systemd
#   sinfo; snakemake --profile workflow/profiles/slurm --configfile config/test.yaml
#   scripts/slurm-local.sh status | stop
#
# One node (this host) with 2 CPUs, accounting off (the snakemake SLURM plugin then needs
# --slurm-status-command squeue and --slurm-no-account, both set in workflow/profiles/slurm).
# Needs root (daemons, /etc/slurm/slurm.conf). Override with environment variables:
#   SLURM_LOCAL_CPUS (2), SLURM_LOCAL_MEM_MB (free memory minus 512, at most 8000),
#   SLURM_LOCAL_STATE (/var/lib/slurm-local: spool, state, logs, pid files),
#   SLURM_CONF (/etc/slurm/slurm.conf).
set -euo pipefail

CPUS=${SLURM_LOCAL_CPUS:-2}
STATE=${SLURM_LOCAL_STATE:-/var/lib/slurm-local}
CONF=${SLURM_CONF:-/etc/slurm/slurm.conf}
NODE=$(hostname -s)
MUNGE_SOCKET_DIR=/run/munge

die() { echo "slurm-local: $*" >&2; exit 1; }

need() {
    for b in munged slurmctld slurmd sinfo; do
        command -v "$b" >/dev/null 2>&1 || [ -x "/usr/sbin/$b" ] ||
            die "$b not found: apt-get install -y slurm-wlm munge"
    done
    [ "$(id -u)" -eq 0 ] || die "run as root (it starts daemons and writes $CONF)"
}

mem_mb() {
    if [ -n "${SLURM_LOCAL_MEM_MB:-}" ]; then echo "$SLURM_LOCAL_MEM_MB"; return; fi
    local free
    free=$(awk '/MemAvailable/ {print int($2/1024)}' /proc/meminfo)
    free=$((free - 512))
    [ "$free" -gt 8000 ] && free=8000
    [ "$free" -lt 1000 ] && free=1000
    echo "$free"
}

write_conf() {
    mkdir -p "$(dirname "$CONF")" "$STATE"/{ctld,slurmd,log,run}
    cat >"$CONF" <<EOF
# one-node test cluster written by scripts/slurm-local.sh (dcfpb); accounting off
ClusterName=dcfpb-local
SlurmctldHost=$NODE
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/slurmd
SlurmctldPidFile=$STATE/run/slurmctld.pid
SlurmdPidFile=$STATE/run/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
SlurmctldTimeout=30
SlurmdTimeout=60
InactiveLimit=0
MinJobAge=300
KillWait=10
NodeName=$NODE CPUs=$CPUS RealMemory=$(mem_mb) State=UNKNOWN
PartitionName=main Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munge() {
    if pgrep -x munged >/dev/null; then return; fi
    [ -s /etc/munge/munge.key ] || {
        if command -v mungekey >/dev/null; then mungekey --create --force; else
            dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none; fi
    }
    mkdir -p "$MUNGE_SOCKET_DIR" /var/lib/munge /var/log/munge
    if id munge >/dev/null 2>&1; then
        chown munge:munge /etc/munge/munge.key "$MUNGE_SOCKET_DIR" /var/lib/munge /var/log/munge
        chmod 0400 /etc/munge/munge.key
        chmod 0755 "$MUNGE_SOCKET_DIR"
        runuser -u munge -- /usr/sbin/munged
    else
        chmod 0400 /etc/munge/munge.key
        /usr/sbin/munged --force
    fi
    for _ in $(seq 20); do munge -n </dev/null >/dev/null 2>&1 && return; sleep 0.5; done
    die "munged did not come up (see /var/log/munge/munged.log)"
}

start() {
    need
    write_conf
    start_munge
    pgrep -x slurmctld >/dev/null || /usr/sbin/slurmctld -f "$CONF"
    pgrep -x slurmd >/dev/null || /usr/sbin/slurmd -f "$CONF"
    for _ in $(seq 60); do
        if sinfo -h -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
            echo "slurm-local: node $NODE up ($CPUS CPUs, $(mem_mb) MB); logs in $STATE/log"
            sinfo
            return
        fi
        sleep 1
    done
    scontrol update nodename="$NODE" state=resume 2>/dev/null || true
    sinfo -h -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)' && { sinfo; return; }
    die "the node did not become idle; see $STATE/log/slurmctld.log and slurmd.log"
}

stop_one() {  # name pidfile: stop the daemon this script started (by its pid file only)
    local pid=""
    [ -f "$2" ] && pid=$(cat "$2" 2>/dev/null || true)
    [ -z "$pid" ] && { echo "slurm-local: $1: no pid file $2, not stopping anything"; return 0; }
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 20); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.5; done
    kill -9 "$pid" 2>/dev/null || true
}

stop() {
    [ "$(id -u)" -eq 0 ] || die "run as root"
    stop_one slurmd "$STATE/run/slurmd.pid"
    stop_one slurmctld "$STATE/run/slurmctld.pid"
    if id munge >/dev/null 2>&1; then runuser -u munge -- /usr/sbin/munged --stop 2>/dev/null || true
    else /usr/sbin/munged --stop 2>/dev/null || true; fi
    echo "slurm-local: stopped"
}

status() {
    for d in munged slurmctld slurmd; do
        if pgrep -x "$d" >/dev/null; then echo "$d: running (pid $(pgrep -x "$d" | tr '\n' ' '))"; else echo "$d: stopped"; fi
    done
    sinfo 2>/dev/null || true
}

case "${1:-}" in
    start) start ;;
    stop) stop ;;
    restart) stop; start ;;
    status) status ;;
    *) echo "usage: $0 start|stop|restart|status" >&2; exit 2 ;;
esac
