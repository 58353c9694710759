#!/usr/bin/env bash
# A single-node Slurm cluster for the length of one command.
#
#   ci/slurm/run.sh [COMMAND [ARG...]]        as root; default COMMAND: bash
#
# Installs Debian's slurm-wlm and munge when they are missing, starts munged,
# slurmctld and slurmd (one node with `nproc` CPUs, configured from
# slurm.conf.in beside this script) with their state, spool, logs and munge
# socket in a temporary directory, waits until the node is idle, runs COMMAND
# with SLURM_CONF pointing at the cluster, then cancels what is left in the
# queue and stops every daemon it started, by pid, also when COMMAND or the
# start fails or the script is interrupted. Exits with COMMAND's status;
# status 1 (never a skip) when the cluster cannot be started.
#
# SLURM_CI_PORT=N uses ports N (slurmctld) and N+1 (slurmd); by default the
# first two free ports from 16817 up.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
log() { echo "slurm: $*" >&2; }
die() {
  echo "slurm: error: $*" >&2
  exit 1
}

[ "$(id -u)" = 0 ] || die "run as root: slurmd runs jobs as their user and needs root for it"

missing=0
for c in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
  command -v "$c" > /dev/null || missing=1
done
if [ "$missing" = 1 ]; then
  command -v apt-get > /dev/null || die "Slurm is not installed and there is no apt-get to install it"
  log "installing slurm-wlm and munge (apt-get)"
  t_install=$(date +%s)
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq || die "apt-get update failed"
  apt-get install -y -qq --no-install-recommends slurm-wlm munge > /dev/null ||
    die "apt-get install slurm-wlm munge failed"
  log "installed $(dpkg-query -W -f '${Version}' slurmctld) in $(($(date +%s) - t_install)) s"
fi

dir=$(mktemp -d /tmp/hmcvt-slurm.XXXXXX)
chmod 755 "$dir"
mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
chmod 755 "$dir/munge"
pids=()
names=()
started=0
status=1

# Stops what this script started, newest first: the jobs still queued or
# running (so no slurmstepd outlives slurmd), then the daemons by pid.
# shellcheck disable=SC2317 # called by the EXIT trap
cleanup() {
  status=$?
  set +e
  trap - EXIT INT TERM
  trap '' PIPE # a closed stderr must not stop the cleanup half-way
  if [ "$started" = 1 ]; then
    local left
    left=$(squeue -h -o %A 2> /dev/null)
    if [ -n "$left" ]; then
      log "cancelling what is left in the queue: ${left//$'\n'/ }"
      # shellcheck disable=SC2086
      scancel $left
      for _ in $(seq 1 150); do
        [ -z "$(squeue -h -o %A 2> /dev/null)" ] && break
        sleep 0.2
      done
    fi
  fi
  local i pid
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    pid=${pids[$i]}
    kill -TERM "$pid" 2> /dev/null || continue
    for _ in $(seq 1 100); do
      kill -0 "$pid" 2> /dev/null || break
      sleep 0.1
    done
    if kill -0 "$pid" 2> /dev/null; then
      log "${names[$i]} (pid $pid) did not stop on SIGTERM: SIGKILL"
      kill -KILL "$pid" 2> /dev/null
    fi
    wait "$pid" 2> /dev/null
  done
  if [ "$status" != 0 ]; then
    for f in "$dir"/log/*; do
      [ -s "$f" ] || continue
      echo "--- last lines of $(basename "$f")" >&2
      tail -n 15 "$f" >&2
    done
  fi
  rm -rf "$dir"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# start NAME COMMAND...: a daemon in the foreground of a background job.
start() {
  local name=$1
  shift
  "$@" > "$dir/log/$name.out" 2>&1 &
  pids+=($!)
  names+=("$name")
}

alive() {
  local i=$((${#pids[@]} - 1))
  kill -0 "${pids[$i]}" 2> /dev/null || die "${names[$i]} exited at start (log below)"
}

# munged with its own key and socket, not the system's.
key="$dir/munge/munge.key"
mungekey -c -k "$key" 2> /dev/null || dd if=/dev/urandom of="$key" bs=1024 count=1 status=none
chmod 400 "$key"
socket="$dir/munge/munge.socket"
start munged munged -F --force --socket="$socket" --key-file="$key" \
  --log-file="$dir/log/munged.log" --pid-file="$dir/munge/munged.pid" \
  --seed-file="$dir/munge/munged.seed"
for _ in $(seq 1 100); do
  munge -n -S "$socket" 2> /dev/null | unmunge -S "$socket" > /dev/null 2>&1 && break
  alive
  sleep 0.1
done
munge -n -S "$socket" | unmunge -S "$socket" > /dev/null || die "munged does not answer on $socket"

port_free() { ! (exec 3<> "/dev/tcp/127.0.0.1/$1") 2> /dev/null; }
if [ -n "${SLURM_CI_PORT:-}" ]; then
  port=$SLURM_CI_PORT
else
  port=16817
  while ! { port_free "$port" && port_free $((port + 1)); }; do
    port=$((port + 2))
    [ "$port" -lt 17817 ] || die "no two free ports from 16817 to 17817"
  done
fi

node=$(hostname -s)
cpus=$(nproc)
sed -e "s|@DIR@|$dir|g" -e "s|@NODE@|$node|g" -e "s|@CPUS@|$cpus|g" \
  -e "s|@CTLD_PORT@|$port|g" -e "s|@SLURMD_PORT@|$((port + 1))|g" \
  "$here/slurm.conf.in" > "$dir/slurm.conf"
export SLURM_CONF="$dir/slurm.conf"

t0=$(date +%s)
start slurmctld slurmctld -D -i -f "$SLURM_CONF"
started=1
start slurmd slurmd -D -f "$SLURM_CONF" -N "$node"
state=
for _ in $(seq 1 300); do
  state=$(sinfo -h -n "$node" -o %T 2> /dev/null || true)
  [ "$state" = idle ] && break
  for i in "${!pids[@]}"; do
    kill -0 "${pids[$i]}" 2> /dev/null || die "${names[$i]} exited at start (logs below)"
  done
  sleep 0.2
done
[ "$state" = idle ] || die "node $node is not idle after 60 s (state: ${state:-none})"
log "node $node idle with $cpus CPUs after $(($(date +%s) - t0)) s (SLURM_CONF=$SLURM_CONF, ports $port-$((port + 1)))"

if [ $# = 0 ]; then
  set -- bash
fi
set +e
"$@"
status=$?
set -e
exit "$status"
