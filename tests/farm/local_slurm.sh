# shellcheck shell=bash
# A throw-away single-node Slurm on localhost, for tests/farm (sourced; needs root, no
# systemd): munged with its own key, socket, log and pid files, slurmctld and slurmd in the
# foreground in the background, every file under one folder, ports picked free at run time.
#   local_slurm_start DIR   starts the three daemons (exports SLURM_CONF), waits (at most
#                           LOCAL_SLURM_WAIT seconds, default 30) for the node to be idle;
#                           1 with the daemons' logs on stderr if it is not
#   local_slurm_stop        cancels every job, waits for them (at most 20 s), stops the daemons
#                           by their PIDs (TERM, KILL after 10 s) and waits for them; safe to
#                           call more than once, and when start failed half-way
# The node: localhost, CPUs=$(nproc), RealMemory 90% of MemTotal; one partition "farm";
# the schedulers run every second (sched_interval=1, bf_interval=1). No accounting storage:
# sacct has nothing to show here.
LOCAL_SLURM_PIDS=()   # munged slurmctld slurmd, in the order they were started
LOCAL_SLURM_DIR=""

_local_slurm_log_tails() {
  local f
  for f in "$LOCAL_SLURM_DIR"/munge/munged.log "$LOCAL_SLURM_DIR"/slurm/*.log "$LOCAL_SLURM_DIR"/slurm/*.out; do
    [ -f "$f" ] || continue
    echo "--- the end of $f:" >&2
    tail -n 15 "$f" >&2
  done
}

# Free TCP ports on 127.0.0.1 (bound to port 0, then released).
_local_slurm_ports() {
  python3 -c 'import socket
s = [socket.socket() for _ in range('"$1"')]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])'
}

local_slurm_start() {
  LOCAL_SLURM_DIR=$1
  local d=$1 ports mem state
  # munged wants every folder above its socket searchable by all, and its key private.
  mkdir -p "$d" && chmod 755 "$d" "$(dirname "$d")" || return 1
  mkdir -p "$d/munge" "$d/slurm/state" "$d/slurm/spool" || return 1
  chmod 755 "$d/munge"
  head -c 1024 /dev/urandom >"$d/munge/munge.key" && chmod 400 "$d/munge/munge.key" || return 1
  munged -F --key-file="$d/munge/munge.key" --socket="$d/munge/munge.socket" \
    --pid-file="$d/munge/munged.pid" --log-file="$d/munge/munged.log" \
    --seed-file="$d/munge/munged.seed" >"$d/munge/munged.out" 2>&1 &
  LOCAL_SLURM_PIDS+=($!)
  for _ in $(seq 1 50); do [ -S "$d/munge/munge.socket" ] && break; sleep 0.1; done
  [ -S "$d/munge/munge.socket" ] || { echo "local_slurm: munged did not start" >&2; _local_slurm_log_tails; return 1; }

  read -r -a ports < <(_local_slurm_ports 2) || return 1
  mem=$(awk '/^MemTotal:/ { print int($2 / 1024 * 0.9) }' /proc/meminfo)
  : >"$d/slurm/plugstack.conf"
  cat >"$d/slurm/slurm.conf" <<EOF
ClusterName=guidesimtest
SlurmctldHost=localhost
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/munge/munge.socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerParameters=sched_interval=1,bf_interval=1
StateSaveLocation=$d/slurm/state
SlurmdSpoolDir=$d/slurm/spool
SlurmctldPidFile=$d/slurm/slurmctld.pid
SlurmdPidFile=$d/slurm/slurmd.pid
SlurmctldLogFile=$d/slurm/slurmctld.log
SlurmdLogFile=$d/slurm/slurmd.log
PlugStackConfig=$d/slurm/plugstack.conf
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=farm Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$d/slurm/slurm.conf
  slurmctld -D >"$d/slurm/slurmctld.out" 2>&1 &
  LOCAL_SLURM_PIDS+=($!)
  slurmd -D -N localhost >"$d/slurm/slurmd.out" 2>&1 &
  LOCAL_SLURM_PIDS+=($!)
  for _ in $(seq 1 $((${LOCAL_SLURM_WAIT:-30} * 4))); do
    state=$(sinfo -h -n localhost -o %T 2>/dev/null)
    [ "$state" = idle ] && return 0
    sleep 0.25
  done
  echo "local_slurm: the node is not idle after ${LOCAL_SLURM_WAIT:-30} s (state: '${state:-none}')" >&2
  _local_slurm_log_tails
  return 1
}

local_slurm_stop() {
  local pid k
  if [ ${#LOCAL_SLURM_PIDS[@]} -ge 2 ] && kill -0 "${LOCAL_SLURM_PIDS[1]}" 2>/dev/null; then
    # The jobs first: their processes are not the daemons' children.
    mapfile -t ids < <(squeue -h -o %A 2>/dev/null)
    [ ${#ids[@]} -eq 0 ] || scancel "${ids[@]}" 2>/dev/null
    for _ in $(seq 1 80); do
      [ -z "$(squeue -h -t running,completing -o %A 2>/dev/null)" ] && break
      sleep 0.25
    done
  fi
  # slurmd, slurmctld, then munged.
  for ((k = ${#LOCAL_SLURM_PIDS[@]} - 1; k >= 0; k--)); do
    pid=${LOCAL_SLURM_PIDS[$k]}
    kill -TERM "$pid" 2>/dev/null
    for _ in $(seq 1 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.25; done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  LOCAL_SLURM_PIDS=()
}
