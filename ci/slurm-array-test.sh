#!/usr/bin/env bash
# A Monte Carlo campaign as a real Slurm job array, checked against the single-machine run.
#
# Installs Debian's slurmctld slurmd slurm-client munge (when missing), starts munged, slurmctld
# and slurmd as a one-node cluster on loopback, builds sarasim (release), runs the campaign once
# on this machine, submits it again as `sbatch --array=0-2` with one `--shard K/3` per task
# (K = SLURM_ARRAY_TASK_ID + 1), merges the three shard directories with `sarasim merge` and
# checks that the merged runs.csv and stats.json are byte-identical to the single run. Each
# task also runs its shard with `--shard slurm` (K and M read from the job array's variables)
# and checks that it gives the same files. Every daemon the script started is stopped by its
# PID on exit (the job array is cancelled first: its processes are not our children).
#
# Recipe and pitfalls: docs/cluster.md (after the tested recipe of the project's Slurm notes).
# Needs root, Debian 12 (Slurm 22.05), no systemd; uses ports 6817/6818 on loopback.
# Every step has a time limit, so it cannot hang. Exit status 0 only if everything matched.
#
# Environment: SLURM_CI_RUNS (default 30), SLURM_CI_TASKS (default 3),
# SLURM_CI_WAIT_S (default 300, for the whole array), SLURM_CI_BUILD_S (default 3600),
# SLURM_CI_SKIP_UNAVAILABLE=1 to exit 0 with a message where it cannot run at all
# (not root, no apt-get); by default that is a failure.
set -euo pipefail

cd "$(dirname "$0")/.."
ROOT=$(pwd)

t_start=$(date +%s.%N)
since() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b-a}'; }
say() { echo "slurm-ci: $*"; }

unavailable() {
  if [ "${SLURM_CI_SKIP_UNAVAILABLE:-0}" = 1 ]; then
    say "SKIPPED: $*"
    exit 0
  fi
  say "cannot run: $* (set SLURM_CI_SKIP_UNAVAILABLE=1 to skip)"
  exit 1
}

[ "$(id -u)" -eq 0 ] || unavailable "needs root (installs packages, runs slurmd)"

RUNS=${SLURM_CI_RUNS:-30}
TASKS=${SLURM_CI_TASKS:-3}
WAIT_S=${SLURM_CI_WAIT_S:-300}
BUILD_S=${SLURM_CI_BUILD_S:-3600}
SCENARIO="$ROOT/scenarios/sara-mc.toml"
# Full SARA missions, separation to splashdown, with every dispersion of sara-mc.toml
# (about 10 ms each in a release build).
CAMPAIGN=(--runs "$RUNS" --seed 20261214)

# ---- 1. packages ------------------------------------------------------------------------------
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null \
  || ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  command -v apt-get >/dev/null || unavailable "no apt-get to install Slurm"
  install_slurm() {
    DEBIAN_FRONTEND=noninteractive timeout 600 apt-get install -y -q --no-install-recommends \
      slurmctld slurmd slurm-client munge >/tmp/slurm-ci-apt.log 2>&1
  }
  if ! install_slurm; then
    say "apt-get install failed; running apt-get update and retrying"
    timeout 600 apt-get update -q >>/tmp/slurm-ci-apt.log 2>&1 || true
    install_slurm || { tail -30 /tmp/slurm-ci-apt.log; exit 1; }
  fi
fi
say "packages ready after $(since "$t_start") s ($(slurmd -V))"

# Ports: two clusters on one machine would collide.
if command -v ss >/dev/null && ss -ltn 2>/dev/null | grep -Eq ':(6817|6818)\b'; then
  say "ports 6817/6818 are in use (another Slurm running?)"
  exit 1
fi

# ---- 2. build -----------------------------------------------------------------------------------
t_build=$(date +%s.%N)
timeout "$BUILD_S" cargo build --release -q -p sarasim-cli
BIN="$ROOT/target/release/sarasim"
[ -x "$BIN" ] || { say "no binary at $BIN"; exit 1; }
say "sarasim built (release) in $(since "$t_build") s"

# ---- 3. private config/state dir; SLURM_CONF makes every slurm tool use it --------------------
SL=$(mktemp -d /tmp/slurmci.XXXXXX)
mkdir -p "$SL"/{state,spool,log,out}
export SLURM_CONF="$SL/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=ci
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1,bf_interval=1
ReturnToService=2
MailProg=/bin/true
StateSaveLocation=$SL/state
SlurmdSpoolDir=$SL/spool
SlurmctldPidFile=$SL/slurmctld.pid
SlurmdPidFile=$SL/slurmd.pid
SlurmctldLogFile=$SL/log/slurmctld.log
SlurmdLogFile=$SL/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
SlurmctldPort=6817
SlurmdPort=6818
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF

# Slurm client commands answer within MessageTimeout (10 s); bound them anyway.
sq() { timeout 20 squeue "$@"; }

