#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for the tests and measurements of `sherd batch
# --slurm`: Debian's slurm-wlm and munge (scripts/bootstrap.sh), every file under DIR.
#   scripts/slurm/one-node.sh start DIR [CPUS]   writes DIR/slurm.conf, starts munged,
#                                                slurmctld and slurmd as root, waits for the
#                                                node to be idle; then: export SLURM_CONF=DIR/slurm.conf
#   scripts/slurm/one-node.sh stop DIR           stops the three daemons it started
# Exit 77 (ctest's skip) with one line saying why when the cluster cannot start here
# (not root, a package missing, a daemon that will not come up); its logs stay in DIR.
set -uo pipefail
cmd=${1:-} dir=${2:-}
[ -n "$cmd" ] && [ -n "$dir" ] || { echo "usage: one-node.sh start|stop DIR [CPUS]" >&2; exit 2; }
skip() { echo "one-node slurm: cannot start here: $*" >&2; "$0" stop "$dir" >/dev/null 2>&1; exit 77; }

stop_pidfile() {
  local f=$1
  [ -f "$f" ] || return 0
  local pid; pid=$(cat "$f" 2>/dev/null)
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
  fi
  rm -f "$f"
}

if [ "$cmd" = stop ]; then
  stop_pidfile "$dir/slurmd.pid"
  stop_pidfile "$dir/slurmctld.pid"
  stop_pidfile "$dir/munge/munged.pid"
  exit 0
fi
[ "$cmd" = start ] || { echo "one-node.sh: unknown command $cmd (start or stop)" >&2; exit 2; }

[ "$(id -u)" -eq 0 ] || skip "the daemons must run as root (this is uid $(id -u))"
for p in munged mungekey slurmctld slurmd sbatch squeue scancel sinfo; do
  command -v "$p" >/dev/null 2>&1 || [ -x "/usr/sbin/$p" ] || skip "$p is not installed (Debian: slurm-wlm, munge; scripts/bootstrap.sh)"
done
PATH=$PATH:/usr/sbin
cpus=${3:-$(nproc)}
dir=$(mkdir -p "$dir" && cd "$dir" && pwd)
mkdir -p "$dir/munge" "$dir/state" "$dir/spool"
chmod 700 "$dir/munge"
host=$(hostname -s)
# Ports of our own, from the PID, so that two clusters (two test runs) never meet.
base=$(( 20000 + ($$ % 2000) * 2 ))
while (exec 3<>"/dev/tcp/127.0.0.1/$base") 2>/dev/null || (exec 3<>"/dev/tcp/127.0.0.1/$((base + 1))") 2>/dev/null; do
  base=$((base + 2))
done

[ -f "$dir/munge/munge.key" ] || mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null 2>&1 ||
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1 count=1024 2>/dev/null
chmod 600 "$dir/munge/munge.key"
munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
  --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
  --seed-file="$dir/munge/munged.seed" >"$dir/munge/start.log" 2>&1 ||
  skip "munged did not start: $(tail -1 "$dir/munge/start.log")"

cat > "$dir/slurm.conf" <<CONF
# A one-node cluster for sherd's tests (scripts/slurm/one-node.sh); every file under $dir.
ClusterName=sherd
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$((base + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MinJobAge=3600
KillWait=10
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=sherd Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
export SLURM_CONF=$dir/slurm.conf
slurmctld -i -f "$SLURM_CONF" >"$dir/slurmctld.start.log" 2>&1 ||
  skip "slurmctld did not start: $(tail -1 "$dir/slurmctld.log" 2>/dev/null)"
slurmd -f "$SLURM_CONF" -N "$host" >"$dir/slurmd.start.log" 2>&1 ||
  skip "slurmd did not start: $(tail -1 "$dir/slurmd.log" 2>/dev/null)"
for _ in $(seq 120); do
  state=$(sinfo -h -N -o %t 2>/dev/null | head -1)
  case "$state" in idle*) break ;; esac
  sleep 0.5
done
case "$state" in
  idle*) ;;
  *) skip "the node did not become idle (state '${state:-no answer}'): $(grep -iE 'error|fatal' "$dir/slurmd.log" "$dir/slurmctld.log" 2>/dev/null | tail -1)" ;;
esac
echo "one-node slurm: up, $cpus CPUs on $host, ports $base-$((base + 1)): export SLURM_CONF=$SLURM_CONF"
