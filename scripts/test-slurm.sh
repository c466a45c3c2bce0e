#!/usr/bin/env bash
# Tests scripts/slurm-sweep.sh on a single-node Slurm brought up here, in a temp dir:
#   1. installs Debian's slurmctld, slurmd, slurm-client and munge if missing (as root);
#   2. starts its own munged (own key and socket), slurmctld and slurmd in the foreground
#      (-D, in the background of this script; no systemd, no cgroups: proctrack/linuxproc,
#      task/none, no accounting), on ports 16817/16818 of 127.0.0.1, and waits for the node;
#   3. runs `scripts/slurm-sweep.sh smoke <tmp>/array 4` (a 4-task job array, then the
#      dependent report job) and waits for both to finish COMPLETED;
#   4. runs the same preset in one process (`mpopi sweep`, `mpopi report`) and checks that
#      the merged report is byte-identical to it (every file but timing.md) and that the 4
#      shard files hold the same set of (cell, seed, digest) trials, each once.
# If Slurm can't be installed or started here, it says why, runs the 4 array task bodies
# itself (SLURM_ARRAY_TASK_ID=0..3, SLURM_ARRAY_TASK_COUNT=4) and the report step, and makes
# the same checks. Every daemon it started is stopped on exit. Its last line names the path.
#   scripts/test-slurm.sh
# Environment: MPOPI_BIN (default target/release/mpopi, which scripts/test.sh builds);
# MPOPI_TEST_SLURM=fallback skips Slurm, =require fails instead of falling back;
# MPOPI_TEST_SLURM_PORT (default 16817; slurmd uses the next port); MPOPI_TEST_SLURM_KEEP=1
# keeps the temp dir (it is kept anyway when the test fails).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
t_start=$SECONDS
export PATH="$PATH:/usr/sbin:/sbin"

# Nothing from an enclosing Slurm job or a user's sweep options may leak into the test.
for v in $(compgen -v SLURM_ || true) $(compgen -v MPOPI_ | grep -vxE 'MPOPI_BIN|MPOPI_TEST_SLURM.*' || true); do
  unset "$v"
done

