#!/bin/bash
# A single-node Slurm for the sweep test, everything under DIR: munged (as the munge user, its
# own key and socket), slurmctld and slurmd (as root, config by -f and SLURM_CONF, no
# accounting, proctrack/linuxproc, task/none), one node named after `hostname -s`.
#   slurm_cluster.sh start DIR    # writes DIR/slurm.conf; returns once the node is idle
#   slurm_cluster.sh stop DIR     # stops the three daemons by the PIDs in their pid files
set -uo pipefail
action=$1
dir=$(realpath -m "$2")
conf=$dir/slurm.conf

stop() {
  for pid_file in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    [ -s "$pid_file" ] || continue
    pid=$(cat "$pid_file")
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
}

write_config() {
  local node base
  node=$(hostname -s)
  base=$((20000 + $$ % 20000))
  cat > "$conf" <<CONF
ClusterName=furrowtest
SlurmctldHost=$node
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
NodeName=$node CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
}

start_munge() {
  mkdir -p "$dir/munge"
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chown -R munge:munge "$dir/munge"
  chmod 0700 "$dir/munge"
  chmod 0400 "$dir/munge/munge.key"
  runuser -u munge -- munged --force --socket="$dir/munge/munge.socket" \
    --key-file="$dir/munge/munge.key" --pid-file="$dir/munge/munged.pid" \
    --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed"
}

start() {
  mkdir -p "$dir/state" "$dir/spool"
  write_config
  start_munge || { echo "munged did not start" >&2; return 1; }
  export SLURM_CONF=$conf
  slurmctld -f "$conf" -i || { echo "slurmctld did not start" >&2; return 1; }
  slurmd -f "$conf" || { echo "slurmd did not start" >&2; return 1; }
  for _ in $(seq 150); do
    state=$(sinfo -h -o %T 2>/dev/null | head -1)
    [ "$state" = "idle" ] && return 0
    sleep 0.2
  done
  echo "the node did not become idle (state '$state'); logs in $dir" >&2
  return 1
}

case $action in
  start) start || { stop; exit 1; } ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac
