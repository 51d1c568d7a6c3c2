#!/bin/bash
# A one-node Slurm cluster on this machine, for testing `sbrm batch --emit-slurm` for real.
#   scripts/slurm-local.sh start    install slurm-wlm and munge if missing (Debian, as root), write
#                                   /etc/slurm/slurm.conf, start munged, slurmctld and slurmd, wait
#                                   until the node is idle (idempotent: a running cluster is kept)
#   scripts/slurm-local.sh stop     stop slurmctld and slurmd (by their pid files; munged keeps running)
#   scripts/slurm-local.sh status   sinfo
# The node is `localhost` with the machine's CPUs and SBRM_SLURM_MEMORY MiB (default 20000); the
# partition is `sbrm` (default). No cgroups (proctrack/linuxproc, task/none), no accounting.
set -euo pipefail

conf=/etc/slurm/slurm.conf
run=/run/sbrm-slurm
mkdir -p "$run"

need_root() {
  if [ "$(id -u)" -ne 0 ]; then
    echo "slurm-local.sh: run as root (it installs packages and starts daemons)" >&2
    exit 1
  fi
}

alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

install() {
  if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null &&
     command -v sbatch >/dev/null; then
    return
  fi
  echo "slurm-local.sh: installing slurm-wlm munge"
  export DEBIAN_FRONTEND=noninteractive
  # Daemons are started below by this script, not by the packages' init scripts.
  printf '#!/bin/sh\nexit 101\n' > /usr/sbin/policy-rc.d.sbrm
  chmod +x /usr/sbin/policy-rc.d.sbrm
  had_policy=0
  [ -e /usr/sbin/policy-rc.d ] && had_policy=1
  [ $had_policy = 0 ] && cp /usr/sbin/policy-rc.d.sbrm /usr/sbin/policy-rc.d
  apt-get install -y -q slurm-wlm munge >/dev/null || { apt-get update -q >/dev/null && apt-get install -y -q slurm-wlm munge >/dev/null; }
  [ $had_policy = 0 ] && rm -f /usr/sbin/policy-rc.d
  rm -f /usr/sbin/policy-rc.d.sbrm
}

write_conf() {
  local cpus mem
  cpus=$(nproc)
  mem=${SBRM_SLURM_MEMORY:-20000}
  mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
  cat > "$conf.new" <<EOF
# Written by sbrm's scripts/slurm-local.sh: a one-node cluster on this machine.
ClusterName=sbrm
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SlurmdParameters=config_overrides
ReturnToService=2
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=$run/slurmctld.pid
SlurmdPidFile=$run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=10
Waittime=0
MaxArraySize=10001
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=sbrm Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  if [ -f "$conf" ] && cmp -s "$conf" "$conf.new"; then
    rm "$conf.new"
  else
    mv "$conf.new" "$conf"
  fi
}

start_munge() {
  if [ -S /run/munge/munge.socket.2 ] && munge -n >/dev/null 2>&1; then return; fi
  if [ ! -s /etc/munge/munge.key ]; then
    mkdir -p /etc/munge
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  fi
  chown munge:munge /etc/munge/munge.key
  chmod 400 /etc/munge/munge.key
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  runuser -u munge -- /usr/sbin/munged
  for _ in $(seq 50); do munge -n >/dev/null 2>&1 && return; sleep 0.1; done
  echo "slurm-local.sh: munged did not start" >&2
  exit 1
}

start() {
  need_root
  install
  write_conf
  start_munge
  if ! alive "$run/slurmctld.pid"; then
    slurmctld
  fi
  if ! alive "$run/slurmd.pid"; then
    slurmd -N localhost
  fi
  for _ in $(seq 150); do
    state=$(sinfo -h -n localhost -o %t 2>/dev/null || true)
    case "$state" in
      idle*|mix*|alloc*) echo "slurm-local.sh: node localhost is $state"; return ;;
      down*|drain*) scontrol update nodename=localhost state=resume >/dev/null 2>&1 || true ;;
    esac
    sleep 0.2
  done
  echo "slurm-local.sh: the node did not become idle (state '$state'); see /var/log/slurm/" >&2
  exit 1
}

stop() {
  need_root
  for d in slurmd slurmctld; do
    if alive "$run/$d.pid"; then kill "$(cat "$run/$d.pid")"; fi
  done
}

case "${1:-start}" in
  start) start ;;
  stop) stop ;;
  status) sinfo ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
