#!/usr/bin/env bash
# Submits shots to a Slurm cluster: per shot, a simulate job (the shot's simulation cache), a
# job array rendering chunks of frames from it once it is done, and a merge job once every
# chunk is done (manifest.json, and the video with --video). Prints a line per shot:
#   shot NAME: simulate=ID render=ID merge=ID tasks=0-K frames=A:B chunk=C out=DIR logs=DIR
#   scripts/farm-submit.sh [options] [SCENE.yaml ...] [--batch FILE ...] [-- render options]
# Options:
#   -o OUT          output root (default $OUT_ROOT, else ./out), on a file system every node
#                   shares: frames in OUT/NAME, the cache OUT/cache/NAME.gscache, the jobs' logs
#                   OUT/logs/NAME/{simulate_JOB,render_ARRAY_TASK,merge_JOB}.log
#   -c, --chunk N   frames per array task (default 50): task i renders A+i*N .. A+i*N+N-1
#   -p, --partition P     sbatch --partition       -t, --time T   sbatch --time (each job)
#   --mem M               sbatch --mem             --cpus N       sbatch --cpus-per-task (the
#                   renderer's threads follow it: LP_NUM_THREADS, unless set, is the job's CPUs)
#   --sbatch 'FLAGS'      more sbatch flags for every job (split on blanks; repeatable)
#   --video EXT     the merge job also encodes OUT/NAME.EXT (mp4, webm or gif) with ffmpeg
#   --tasks LIST    one shot only: resubmit the array tasks LIST (e.g. 3 or 0,4-5) and a new
#                   merge job; no simulate job (a task whose cache is partial simulates the
#                   frames it lacks). The chunks and frames must be the first submission's
#                   (recorded in OUT/logs/NAME/farm-submit.txt; -c defaults to its chunk)
#   --dry-run       check the scenes, print the sbatch command lines (<SIM_ID:NAME>,
#                   <RENDER_ID:NAME> for the ids), submit nothing, write nothing
# SCENE, OUT and batch files (format: scripts/batch.sh) are relative to where it is run; every
# path handed to Slurm is made absolute. NAME as scripts/render-all.sh names it. The render
# options (a batch file's, then those after --) go to each chunk's guidesim render
# (--width, --height, --samples, --overlay, --encode-threads, --assets, --force; --assets and
# --force to the merge too); --frames A:B (A, A:, :B) picks the frames to render, split into
# chunks. Not with the farm: -o, --cache, --video (use --video EXT), --no-frames, --compare,
# --chunk, --resume (always on: a resubmitted chunk keeps the frames it finished).
# The guidesim used (said on the first line): $GUIDESIM, else guidesim on PATH, else the
# repository's build/app/guidesim; it must be at that path on every node. Every scene is
# checked (guidesim check) before anything is submitted. A shot whose submission fails half-way
# has its queued jobs cancelled.
# Exit status: 0 submitted, 1 sbatch or guidesim missing or failing, 2 usage or a bad scene.
set -uo pipefail
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
OUT=${OUT_ROOT:-out}
CHUNK=50
CHUNK_GIVEN=0
SBATCH_COMMON=()
VIDEO=""
TASKS=""
DRY=0
EXTRA=()
usage() { echo "farm-submit: $1 (see scripts/farm-submit.sh --help)" >&2; exit 2; }
need() { [ "$2" -ge 2 ] || usage "$1 needs a value"; }
# shellcheck source=batch.sh
source "$(dirname "${BASH_SOURCE[0]}")/batch.sh" || { echo "$(basename "$0"): cannot read batch.sh beside it" >&2; exit 1; }
while [ $# -gt 0 ]; do
  case "$1" in
    -o) need "$1" $#; OUT=$2; shift 2 ;;
    -c|--chunk) need "$1" $#; CHUNK=$2; CHUNK_GIVEN=1; shift 2 ;;
    --chunk=*) CHUNK=${1#*=}; CHUNK_GIVEN=1; shift ;;
    -p|--partition) need "$1" $#; SBATCH_COMMON+=("--partition=$2"); shift 2 ;;
    --partition=*) SBATCH_COMMON+=("$1"); shift ;;
    -t|--time) need "$1" $#; SBATCH_COMMON+=("--time=$2"); shift 2 ;;
    --time=*) SBATCH_COMMON+=("$1"); shift ;;
    --mem) need "$1" $#; SBATCH_COMMON+=("--mem=$2"); shift 2 ;;
    --mem=*) SBATCH_COMMON+=("$1"); shift ;;
    --cpus) need "$1" $#; SBATCH_COMMON+=("--cpus-per-task=$2"); shift 2 ;;
    --cpus=*) SBATCH_COMMON+=("--cpus-per-task=${1#*=}"); shift ;;
    --sbatch) need "$1" $#; read -ra words <<<"$2"; SBATCH_COMMON+=("${words[@]}"); shift 2 ;;
    --sbatch=*) read -ra words <<<"${1#*=}"; SBATCH_COMMON+=("${words[@]}"); shift ;;
    --video) need "$1" $#; VIDEO=$2; shift 2 ;;
    --video=*) VIDEO=${1#*=}; shift ;;
    --tasks) need "$1" $#; TASKS=$2; shift 2 ;;
    --tasks=*) TASKS=${1#*=}; shift ;;
    --dry-run) DRY=1; shift ;;
    --batch) need "$1" $#; batch_read "$2"; shift 2 ;;
    --batch=*) batch_read "${1#--batch=}"; shift ;;
    --) shift; EXTRA=("$@"); break ;;
    -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) usage "unknown option '$1'" ;;
    *) batch_add "$1"; shift ;;
  esac