bin=${MPOPI_BIN:-target/release/mpopi}
case $bin in /*) ;; *) bin="$repo/$bin" ;; esac
[ -x "$bin" ] || { echo "test-slurm: no mpopi binary at $bin (build it or set MPOPI_BIN)" >&2; exit 1; }
export MPOPI_BIN=$bin
"$bin" sweep --list > /dev/null || { echo "test-slurm: $bin has no working 'sweep --list'" >&2; exit 1; }

preset=smoke
tasks=4
mode=${MPOPI_TEST_SLURM:-auto}
port=${MPOPI_TEST_SLURM_PORT:-16817}
work=$(mktemp -d /tmp/mpopi-test-slurm.XXXXXX)
chmod 755 "$work" # munged wants every directory above its socket searchable by all
path_taken=""
daemon_pids=() # newest first
munged_pid=""
ctld_pid=""
jobs_submitted=()
stopped=0

log() { echo "test-slurm: $*"; }

stop_all() { # stop the jobs and daemons this script started, by pid; quiet unless asked
  [ "$stopped" = 1 ] && return 0
  stopped=1
  local shutdown_sent=0
  if [ ${#daemon_pids[@]} -gt 0 ] && [ -n "${SLURM_CONF:-}" ]; then
    if [ ${#jobs_submitted[@]} -gt 0 ]; then
      timeout 10 scancel "${jobs_submitted[@]}" 2> /dev/null || true
      for _ in $(seq 20); do
        [ -z "$(squeue -h -j "$(IFS=,; echo "${jobs_submitted[*]}")" 2> /dev/null)" ] && break
        sleep 0.5
      done
    fi
    if [ -n "$ctld_pid" ] && kill -0 "$ctld_pid" 2> /dev/null &&
      timeout 10 scontrol shutdown > /dev/null 2>&1; then
      shutdown_sent=1 # slurmctld and slurmd exit by themselves
    fi
  fi
  local pid
  for pid in "${daemon_pids[@]}"; do # slurmd, slurmctld, munged (which does not stop by itself)
    if [ "$shutdown_sent" = 1 ] && [ "$pid" != "$munged_pid" ]; then
      for _ in $(seq 20); do kill -0 "$pid" 2> /dev/null || break; sleep 0.25; done
    fi
    kill "$pid" 2> /dev/null || true
  done
  for pid in "${daemon_pids[@]}"; do
    for _ in $(seq 20); do kill -0 "$pid" 2> /dev/null || break; sleep 0.25; done
    kill -9 "$pid" 2> /dev/null || true
    wait "$pid" 2> /dev/null || true
  done
}

on_exit() {
  local rc=$?
  stop_all
  if [ "$rc" -ne 0 ]; then
    echo "test-slurm: FAILED (exit $rc; path: ${path_taken:-not chosen yet}); files kept in $work" >&2
  elif [ "${MPOPI_TEST_SLURM_KEEP:-0}" = 1 ]; then
    echo "test-slurm: files kept in $work" >&2
  else
    rm -rf "$work"
  fi
  exit "$rc"
}
trap on_exit EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

why="" # why Slurm is unavailable, when it is

apt_install() { # PACKAGE...: install with apt-get (updating its lists if the first try fails)
  local t0=$SECONDS
  export DEBIAN_FRONTEND=noninteractive
  if ! apt-get install -y --no-install-recommends "$@" >> "$work/apt.log" 2>&1; then
    apt-get update >> "$work/apt.log" 2>&1 || true
    apt-get install -y --no-install-recommends "$@" >> "$work/apt.log" 2>&1 || return 1
  fi
  log "apt-get install $* took $((SECONDS - t0)) s"
}

if ! command -v jq > /dev/null; then # the trial comparison reads the JSON lines with jq
  { [ "$(id -u)" -eq 0 ] && command -v apt-get > /dev/null && apt_install jq; } ||
    { echo "test-slurm: needs jq (apt-get install jq)" >&2; exit 1; }
fi

install_slurm() {
  local missing=() c
  for c in munged munge slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
    command -v "$c" > /dev/null || missing+=("$c")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then why="not root, and ${missing[*]} not installed"; return 1; fi
  if ! command -v apt-get > /dev/null; then why="no apt-get to install ${missing[*]}"; return 1; fi
  log "installing slurmctld slurmd slurm-client munge (missing: ${missing[*]})"
  if ! apt_install slurmctld slurmd slurm-client munge; then
    why="apt-get install slurmctld slurmd slurm-client munge failed: $(tail -n 1 "$work/apt.log")"
    return 1
  fi
}

died() { # NAME PID LOG: true (and sets why) when the daemon has exited
  kill -0 "$2" 2> /dev/null && return 1
  local line # its first fatal line, else its last error that is not about MPI plugins
  line=$(grep -m1 -i fatal "$3" || grep -i error "$3" | grep -viE 'pmix|mpi' | tail -n 1 || true)
  why="$1 exited: ${line:-$(tail -n 1 "$3")}"
  return 0
}

start_slurm() {
  if [ "$(id -u)" -ne 0 ]; then why="not root (slurmd must run as root)"; return 1; fi
  local m=$work/munge s=$work/slurm
  mkdir -p "$m" "$s/state" "$s/spool" "$s/log"
  chmod 755 "$m"
  dd if=/dev/urandom of="$m/munge.key" bs=1024 count=1 status=none
  chmod 400 "$m/munge.key"
  munged -F --key-file="$m/munge.key" --socket="$m/munge.socket" --pid-file="$m/munged.pid" \
    --log-file="$m/munged.log" --seed-file="$m/munged.seed" > "$m/munged.out" 2>&1 &
  munged_pid=$!
  daemon_pids=("$munged_pid")
  local ok=0
  for _ in $(seq 40); do
    if munge -n -S "$m/munge.socket" 2> /dev/null | unmunge -S "$m/munge.socket" > /dev/null 2>&1; then ok=1; break; fi
    died munged "$munged_pid" "$m/munged.out" && return 1
    sleep 0.25
  done
  [ $ok = 1 ] || { why="munged gave no credential in 10 s"; return 1; }

  # The node as slurmd sees it (NodeName=<hostname -s> CPUs=… RealMemory=…), reached on 127.0.0.1
  # so no name resolution is needed.
  local node_line node
  node_line=$(slurmd -C 2> /dev/null | head -n 1)
  [[ $node_line == NodeName=* ]] || { why="slurmd -C printed no node line"; return 1; }
  node=${node_line#NodeName=}
  node=${node%% *}
  cat > "$s/slurm.conf" << EOF
# single-node test cluster made by scripts/test-slurm.sh
ClusterName=mpopi-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$m/munge.socket
StateSaveLocation=$s/state
SlurmdSpoolDir=$s/spool
SlurmctldPidFile=$s/slurmctld.pid
SlurmdPidFile=$s/slurmd.pid
SlurmctldLogFile=$s/log/slurmctld.log
SlurmdLogFile=$s/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
$node_line NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$s/slurm.conf
  slurmctld -D -c -f "$SLURM_CONF" > "$s/log/slurmctld.out" 2>&1 &
  ctld_pid=$!
  daemon_pids=("$ctld_pid" "${daemon_pids[@]}")
  slurmd -D -N "$node" -f "$SLURM_CONF" > "$s/log/slurmd.out" 2>&1 &
  daemon_pids=("$!" "${daemon_pids[@]}")
  local state=""
  for _ in $(seq 120); do
    died slurmctld "$ctld_pid" "$s/log/slurmctld.out" && return 1
    died slurmd "${daemon_pids[0]}" "$s/log/slurmd.out" && return 1
    state=$(timeout 5 sinfo -h -n "$node" -o %t 2> /dev/null || true)
    [ "$state" = idle ] && break
    sleep 0.25
  done
  [ "$state" = idle ] || { why="node $node not idle after 30 s (sinfo: '${state:-no answer}')"; return 1; }
  log "slurm up: slurmctld pid ${daemon_pids[1]}, slurmd pid ${daemon_pids[0]}, munged pid ${daemon_pids[2]}; node $node idle ($SLURM_CONF)"
}

job_states() { # JOBID: one "id state" line per job (array tasks each), from scontrol
  scontrol -o show job "$1" | sed -E 's/^JobId=([0-9]+) .*ArrayJobId=([0-9]+) ArrayTaskId=([0-9]+) .*JobState=([A-Z_]+) .*/\2_\3 \4/; s/^JobId=([0-9]+) .*JobState=([A-Z_]+) .*/\1 \2/'
}

