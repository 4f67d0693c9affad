# A one-node Slurm cluster in a folder, for tests: munged, slurmctld and slurmd on localhost with
# their own key, sockets, ports, state and logs under $FARM_CLUSTER (no system file read or
# changed). Source this file, then: cluster_start DIR; ...; cluster_stop (stops what it started,
# by pid file; safe to call twice and from a trap).
#
# What makes slurmd run here (Debian 12, root, no systemd, no cgroup delegation):
# ProctrackType=proctrack/linuxproc and TaskPlugin=task/none (no cgroup plugin), and the job
# completion log jobcomp/filetxt (sacct --completion reads it: there is no slurmdbd).

cluster_log() { echo "farm-cluster: $*" >&2; }

# A free TCP port on localhost (the kernel picks it; it is released at once for the daemon).
cluster_free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# When slurmd's log blames cgroups: which settings avoid them.
cluster_cgroup_hint() {
  if grep -qi cgroup "$FARM_CLUSTER/log/slurmd.log" "$FARM_CLUSTER/log/slurmd.err" 2>/dev/null; then
    cluster_log "slurmd wants cgroups, which this machine does not give it: keep" \
      "ProctrackType=proctrack/linuxproc, TaskPlugin=task/none and no cgroup.conf (or give the" \
      "container a writable cgroup v2 tree with the cpu and memory controllers delegated)"
  fi
}

cluster_why_not() {
  local missing=""
  for b in munged slurmctld slurmd sbatch squeue scontrol sacct scancel python3; do
    command -v "$b" >/dev/null 2>&1 || missing="$missing $b"
  done
  if [ -n "$missing" ]; then
    echo "missing programs:$missing (Debian packages slurm-wlm, munge, python3)"
    return 0
  fi
  if [ "$(id -u)" != 0 ]; then
    echo "slurmd must run as root to start jobs as their user (SlurmdUser=root); run as root"
    return 0
  fi
  id munge >/dev/null 2>&1 || { echo "no 'munge' user (the munge package creates it)"; return 0; }
  return 1
}

# Writes $FARM_CLUSTER/slurm.conf and starts the three daemons; waits until the node is idle.
cluster_start() {
  FARM_CLUSTER=$1
  export FARM_CLUSTER
  local why
  if why=$(cluster_why_not); then
    cluster_log "cannot run a Slurm node on this machine: $why"
    return 1
  fi
  local d=$FARM_CLUSTER host cpus ctld_port d_port
  mkdir -p "$d/munge" "$d/state" "$d/spool" "$d/log"
  host=$(hostname -s)
  cpus=$(nproc)
  ctld_port=$(cluster_free_port)
  d_port=$(cluster_free_port)
  while [ "$d_port" = "$ctld_port" ]; do d_port=$(cluster_free_port); done

  # munge: its own 1 KiB key and socket, as the munge user.
  dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 status=none
  chown -R munge:munge "$d/munge"
  chmod 755 "$d/munge"
  chmod 400 "$d/munge/munge.key"
  runuser -u munge -- munged --key-file="$d/munge/munge.key" \
    --socket="$d/munge/munge.socket" --pid-file="$d/munge/munged.pid" \
    --log-file="$d/munge/munged.log" --seed-file="$d/munge/munged.seed" 2>>"$d/log/munged.err" || {
    cluster_log "munged did not start: $(cat "$d/log/munged.err" "$d/munge/munged.log" 2>/dev/null)"
    return 1
  }

  cat >"$d/slurm.conf" <<EOF
ClusterName=rigmapfarm
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$d/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=30
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$d/log/jobcomp.txt
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool/slurmd-%n
SlurmctldPidFile=$d/state/slurmctld.pid
SlurmdPidFile=$d/spool/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
KillWait=5
MinJobAge=3600
InactiveLimit=0
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=farm Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
  export SLURM_CONF=$d/slurm.conf
  slurmctld -f "$SLURM_CONF" 2>>"$d/log/slurmctld.err" || {
    cluster_log "slurmctld did not start: $(tail -5 "$d/log/slurmctld.log" "$d/log/slurmctld.err" 2>/dev/null)"
    return 1
  }
  slurmd -f "$SLURM_CONF" 2>>"$d/log/slurmd.err" || {
    cluster_log "slurmd did not start: $(tail -5 "$d/log/slurmd.log" "$d/log/slurmd.err" 2>/dev/null)"
    cluster_cgroup_hint
    return 1
  }
  local state="" i
  for i in $(seq 1 60); do
    state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
    case "$state" in idle*) break ;; esac
    sleep 0.5
  done
  case "$state" in
    idle*) cluster_log "node $host idle ($cpus CPUs; slurmctld port $ctld_port, slurmd port $d_port)" ;;
    *)
      cluster_log "node $host is '${state:-unknown}' after 30 s, not idle; slurmd's log says:"
      tail -20 "$d/log/slurmd.log" >&2 2>/dev/null || true
      cluster_cgroup_hint
      return 1
      ;;
  esac
}

# Stops what cluster_start started, by pid file (slurmd, then slurmctld, then munged).
cluster_stop() {
  [ -n "${FARM_CLUSTER:-}" ] || return 0
  local d=$FARM_CLUSTER f pid n
  for f in "$d/spool/slurmd.pid" "$d/state/slurmctld.pid" "$d/munge/munged.pid"; do
    [ -s "$f" ] || continue
    pid=$(cat "$f")
    kill "$pid" 2>/dev/null || continue
    for n in $(seq 1 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null
    rm -f "$f"
  done
  return 0
}
