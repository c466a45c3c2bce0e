#!/usr/bin/env bash
# Runs one of `mpopi sweep`'s experiment sweeps as a Slurm job array, then merges it.
#
#   scripts/slurm-sweep.sh PRESET OUTDIR [TASKS]     submit (TASKS defaults to 16)
#   scripts/slurm-sweep.sh --task PRESET OUTDIR [TASKS]   run one array task's shard here
#   scripts/slurm-sweep.sh --report OUTDIR           run the merge step here
#
# Submitting makes two jobs:
#   1. a job array of TASKS tasks, indices 0..TASKS-1; task i runs
#        mpopi sweep --preset PRESET --out OUTDIR --shard (i+1)/TASKS --threads $SLURM_CPUS_PER_TASK --quiet
#      which appends one JSON line per finished trial to OUTDIR/shard-(i+1)-of-TASKS.jsonl;
#   2. a job that depends on it (--dependency=afterok:<array job id>) and runs
#        mpopi report OUTDIR
#      which merges every OUTDIR/*.jsonl into OUTDIR/report/ (report.md, cells.csv, *.svg,
#      timing.md). If any array task fails, Slurm cancels this job (--kill-on-invalid-dep=yes).
# It prints both job ids and writes them to OUTDIR/slurm-jobs (lines "array=ID", "report=ID").
# Slurm's own logs go to OUTDIR/slurm-logs/ (%A_%a.out per task, report-%j.out).
# PRESET may also be a spec file (an existing file: passed as --spec with its absolute path).
#
# Inside an array task (SLURM_ARRAY_TASK_ID set) the submit command line runs that task's
# shard instead of submitting, so the script itself can be the body of a job array:
#   sbatch --array=0-15 --cpus-per-task=4 scripts/slurm-sweep.sh smoke /shared/out 16
# (from the repo root, or with MPOPI_BIN set: Slurm runs a spooled copy of the script; the
# report step is then yours to run: scripts/slurm-sweep.sh --report /shared/out).
# `--task` does the same explicitly; without TASKS it takes SLURM_ARRAY_TASK_COUNT. This is
# also how to run the tasks without Slurm: SLURM_ARRAY_TASK_ID=0..N-1, one process each.
#
# The MuJoCo presets (table2-half-cheetah, table2-ant) need a binary built with the mujoco
# feature (`bash scripts/mujoco.sh cargo build --release --features mujoco`); it finds MuJoCo
# through an rpath to this repo's .mujoco/lib, which must then be on the shared filesystem too.
#
# Options, from the environment:
#   MPOPI_BIN         the mpopi binary (default: this repo's target/release/mpopi). It must
#                     be reachable at the same path on the compute nodes.
#   MPOPI_PARTITION   partition (-p); default: the cluster's default partition
#   MPOPI_CPUS        CPUs per array task (--cpus-per-task, and so mpopi's --threads); default 4
#   MPOPI_TIME        time limit per array task (--time); default 4:00:00
#   MPOPI_REPORT_TIME time limit of the report job; default 0:30:00
#   MPOPI_MEM         memory per task (--mem), e.g. 4G; default: the cluster's default
#   MPOPI_ARRAY_MAX   run at most this many array tasks at once (--array=0-N%MAX); default: no cap
#   MPOPI_SBATCH_ARGS more sbatch arguments for both jobs (word-split), e.g. "--account=abc"
#   MPOPI_SWEEP_ARGS  more `mpopi sweep` arguments (word-split), e.g. "--trials 5"
#   MPOPI_SBATCH      the sbatch command (default: sbatch)
#
# On a real cluster:
#   - OUTDIR must be on a filesystem shared by the login node and every compute node (home,
#     project or scratch space, not /tmp): the tasks write their shards there and the report
#     job reads them all. The repo (for this script) and MPOPI_BIN must be shared as well.
#     Build the binary once where the nodes can run it: cargo build --release --bin mpopi.
#   - Resubmitting the same PRESET OUTDIR resumes: mpopi sweep skips every trial already in
#     any OUTDIR/*.jsonl (and drops a killed task's half-written last line), so after a
#     time-out, node failure or cancelled task, submit again and only the missing trials run;
#     the report job then merges everything. TASKS may even change between submissions (new
#     shard files appear beside the old ones; the report does not depend on the split).
#   - To rerun only the merge: scripts/slurm-sweep.sh --report OUTDIR (or mpopi report OUTDIR).
#   - Watch it with squeue -u "$USER"; a task's log is OUTDIR/slurm-logs/<array id>_<index>.out.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
self="$here/$(basename "${BASH_SOURCE[0]}")"
repo=$(cd "$here/.." && pwd)