run_under_slurm() {
  local t0=$SECONDS
  MPOPI_CPUS=1 MPOPI_TIME=0:10:00 MPOPI_REPORT_TIME=0:05:00 \
    bash scripts/slurm-sweep.sh "$preset" "$work/array" "$tasks"
  local array_id report_id
  array_id=$(sed -n 's/^array=//p' "$work/array/slurm-jobs")
  report_id=$(sed -n 's/^report=//p' "$work/array/slurm-jobs")
  jobs_submitted=("$array_id" "$report_id")
  local deadline=$((SECONDS + 180)) q
  while :; do
    q=$(squeue -h -j "$array_id,$report_id" -o '%i %T' 2> /dev/null) || q="(squeue failed)"
    [ -z "$q" ] && break
    if [ "$SECONDS" -ge "$deadline" ]; then
      log "jobs not done after 180 s: $(echo "$q" | tr '\n' ' ')"
      return 1
    fi
    sleep 1
  done
  local states
  states=$(job_states "$array_id"; job_states "$report_id")
  while read -r line; do log "  job $line"; done <<< "$states"
  if echo "$states" | grep -qv ' COMPLETED$'; then
    log "not every job COMPLETED; logs in $work/array/slurm-logs"
    tail -n 5 "$work/array/slurm-logs/"*.out >&2 || true
    return 1
  fi
  [ "$(echo "$states" | grep -c "^${array_id}_")" -eq "$tasks" ] || { log "expected $tasks array tasks"; return 1; }
  grep -h 'slurm-sweep: task .* done' "$work/array/slurm-logs/"*.out | sed 's/^/test-slurm:   /'
  log "array job $array_id ($tasks tasks) and report job $report_id ran under Slurm in $((SECONDS - t0)) s"
  slurm_jobs="array job $array_id, report job $report_id"
}

run_directly() {
  local t0=$SECONDS i
  for ((i = 0; i < tasks; i++)); do
    SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_COUNT=$tasks MPOPI_THREADS=1 \
      bash scripts/slurm-sweep.sh --task "$preset" "$work/array"
  done
  bash scripts/slurm-sweep.sh --report "$work/array"
  log "ran the $tasks array tasks and the report step directly in $((SECONDS - t0)) s"
}