PIDS=()
jid=
cleanup() {
  local rc=$?
  trap - EXIT
  # Cancel our array first: slurmstepd and the task processes are not children of this
  # script and would outlive slurmd otherwise.
  if [ -n "${jid:-}" ] && [ -n "$(sq -h -j "$jid" 2>/dev/null)" ]; then
    timeout 20 scancel "$jid" 2>/dev/null || true
    for _ in $(seq 50); do [ -z "$(sq -h -j "$jid" 2>/dev/null)" ] && break; sleep 0.2; done
  fi
  # Stop in reverse start order, by PID only; SIGKILL whatever ignores SIGTERM for 5 s.
  for ((i=${#PIDS[@]}-1; i>=0; i--)); do kill "${PIDS[i]}" 2>/dev/null || true; done
  for p in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$p" 2>/dev/null && kill -9 "$p" 2>/dev/null || true
  done
  if [ "$rc" -ne 0 ]; then
    say "FAILED (rc=$rc); log tails:"
    tail -n 20 "$SL"/log/*.log "$SL"/log/*.out "$SL"/out/log_* 2>/dev/null || true
  else
    rm -rf "$SL"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

t_daemons=$(date +%s.%N)
# ---- 4. munged (reuse one that already answers) -------------------------------------------------
if ! timeout 5 munge -n 2>/dev/null | timeout 5 unmunge >/dev/null 2>&1; then
  [ -s /etc/munge/munge.key ] || {
    mungekey -c -f -k /etc/munge/munge.key
    chown munge:munge /etc/munge/munge.key
    chmod 400 /etc/munge/munge.key
  }
  install -d -o munge -g munge -m 0755 /run/munge      # no systemd: nobody creates it
  # setpriv execs, so $! is munged itself (runuser/su would leave a wrapper PID)
  setpriv --reuid=munge --regid=munge --init-groups /usr/sbin/munged -F >"$SL/log/munged.out" 2>&1 &
  PIDS+=($!)
  for _ in $(seq 50); do timeout 5 munge -n 2>/dev/null | timeout 5 unmunge >/dev/null 2>&1 && break; sleep 0.1; done
  timeout 5 munge -n | timeout 5 unmunge >/dev/null
fi

# ---- 5. slurmctld + slurmd in the foreground, backgrounded --------------------------------------
/usr/sbin/slurmctld -D -i -f "$SLURM_CONF" >"$SL/log/slurmctld.out" 2>&1 &
PIDS+=($!)
# -N localhost: the machine's hostname need not be the NodeName
/usr/sbin/slurmd -D -N localhost -f "$SLURM_CONF" >"$SL/log/slurmd.out" 2>&1 &
PIDS+=($!)

state=
for _ in $(seq 300); do
  state=$(timeout 20 sinfo -h -N -n localhost -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || { say "node never became idle (state='$state')"; timeout 20 sinfo -R || true; exit 1; }
say "node idle $(since "$t_daemons") s after starting daemons"

# ---- 6. the single-machine run ----------------------------------------------------------------
OUT="$SL/out"
t_single=$(date +%s.%N)
timeout 600 "$BIN" montecarlo "$SCENARIO" "${CAMPAIGN[@]}" --out "$OUT/single" >"$OUT/single.txt" 2>&1 \
  || { cat "$OUT/single.txt"; exit 1; }
say "single-machine run: $RUNS runs in $(since "$t_single") s"

# ---- 7. the job array: one shard per task ------------------------------------------------------
# `\$` expands in the task, not here. One CPU and one thread per task.
TASK_CMD="export RAYON_NUM_THREADS=1; \
  K=\$((SLURM_ARRAY_TASK_ID + 1)); \
  timeout 600 '$BIN' montecarlo '$SCENARIO' ${CAMPAIGN[*]} --shard \$K/$TASKS --out shard_\$K \
  && timeout 600 '$BIN' montecarlo '$SCENARIO' ${CAMPAIGN[*]} --shard slurm --out slurm_\$K \
  && cmp shard_\$K/runs.csv slurm_\$K/runs.csv && cmp shard_\$K/stats.json slurm_\$K/stats.json"
t_job=$(date +%s.%N)
jid=$(timeout 20 sbatch --parsable --array=0-$((TASKS-1)) -c 1 -D "$OUT" -o "$OUT/log_%A_%a.txt" \
  --wrap "$TASK_CMD")
say "submitted array $jid ($TASKS tasks)"
for _ in $(seq $((WAIT_S*5))); do
  [ -z "$(sq -h -j "$jid" 2>/dev/null)" ] && break
  sleep 0.2
done
[ -z "$(sq -h -j "$jid")" ] || { say "array $jid still queued after $WAIT_S s"; sq; exit 1; }
# Finished job records stay in slurmctld for MinJobAge (300 s): read the exit codes there.
info=$(timeout 20 scontrol -o show job "$jid")
say "array $jid done $(since "$t_job") s after sbatch"
echo "$info" | sed -E 's/.*ArrayTaskId=([0-9]+).*JobState=([A-Z_]+).*ExitCode=([0-9:]+).*/  task \1 \2 exit \3/'
if [ "$(echo "$info" | grep -c 'JobState=COMPLETED.*ExitCode=0:0')" -ne "$TASKS" ]; then
  say "not all $TASKS tasks COMPLETED with ExitCode=0:0"
  exit 1
fi

# ---- 8. merge and compare ----------------------------------------------------------------------
shards=()
for k in $(seq 1 "$TASKS"); do shards+=("$OUT/shard_$k"); done
timeout 600 "$BIN" merge "${shards[@]}" --out "$OUT/merged" >"$OUT/merge.txt" 2>&1 \
  || { cat "$OUT/merge.txt"; exit 1; }
for f in runs.csv stats.json; do
  cmp "$OUT/single/$f" "$OUT/merged/$f" || { say "merged $f differs from the single run"; exit 1; }
done
rows=$(($(wc -l <"$OUT/merged/runs.csv") - 1))
[ "$rows" -eq "$RUNS" ] || { say "merged runs.csv has $rows rows, expected $RUNS"; exit 1; }
say "merged runs.csv and stats.json are byte-identical to the single run ($RUNS runs, $TASKS shards)"
say "OK; total $(since "$t_start") s"
