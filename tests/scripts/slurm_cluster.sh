#!/usr/bin/env bash
# A throw-away single-node Slurm cluster for tests (issue 22): munged, slurmctld and slurmd on 127.0.0.1
# with proctrack/linuxproc and task/none, every file (configuration, munge key and socket, state, spool,
# logs, pid files) in one temporary folder, stopped by pid. Source it, then:
#   slurm_cluster_start DIR     # exports SLURM_CONF; returns 77 (with a message) when it cannot run here
#   slurm_cluster_stop          # stops the daemons it started (by their pid files) and waits for them
# Needs root (slurmd runs jobs as their submitting user and munged must own its key) and Debian's
# slurm-wlm and munge packages.

slurm_cluster_skip() { echo "SKIP: $*" >&2; return 77; }

slurm_free_port() {
  /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'
}

slurm_cluster_start() {
  SLURM_CLUSTER_DIR="$1"
  [ "$(id -u)" -eq 0 ] || { slurm_cluster_skip "the Slurm test needs root (it starts munged, slurmctld and slurmd)"; return; }
  local p
  for p in munged slurmctld slurmd sbatch squeue scontrol sacct; do
    [ "$p" = sacct ] && continue
    command -v "$p" >/dev/null 2>&1 || [ -x "/usr/sbin/$p" ] || {
      slurm_cluster_skip "'$p' not found: install Debian's slurm-wlm and munge (scripts/setup.sh installs them)"; return; }
  done
  local d="$SLURM_CLUSTER_DIR" cpus
  cpus="$(nproc)"
  mkdir -p "$d/munge" "$d/state" "$d/spool" "$d/log"
  chmod 700 "$d/munge"
  head -c 1024 /dev/urandom > "$d/munge/munge.key"
  chmod 400 "$d/munge/munge.key"
  local ctld_port slurmd_port
  ctld_port="$(slurm_free_port)"
  slurmd_port="$(slurm_free_port)"
  while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port="$(slurm_free_port)"; done
  cat > "$d/slurm.conf" <<CONF
ClusterName=vfsdtest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$d/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=2
NodeName=vfsdnode NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=$cpus State=UNKNOWN
PartitionName=vfsdtest Nodes=vfsdnode Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$d/slurm.conf"
  munged --key-file="$d/munge/munge.key" --socket="$d/munge/munge.sock" --pid-file="$d/munged.pid" \
         --log-file="$d/log/munged.log" --seed-file="$d/munge/munge.seed" --force \
    || { cat "$d/log/munged.log" >&2 2>/dev/null; echo "FAIL: munged did not start" >&2; return 1; }
  /usr/sbin/slurmctld -f "$d/slurm.conf" -i \
    || { cat "$d/log/slurmctld.log" >&2; echo "FAIL: slurmctld did not start" >&2; return 1; }
  /usr/sbin/slurmd -f "$d/slurm.conf" -N vfsdnode \
    || { cat "$d/log/slurmd.log" >&2; echo "FAIL: slurmd did not start" >&2; return 1; }
  local i
  for i in $(seq 1 120); do   # up to 30 s for the node to register as idle
    if sinfo -h -N -o '%T' 2>/dev/null | grep -qx 'idle'; then return 0; fi
    sleep 0.25
  done
  echo "FAIL: the Slurm node did not become idle in 30 s:" >&2
  sinfo -N -l >&2 || true
  tail -n 20 "$d/log/slurmctld.log" "$d/log/slurmd.log" >&2 || true
  return 1
}

slurm_cluster_stop() {
  local d="${SLURM_CLUSTER_DIR:-}" f pid i
  [ -n "$d" ] || return 0
  for f in slurmd slurmctld munged; do
    [ -f "$d/$f.pid" ] || continue
    pid="$(cat "$d/$f.pid")"
    [ -n "$pid" ] || continue
    kill -TERM "$pid" 2>/dev/null || continue
    for i in $(seq 1 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.25; done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null
  done
  return 0
}