slurm_jobs=""
case $mode in
  fallback) why="MPOPI_TEST_SLURM=fallback" ;;
  auto | require)
    if install_slurm && start_slurm; then why=""; else why=${why:-unknown}; fi
    ;;
  *) echo "test-slurm: MPOPI_TEST_SLURM must be auto, require or fallback, not '$mode'" >&2; exit 2 ;;
esac
if [ -z "$why" ]; then
  path_taken="real Slurm"
  run_under_slurm
else
  [ "$mode" = require ] && { echo "test-slurm: slurm unavailable: $why (MPOPI_TEST_SLURM=require)" >&2; exit 1; }
  path_taken="fallback (slurm unavailable: $why)"
  log "slurm unavailable: $why; running the $tasks array tasks directly with SLURM_ARRAY_TASK_ID set"
  run_directly
fi

log "the same preset in one process"
t0=$SECONDS
"$bin" sweep --preset "$preset" --out "$work/single" --quiet
"$bin" report "$work/single" > /dev/null
log "single run took $((SECONDS - t0)) s"

# The merged report: every file but timing.md byte-identical.
fail=0
files() { (cd "$1" && find . -type f ! -name timing.md | LC_ALL=C sort); }
for f in report.md cells.csv; do
  [ -f "$work/single/report/$f" ] || { log "single run made no report/$f"; fail=1; }
done
if [ "$(files "$work/single/report")" != "$(files "$work/array/report")" ]; then
  log "the report files differ:"; diff <(files "$work/single/report") <(files "$work/array/report") >&2 || true
  fail=1
fi
n=0
while read -r f; do
  if cmp -s "$work/single/report/$f" "$work/array/report/$f"; then
    n=$((n + 1))
  else
    log "report/${f#./} differs between the sharded and the single run"
    diff "$work/single/report/$f" "$work/array/report/$f" 2> /dev/null | head -n 10 >&2 || true
    fail=1
  fi
done < <(files "$work/single/report")
log "$n of $(files "$work/single/report" | wc -l) report files byte-identical (timing.md aside): $(files "$work/single/report" | sed 's|^\./||' | tr '\n' ' ')"

# The shards: exactly shard-I-of-4, together the single run's trials, each once.
trials() { jq -c 'select((.type // "trial") == "trial") | [.cell, .seed, .digest]' "$@" | LC_ALL=C sort; }
shards=()
for ((i = 1; i <= tasks; i++)); do
  [ -f "$work/array/shard-$i-of-$tasks.jsonl" ] && shards+=("$work/array/shard-$i-of-$tasks.jsonl")
done
others=""
for f in "$work/array"/*.jsonl; do
  [[ ${f##*/} =~ ^shard-[0-9]+-of-$tasks\.jsonl$ ]] || others+=" ${f##*/}"
done
[ -z "$others" ] || { log "unexpected files in the array run: $others"; fail=1; }
[ ${#shards[@]} -gt 0 ] || { log "no shard files"; fail=1; }
if [ ${#shards[@]} -gt 0 ]; then
  dups=$(trials "${shards[@]}" | uniq -d)
  [ -z "$dups" ] || { log "trials in more than one shard line: $dups"; fail=1; }
  if [ "$(trials "${shards[@]}" | uniq)" != "$(trials "$work/single/trials.jsonl" | uniq)" ]; then
    log "the shards' (cell, seed, digest) set differs from the single run's:"
    diff <(trials "${shards[@]}" | uniq) <(trials "$work/single/trials.jsonl" | uniq) | head -n 20 >&2 || true
    fail=1
  fi
  log "${#shards[@]} shard files, $(trials "${shards[@]}" | wc -l) trials; single run $(trials "$work/single/trials.jsonl" | wc -l) trials"
fi
[ "$fail" = 0 ] || exit 1

stop_all
left=$(for p in "${daemon_pids[@]}"; do kill -0 "$p" 2> /dev/null && echo "$p"; done || true)
[ -z "$left" ] || { log "daemons still running: $left"; exit 1; }
log "passed in $((SECONDS - t_start)) s"
if [ "$path_taken" = "real Slurm" ]; then
  log "path: real Slurm ($slurm_jobs)"
else
  log "path: $path_taken"
fi