done
[[ "$CHUNK" =~ ^[1-9][0-9]*$ ]] || usage "--chunk wants a positive number of frames, got '$CHUNK'"
[ -n "$OUT" ] || usage "-o wants a folder"
case "$VIDEO" in ''|mp4|webm|gif) ;; *) usage "--video wants mp4, webm or gif, got '$VIDEO'" ;; esac
[ ${#BATCH_SCENES[@]} -gt 0 ] || usage "no scene: name scenes, or --batch FILE"
if [ -n "$TASKS" ]; then
  [ ${#BATCH_SCENES[@]} -eq 1 ] || usage "--tasks resubmits tasks of one shot; got ${#BATCH_SCENES[@]} scenes"
  [[ "$TASKS" =~ ^[0-9]+(-[0-9]+)?(,[0-9]+(-[0-9]+)?)*$ ]] ||
    usage "--tasks wants array indices like 3 or 0,4-5, got '$TASKS'"
fi
# Absolute, lexically ("x/.." folded, symbolic links kept).
absolute() { case "$1" in /*) batch_normalise "$1" ;; *) batch_normalise "$PWD/$1" ;; esac; }
OUT=$(absolute "$OUT")
batch_names "$OUT"

# The binary: the same choice as scripts/render-all.sh; absolute (the nodes run it).
batch_guidesim farm-submit "$REPO" ""
BIN=$(absolute "$BIN")
if [ "$DRY" = 0 ] && ! command -v sbatch >/dev/null; then
  echo "farm-submit: no sbatch on PATH (Slurm's client commands); --dry-run prints the jobs" >&2
  exit 1
fi
JOB_SCRIPT=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/farm-job.sh  # beside this script

# Every scene checked, and its options sorted out, before anything is submitted.
declare -a SCENE_ABS FIRST LAST RENDER_OPTS MERGE_OPTS SIM_OPTS
bad=0
for k in "${!BATCH_SCENES[@]}"; do
  scene=${BATCH_SCENES[$k]}
  batch_options "$k" "${EXTRA[@]}"
  opts=("${BATCH_OPTS[@]}")
  frames="" r_opts=() m_opts=() assets=()
  i=0
  while [ $i -lt ${#opts[@]} ]; do
    w=${opts[$i]}
    v=""
    if [ $((i + 1)) -lt ${#opts[@]} ] && [ "${opts[$((i + 1))]#-}" = "${opts[$((i + 1))]}" ]; then
      v=${opts[$((i + 1))]}
    fi
    case "$w" in
      --frames) [ -n "$v" ] || usage "$scene: --frames needs a value"; frames=$v; i=$((i + 2)) ;;
      --frames=*) frames=${w#*=}; i=$((i + 1)) ;;
      --assets) [ -n "$v" ] || usage "$scene: --assets needs a folder"
                assets+=(--assets "$(absolute "$v")"); i=$((i + 2)) ;;
      --assets=*) assets+=(--assets "$(absolute "${w#*=}")"); i=$((i + 1)) ;;
      --force) r_opts+=(--force); m_opts+=(--force); i=$((i + 1)) ;;
      -q|--quiet) i=$((i + 1)) ;;  # always quiet
      -o|--output|--output=*|--cache|--cache=*|--chunk|--resume|--compare|--compare=*|--no-frames)
        usage "$scene: $w is not for the farm (farm-submit chooses the folders and chunks)" ;;
      --video|--video=*) usage "$scene: --video goes to farm-submit (--video EXT: OUT/NAME.EXT)" ;;
      -*) r_opts+=("$w"); i=$((i + 1))
          if [ -n "$v" ]; then r_opts+=("$v"); i=$((i + 1)); fi ;;
      *) usage "$scene: '$w' is not an option" ;;
    esac
  done
  check=$("$BIN" check "$scene" "${assets[@]}" 2>&1)
  status=$?
  if [ $status -ne 0 ]; then
    echo "farm-submit: $scene is not a valid scene (guidesim check: exit $status):" >&2
    grep -m 20 . <<<"$check" | sed 's/^/  /' >&2
    bad=1
    continue
  fi
  count=$(sed -n 's/^frames: \([0-9][0-9]*\) (0:[0-9]*) at .*/\1/p' <<<"$check")
  [ -n "$count" ] || { echo "farm-submit: guidesim check printed no 'frames: N' line for $scene" >&2; exit 1; }
  lastf=$((count - 1))
  case "$frames" in
    '') a=0; b=$lastf ;;
    *:*) a=${frames%%:*}; b=${frames#*:}; a=${a:-0}; b=${b:-$lastf} ;;
    *) a=$frames; b=$frames ;;
  esac
  [[ "$a" =~ ^[0-9]+$ && "$b" =~ ^[0-9]+$ ]] ||
    usage "$scene: --frames: expected A:B, A, A: or :B with whole numbers, got '$frames'"
  a=$((10#$a)) b=$((10#$b))
  [ "$a" -le "$b" ] && [ "$b" -le "$lastf" ] ||
    usage "$scene: --frames $frames is outside the scene's frames 0:$lastf (or backwards)"
  SCENE_ABS[$k]=$(absolute "$scene")
  FIRST[$k]=$a
  LAST[$k]=$b
  RENDER_OPTS[$k]=$(_batch_join "${assets[@]}" "${r_opts[@]}")
  MERGE_OPTS[$k]=$(_batch_join "${assets[@]}" "${m_opts[@]}")
  SIM_OPTS[$k]=$(_batch_join "${assets[@]}")
done
[ $bad -eq 0 ] || { echo "farm-submit: nothing submitted" >&2; exit 2; }

# --tasks: the chunks and frames of the first submission (recorded in OUT/logs/NAME/).
if [ -n "$TASKS" ]; then
  record=$OUT/logs/${BATCH_NAMES[0]}/farm-submit.txt
  if [ -f "$record" ]; then
    read -r rec_first rec_last rec_chunk <"$record"
    if [ "$CHUNK_GIVEN" = 0 ]; then CHUNK=$rec_chunk; fi
    [ "$CHUNK" = "$rec_chunk" ] && [ "${FIRST[0]}" = "$rec_first" ] && [ "${LAST[0]}" = "$rec_last" ] ||
      usage "--tasks: this shot was submitted with frames $rec_first:$rec_last in chunks of $rec_chunk ($record), not ${FIRST[0]}:${LAST[0]} in chunks of $CHUNK"
  fi
  ntasks=$(( (LAST[0] - FIRST[0]) / CHUNK + 1 ))
  IFS=, read -ra items <<<"$TASKS"
  for item in "${items[@]}"; do
    for t in ${item/-/ }; do
      [ $((10#$t)) -lt "$ntasks" ] ||
        usage "--tasks: no task $t: frames ${FIRST[0]}:${LAST[0]} in chunks of $CHUNK are tasks 0-$((ntasks - 1))"
    done
  done
fi

# sbatch ARGS...: prints the job id (with --dry-run: prints the command line, and a placeholder
# as the id). Placeholders in arguments, <..._ID:NAME>, are printed as they are.
quoted() {
  local w line=""
  for w in "$@"; do
    case "$w" in *'<'*'>'*) line+="$w " ;; *) line+="$(printf '%q' "$w") " ;; esac
  done
  echo "${line% }"
}
SUBMITTED=()
exec 3>&1  # the dry run's lines, from inside $(submit ...)
submit() {
  local placeholder=$1; shift
  if [ "$DRY" = 1 ]; then
    quoted sbatch --parsable "$@" >&3
    echo "$placeholder"
    return 0
  fi
  local out status=0
  out=$(sbatch --parsable "$@" 2>&1) || status=$?
  if [ $status -ne 0 ] || ! [[ "${out%%;*}" =~ ^[0-9]+$ ]]; then
    echo "farm-submit: sbatch failed (exit $status): $out" >&2
    return 1
  fi
  echo "${out%%;*}"
}
# A shot whose submission failed half-way: its jobs already queued are cancelled.
abandon() {
  local name=$1; shift
  if [ $# -gt 0 ]; then
    scancel "$@" 2>/dev/null
    echo "farm-submit: $name: cancelled its jobs $*" >&2
  fi
  [ ${#SUBMITTED[@]} -eq 0 ] || echo "farm-submit: the shots submitted before it stay queued: ${SUBMITTED[*]}" >&2
  exit 1
}

jobs=0
for k in "${!BATCH_SCENES[@]}"; do
  name=${BATCH_NAMES[$k]}
  scene=${SCENE_ABS[$k]}
  a=${FIRST[$k]} b=${LAST[$k]}
  dir=$OUT/$name
  cache=$OUT/cache/$name.gscache
  logs=$OUT/logs/$name
  ntasks=$(( (b - a) / CHUNK + 1 ))
  array=${TASKS:-0-$((ntasks - 1))}
  render_opts=() merge_opts=() sim_opts=()
  _batch_split render_opts "${RENDER_OPTS[$k]}"
  _batch_split merge_opts "${MERGE_OPTS[$k]}"
  _batch_split sim_opts "${SIM_OPTS[$k]}"
  [ -z "$VIDEO" ] || merge_opts+=(--video "$OUT/$name.$VIDEO")
  common=(--chdir="$OUT" "${SBATCH_COMMON[@]}")
  if [ "$DRY" = 0 ]; then
    mkdir -p "$logs" "$OUT/cache" || exit 1
    [ -n "$TASKS" ] || echo "$a $b $CHUNK" >"$logs/farm-submit.txt"
  fi
  queued=()
  dependency=()
  sim_id="-"
  if [ -z "$TASKS" ]; then
    sim_id=$(submit "<SIM_ID:$name>" --job-name="sim-$name" --output="$logs/simulate_%j.log" \
            "${common[@]}" "$JOB_SCRIPT" simulate "$BIN" "$scene" "$cache" "${sim_opts[@]}") ||
      abandon "$name"
    queued+=("$sim_id")
    dependency=(--dependency="afterok:$sim_id" --kill-on-invalid-dep=yes)
  fi
  render_id=$(submit "<RENDER_ID:$name>" --job-name="render-$name" --array="$array" \
             "${dependency[@]}" --output="$logs/render_%A_%a.log" "${common[@]}" \
             "$JOB_SCRIPT" render "$BIN" "$scene" "$cache" "$dir" "$a" "$b" "$CHUNK" \
             "${render_opts[@]}") || abandon "$name" "${queued[@]}"
  queued+=("$render_id")
  merge_id=$(submit "<MERGE_ID:$name>" --job-name="merge-$name" \
            --dependency="afterok:$render_id" --kill-on-invalid-dep=yes \
            --output="$logs/merge_%j.log" "${common[@]}" \
            "$JOB_SCRIPT" merge "$BIN" "$scene" "$dir" "$a" "$b" "${merge_opts[@]}") ||
    abandon "$name" "${queued[@]}"
  SUBMITTED+=("$name")
  jobs=$((jobs + ${#queued[@]} + 1))
  echo "shot $name: simulate=$sim_id render=$render_id merge=$merge_id tasks=$array frames=$a:$b chunk=$CHUNK out=$dir logs=$logs"
done
shots="${#SUBMITTED[@]} shot"
[ ${#SUBMITTED[@]} -eq 1 ] || shots+=s
if [ "$DRY" = 1 ]; then
  echo "farm-submit: dry run: $shots, nothing submitted"
else
  echo "farm-submit: $shots submitted ($jobs jobs); follow them with squeue --me"
fi