usage() {
  sed -n '2,8p' "$self" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
die() { echo "slurm-sweep: $*" >&2; exit 1; }

bin() { # the binary, as an absolute path
  local b=${MPOPI_BIN:-$repo/target/release/mpopi}
  # Submitted directly with sbatch, this script runs from Slurm's spool: try the submit dir.
  if [ -z "${MPOPI_BIN:-}" ] && [ ! -x "$b" ] && [ -n "${SLURM_SUBMIT_DIR:-}" ]; then
    b=$SLURM_SUBMIT_DIR/target/release/mpopi
  fi
  case $b in /*) ;; *) b="$PWD/$b" ;; esac
  [ -x "$b" ] || die "no mpopi binary at $b (build it: cargo build --release --bin mpopi, or set MPOPI_BIN)"
  printf '%s\n' "$b"
}

source_args() { # PRESET -> the sweep's --preset or --spec arguments
  if [ -f "$1" ]; then
    printf '%s\n' --spec "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
  else
    printf '%s\n' --preset "$1"
  fi
}

abs_dir() { # make the directory and print its absolute path
  mkdir -p "$1" && (cd "$1" && pwd)
}

positive() { [[ $1 =~ ^[1-9][0-9]*$ ]] || die "$2 must be a positive integer, not '$1'"; }

run_task() { # PRESET OUTDIR [TASKS]: one array task's shard
  case $# in 2 | 3) ;; *) usage ;; esac
  local preset=$1 out tasks=${3:-${SLURM_ARRAY_TASK_COUNT:-}} id=${SLURM_ARRAY_TASK_ID:-}
  [ -n "$id" ] || die "--task needs SLURM_ARRAY_TASK_ID (0-based)"
  [ -n "$tasks" ] || die "--task needs TASKS or SLURM_ARRAY_TASK_COUNT"
  positive "$tasks" TASKS
  if ! [[ $id =~ ^[0-9]+$ ]] || [ "$id" -ge "$tasks" ]; then
    die "SLURM_ARRAY_TASK_ID=$id is not in 0..$((tasks - 1))"
  fi
  out=$(abs_dir "$2")
  local b shard=$((id + 1))/$tasks
  b=$(bin)
  local -a cmd=("$b" sweep)
  mapfile -t src < <(source_args "$preset")
  cmd+=("${src[@]}" --out "$out" --shard "$shard")
  # Threads: the CPUs Slurm gave this task; outside Slurm, MPOPI_CPUS if set, else mpopi's default.
  local threads=${SLURM_CPUS_PER_TASK:-${MPOPI_THREADS:-}}
  [ -n "$threads" ] && cmd+=(--threads "$threads")
  # shellcheck disable=SC2206
  [ -n "${MPOPI_SWEEP_ARGS:-}" ] && cmd+=($MPOPI_SWEEP_ARGS)
  cmd+=(--quiet)
  echo "slurm-sweep: task ${SLURM_ARRAY_JOB_ID:-direct}_${id} on $(hostname -s): shard $shard: ${cmd[*]}" >&2
  local t0=$SECONDS
  "${cmd[@]}"
  echo "slurm-sweep: task ${SLURM_ARRAY_JOB_ID:-direct}_${id}: shard $shard done in $((SECONDS - t0)) s" >&2
}

run_report() { # OUTDIR
  [ $# -eq 1 ] || usage
  local out b
  out=$(abs_dir "$1")
  b=$(bin)
  echo "slurm-sweep: report ${SLURM_JOB_ID:-direct}: $b report $out" >&2
  "$b" report "$out"
}

submit() { # PRESET OUTDIR [TASKS]
  case $# in 2 | 3) ;; *) usage ;; esac
  local preset=$1 out tasks=${3:-16}
  positive "$tasks" TASKS
  local cpus=${MPOPI_CPUS:-4}
  positive "$cpus" MPOPI_CPUS
  out=$(abs_dir "$2")
  mkdir -p "$out/slurm-logs"
  local b
  b=$(bin)
  # A spec file is resolved now, so the tasks find it wherever they start.
  mapfile -t src < <(source_args "$preset")
  [ "${src[0]}" = --spec ] && preset=${src[1]}

  local sbatch=${MPOPI_SBATCH:-sbatch}
  local -a common=(--parsable --chdir "$out")
  [ -n "${MPOPI_PARTITION:-}" ] && common+=(--partition "$MPOPI_PARTITION")
  [ -n "${MPOPI_MEM:-}" ] && common+=(--mem "$MPOPI_MEM")
  # shellcheck disable=SC2206
  [ -n "${MPOPI_SBATCH_ARGS:-}" ] && common+=($MPOPI_SBATCH_ARGS)

  local range=0-$((tasks - 1))
  [ -n "${MPOPI_ARRAY_MAX:-}" ] && range+="%$MPOPI_ARRAY_MAX"
  local name
  name=mpopi-$(basename "$preset")
  name=${name%.*}
  # The body is this script's --task mode, by absolute path (sbatch would run a copy of a
  # submitted script from its spool, where $0 no longer points into the repo).
  local body report_body
  body=$(printf 'exec env MPOPI_BIN=%q bash %q --task %q %q %q' "$b" "$self" "$preset" "$out" "$tasks")
  report_body=$(printf 'exec env MPOPI_BIN=%q bash %q --report %q' "$b" "$self" "$out")

  local array_id report_id
  array_id=$("$sbatch" "${common[@]}" --job-name "$name" --array "$range" \
    --cpus-per-task "$cpus" --time "${MPOPI_TIME:-4:00:00}" \
    --output "$out/slurm-logs/%A_%a.out" --wrap "$body")
  array_id=${array_id%%;*}
  [[ $array_id =~ ^[0-9]+$ ]] || die "sbatch gave no job id for the array: '$array_id'"
  report_id=$("$sbatch" "${common[@]}" --job-name "$name-report" \
    --dependency "afterok:$array_id" --kill-on-invalid-dep=yes \
    --cpus-per-task 1 --time "${MPOPI_REPORT_TIME:-0:30:00}" \
    --output "$out/slurm-logs/report-%j.out" --wrap "$report_body")
  report_id=${report_id%%;*}
  [[ $report_id =~ ^[0-9]+$ ]] || die "sbatch gave no job id for the report: '$report_id'"
  printf 'array=%s\nreport=%s\n' "$array_id" "$report_id" > "$out/slurm-jobs"
  echo "slurm-sweep: submitted array job $array_id ($tasks tasks, $cpus CPUs each) and report job $report_id (afterok:$array_id); results in $out"
}

case ${1:-} in
  --task) shift; run_task "$@" ;;
  --report) shift; run_report "$@" ;;
  -h | --help | "") usage ;;
  -*) usage ;;
  *)
    if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then run_task "$@"; else submit "$@"; fi
    ;;
esac
