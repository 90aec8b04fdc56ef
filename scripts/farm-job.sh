#!/usr/bin/env bash
# The bodies of the Slurm jobs scripts/farm-submit.sh submits (sbatch copies this script to its
# spool, so it knows nothing of the repository: the guidesim binary and every path come as
# arguments, all absolute). One subcommand a job:
#   farm-job.sh simulate GUIDESIM SCENE CACHE [--assets DIR ...]
#       the shot's simulation cache: a missing cache is simulated from the start; an existing
#       one is continued with --resume (a complete one re-simulates only the frames after its
#       last checkpoint); one that cannot be continued (another scene or build, corrupted,
#       empty: guidesim says "simulate it again") is simulated again from the start.
#   farm-job.sh render GUIDESIM SCENE CACHE DIR FIRST LAST CHUNK [render options ...]
#       array task i ($SLURM_ARRAY_TASK_ID) renders frames FIRST+i*CHUNK .. that +CHUNK-1
#       (at most LAST) from CACHE into DIR with render --chunk --resume.
#   farm-job.sh merge GUIDESIM SCENE DIR FIRST LAST [--video FILE] [--force] [--assets DIR ...]
#       guidesim merge of the frames FIRST:LAST in DIR (and the video).
# llvmpipe (the renderer) runs LP_NUM_THREADS rasterizer threads, one per CPU of the machine
# by default: unless LP_NUM_THREADS is set, a job uses as many as Slurm gave it
# ($SLURM_CPUS_ON_NODE), so that tasks sharing a node do not oversubscribe it.
# Exit status: guidesim's (2 also for a bad call of this script).
set -uo pipefail
say() { echo "farm-job: $*"; }
die() { echo "farm-job: error: $*" >&2; exit 2; }
[ $# -ge 1 ] || die "expected simulate, render or merge"
cmd=$1
shift
export LP_NUM_THREADS=${LP_NUM_THREADS:-${SLURM_CPUS_ON_NODE:-1}}
# For the logs: where, when (to the millisecond: the scheduler's latency is read from them).
say "$cmd on $(hostname) at $(date '+%F %T.%3N'), job ${SLURM_JOB_ID:-none}" \
    "(array ${SLURM_ARRAY_JOB_ID:-none} task ${SLURM_ARRAY_TASK_ID:-none}), LP_NUM_THREADS=$LP_NUM_THREADS"
finish() { say "$cmd ended with status $1 at $(date '+%F %T.%3N')"; exit "$1"; }

case "$cmd" in
  simulate)
    [ $# -ge 3 ] || die "usage: simulate GUIDESIM SCENE CACHE [--assets DIR ...]"
    bin=$1 scene=$2 cache=$3
    shift 3
    mkdir -p "$(dirname "$cache")" || finish 1
    status=0
    if [ -e "$cache" ]; then
      err=$(mktemp)
      "$bin" simulate "$scene" --cache "$cache" --resume -q "$@" 2>"$err" || status=$?
      cat "$err" >&2
      if [ "$status" -eq 1 ] && grep -q 'simulate it again' "$err"; then
        say "the cache cannot be continued: simulating it again from the start"
        status=0
        "$bin" simulate "$scene" --cache "$cache" -q "$@" || status=$?
      fi
      rm -f "$err"
    else
      "$bin" simulate "$scene" --cache "$cache" -q "$@" || status=$?
    fi
    finish "$status"
    ;;
  render)
    [ $# -ge 7 ] || die "usage: render GUIDESIM SCENE CACHE DIR FIRST LAST CHUNK [options ...]"
    bin=$1 scene=$2 cache=$3 dir=$4 first=$5 last=$6 chunk=$7
    shift 7
    task=${SLURM_ARRAY_TASK_ID:-}
    [[ "$task" =~ ^[0-9]+$ ]] || die "render runs as a Slurm array task (no SLURM_ARRAY_TASK_ID)"
    a=$((first + task * chunk))
    b=$((a + chunk - 1))
    [ "$b" -le "$last" ] || b=$last
    [ "$a" -le "$last" ] || die "task $task starts at frame $a, after the last frame $last"
    say "task $task: frames $a:$b of $scene into $dir"
    status=0
    "$bin" render "$scene" --cache "$cache" -o "$dir" --frames "$a:$b" --chunk --resume -q "$@" ||
      status=$?
    finish "$status"
    ;;
  merge)
    [ $# -ge 5 ] || die "usage: merge GUIDESIM SCENE DIR FIRST LAST [options ...]"
    bin=$1 scene=$2 dir=$3 first=$4 last=$5
    shift 5
    status=0
    "$bin" merge "$scene" -o "$dir" --frames "$first:$last" -q "$@" || status=$?
    finish "$status"
    ;;
  *) die "unknown subcommand '$cmd' (expected simulate, render or merge)" ;;
esac
