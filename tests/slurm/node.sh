#!/bin/sh
# A one-node Slurm cluster in a temporary folder, for the campaign tests: munged, slurmctld and slurmd
# on loopback with a generated slurm.conf (free ports, no accounting, no cgroups); the sockets in a
# short folder of their own under /tmp, removed by stop.
#   node.sh start DIR   -> prints "SLURM_CONF=DIR/slurm.conf" when the node is up, or a reason and exit 1
#   node.sh stop DIR    -> stops the three daemons (by their pid files) and waits for them to end
# start DIR OWNER: a watchdog stops the daemons when process OWNER (the test) ends without stopping them
set -u
cmd=${1:-}; dir=${2:-}; owner=${3:-}
[ -n "$dir" ] || { echo "usage: node.sh start|stop DIR"; exit 2; }

alive() {  # a running process (a zombie left for a parent that does not reap counts as ended)
  kill -0 "$1" 2>/dev/null || return 1
  st=$(sed -n 's/^[0-9]* ([^)]*) \(.\).*/\1/p' "/proc/$1/stat" 2>/dev/null)
  [ "$st" != Z ]
}

stop() {
  for d in slurmd slurmctld munged; do
    f="$dir/$d.pid"
    [ -f "$f" ] || continue
    pid=$(cat "$f" 2>/dev/null)
    [ -n "$pid" ] && kill "$pid" 2>/dev/null
    n=0
    while [ -n "$pid" ] && alive "$pid" && [ $n -lt 50 ]; do sleep 0.1; n=$((n + 1)); done
    [ -n "$pid" ] && alive "$pid" && kill -9 "$pid" 2>/dev/null
    rm -f "$f"
  done
  # the socket folder (its name is in DIR/runtime)
  r=$(cat "$dir/runtime" 2>/dev/null)
  case "$r" in /tmp/ferro-slurm.*) rm -rf "$r";; esac
  rm -f "$dir/runtime"
}

free_port() {  # a TCP port nobody listens on, from $1 upwards
  p=$1
  while [ $p -lt 65000 ]; do
    if ! (ss -ltn 2>/dev/null || netstat -ltn 2>/dev/null) | grep -q ":$p "; then echo $p; return; fi
    p=$((p + 1))
  done
}

# a node that is up may still be unable to run a job (a launch that fails, a node drained at once):
# a trivial job must have run within 60 s, or the reason is printed and the start fails
probe() {
  job=$(sbatch --parsable -o /dev/null -e /dev/null --wrap "touch '$dir/probe.ok'" 2>&1) || {
    echo "the Slurm node is up but sbatch failed: $job"; return 1; }
  pn=0
  while [ $pn -lt 300 ]; do
    [ -f "$dir/probe.ok" ] && return 0
    sleep 0.2; pn=$((pn + 1))
  done
  why=$(squeue -h -j "$job" -o '%T %r' 2>/dev/null)
  echo "the Slurm node is up but did not run a trivial job within 60 s (job ${why:-gone}; node $(sinfo -h -N -o '%t %E' 2>/dev/null | head -1)): $(tail -3 "$dir/slurmd.log" 2>/dev/null | tr '\n' ' ')"
  scancel "$job" 2>/dev/null
  return 1
}

start() {
  for prog in munged mungekey slurmctld slurmd sbatch squeue sinfo scancel; do
    command -v $prog >/dev/null 2>&1 || [ -x /usr/sbin/$prog ] || { echo "$prog not installed (Debian: slurm-wlm, munge)"; exit 1; }
  done
  PATH=$PATH:/usr/sbin
  # the sockets (munged's, slurmd's and each job step's, in the spool) go in a short folder of their
  # own: a Unix socket path holds 108 bytes, less than a deep checkout's test folder may need
  run=$(mktemp -d /tmp/ferro-slurm.XXXXXX 2>/dev/null) || { echo "cannot create a folder in /tmp for the sockets"; exit 1; }
  echo "$run" > "$dir/runtime"
  mkdir -p "$dir/state" "$run/spool" "$run/munge"
  chmod 700 "$run/munge"
  mungekey -c -f -k "$run/munge/munge.key" >/dev/null 2>&1 || { echo "mungekey cannot create a key"; stop; exit 1; }
  chmod 600 "$run/munge/munge.key"
  munged --force --socket="$run/munge/munge.sock" --key-file="$run/munge/munge.key" \
         --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$run/munge/seed" \
         >"$dir/munged.out" 2>&1 || { echo "munged did not start: $(tail -2 "$dir/munged.log" "$dir/munged.out" 2>/dev/null | tr '\n' ' ')"; stop; exit 1; }
  base=$(( 20000 + $$ % 20000 ))
  cport=$(free_port $base); dport=$(free_port $((cport + 1)))
  user=$(id -un)
  cpus=$(nproc)
  cat > "$dir/slurm.conf" <<CONF
ClusterName=ferrotest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$cport
SlurmdPort=$dport
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$run/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$run/spool/%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SchedulerParameters=sched_min_interval=0,batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=2
MaxArraySize=100000
NodeName=ferro1 NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=ferro1 Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -i >"$dir/slurmctld.out" 2>&1 || { sleep 1; echo "slurmctld did not start: $(tail -q -n 3 "$dir/slurmctld.log" "$dir/slurmctld.out" 2>/dev/null | tr '\n' ' ')"; stop; exit 1; }
  slurmd -N ferro1 >"$dir/slurmd.out" 2>&1 || { sleep 1; echo "slurmd did not start: $(tail -q -n 3 "$dir/slurmd.log" "$dir/slurmd.out" 2>/dev/null | tr '\n' ' ')"; stop; exit 1; }
  n=0
  while [ $n -lt 100 ]; do
    st=$(sinfo -h -N -o %t 2>/dev/null | head -1)
    case "$st" in idle*|mix*|alloc*)
      probe || { stop; exit 1; }
      if [ -n "$owner" ]; then
        (while kill -0 "$owner" 2>/dev/null && [ -f "$dir/slurmctld.pid" ]; do sleep 1; done; stop) </dev/null >/dev/null 2>&1 &
      fi
      echo "SLURM_CONF=$SLURM_CONF"; exit 0;;
    esac
    sleep 0.2; n=$((n + 1))
  done
  echo "the Slurm node did not come up (state '$st'): $(tail -3 "$dir/slurmd.log" 2>/dev/null | tr '\n' ' ')"
  stop
  exit 1
}

case "$cmd" in
  start) start ;;
  stop) stop ;;
  *) echo "usage: node.sh start|stop DIR"; exit 2 ;;
esac
