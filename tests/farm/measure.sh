#!/usr/bin/env bash
# Measures the farm on the local single-node Slurm of tests/farm/local_slurm.sh (root; not a
# CTest test; run it on an idle machine): one shot rendered from one cache by 1, 2 and 4 array
# tasks, against a plain single-process render, and the scheduler's cost per task.
#   tests/farm/measure.sh GUIDESIM [SCENE] [FRAMES] [render options...]
# default: scenes/simply_implicit.yaml 0:299 --width 640 --height 360. Prints one line per run:
# submit -> merge done, and the render part alone (first task start -> last task end, from the
# jobs' logs, to the millisecond).
set -uo pipefail
SRC=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BIN=$(realpath "$1")
SCENE=$(realpath "${2:-$SRC/scenes/simply_implicit.yaml}")
FRAMES=${3:-0:299}
shift $(($# < 3 ? $# : 3))
OPTS=("$@")
[ ${#OPTS[@]} -gt 0 ] || OPTS=(--width 640 --height 360)
[ "$(id -u)" -eq 0 ] || { echo "measure: needs root" >&2; exit 2; }
T=$(mktemp -d)
source "$SRC/tests/farm/local_slurm.sh"
trap 'local_slurm_stop; rm -rf "$T"' EXIT
now() { date +%s.%N; }
sub() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }
# The times (s since the epoch, sorted) of the farm-job log lines "farm-job: render on HOST at
# DATE TIME, ..." (starts) or "farm-job: JOB ended with status S at DATE TIME" (ends).
to_epoch() { while read -r d t; do date -d "$d $t" +%s.%N; done | sort -n; }
starts() { sed -n 's/^farm-job: [a-z]* on .* at \([0-9-]* [0-9:.]*\), job.*/\1/p' "$@" | to_epoch; }
ends() { sed -n 's/^farm-job: [a-z]* ended with status [0-9]* at \([0-9-]* [0-9:.]*\)$/\1/p' "$@" | to_epoch; }
wait_job() {
  local s
  while :; do
    s=$(scontrol show job "$1" -o 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2)
    case "$s" in COMPLETED|FAILED|CANCELLED|TIMEOUT) echo "$s"; return ;; esac
    sleep 1  # (polling often costs the renders CPU time: the ends are read from the logs)
  done
}
local_slurm_start "$T/cluster" || exit 1
first=${FRAMES%%:*} last=${FRAMES#*:}
count=$((last - first + 1))
name=$(basename "$SCENE" .yaml)
echo "measure: $name frames $FRAMES ($count) ${OPTS[*]}, $(nproc) CPUs, $(uptime | sed 's/.*load/load/')"

# The cache, once, by the farm's simulate job (submit -> done).
mkdir -p "$T/master/logs/$name" "$T/master/cache"
t0=$(now)
sim=$(sbatch --parsable -o "$T/master/logs/$name/sim.log" "$SRC/scripts/farm-job.sh" simulate "$BIN" "$SCENE" "$T/master/cache/$name.gscache")
[ "$(wait_job "$sim")" = COMPLETED ] || { cat "$T/master/logs/$name/sim.log"; exit 1; }
echo "simulate job (the whole scene): $(sub "$t0" "$(ends "$T/master/logs/$name/sim.log")") s from submit to done; $(grep '^simulated' "$T/master/logs/$name/sim.log")"

# A plain render from the cache, no Slurm: llvmpipe's default threads, then 1.
for lp in default 1; do
  t0=$(now)
  if [ $lp = default ]; then
    "$BIN" render "$SCENE" --cache "$T/master/cache/$name.gscache" -o "$T/plain_$lp" --frames "$FRAMES" "${OPTS[@]}" -q >/dev/null
  else
    LP_NUM_THREADS=$lp "$BIN" render "$SCENE" --cache "$T/master/cache/$name.gscache" -o "$T/plain_$lp" --frames "$FRAMES" "${OPTS[@]}" -q >/dev/null
  fi
  echo "plain render, LP_NUM_THREADS=$lp: $(sub "$t0" "$(now)") s"
done

# The farm: N tasks (chunks of count/N), render + merge only (--tasks: the cache is there).
run_farm() {
  local tasks=$1 cpus=$2 chunk out t0 line merge end starts ends
  chunk=$(( (count + tasks - 1) / tasks ))
  out=$T/farm_${tasks}_$cpus
  mkdir -p "$out/cache"
  cp "$T/master/cache/$name.gscache" "$out/cache/"
  t0=$(now)
  line=$(GUIDESIM=$BIN bash "$SRC/scripts/farm-submit.sh" -o "$out" -c "$chunk" --cpus "$cpus" \
           --tasks "0-$((tasks - 1))" "$SCENE" -- --frames "$FRAMES" "${OPTS[@]}" | grep '^shot ')
  merge=$(sed -n 's/.* merge=\([0-9]*\) .*/\1/p' <<<"$line")
  [ "$(wait_job "$merge")" = COMPLETED ] || { echo "measure: the farm run failed: $line" >&2; exit 1; }
  end=$(ends "$out/logs/$name"/merge_*.log)
  mapfile -t starts < <(starts "$out/logs/$name"/render_*.log)
  mapfile -t ends < <(ends "$out/logs/$name"/render_*.log)
  cmp -s <(cd "$out/$name" && cat frame_*.png) <(cd "$T/plain_default" && cat frame_*.png) || echo "measure: the frames differ!"
  echo "farm, $tasks tasks of $chunk frames, --cpus $cpus: $(sub "$t0" "$end") s from submit to merge done; render part $(sub "${starts[0]}" "${ends[-1]}") s (first task start to last task end)"
  # Where the rest goes: each task's start and end after the submit, the merge job's.
  local f timeline=""
  for f in "$out/logs/$name"/render_*.log "$out/logs/$name"/merge_*.log; do
    timeline+=" $(basename "$f" .log) $(sub "$t0" "$(starts "$f")")-$(sub "$t0" "$(ends "$f")")"
  done
  echo "   after submit (s):$timeline"
}
run_farm 1 2
run_farm 1 1
run_farm 2 1
run_farm 4 1

# The scheduler's cost: an array of N trivial tasks.
n=20
t0=$(now)
a=$(sbatch --parsable -o /dev/null --array=0-$((n - 1)) --wrap true)
while [ -n "$(squeue -h -j "$a" 2>/dev/null)" ]; do sleep 0.1; done  # (nothing to slow down)
echo "array of $n trivial tasks on $(nproc) CPUs: $(sub "$t0" "$(now)") s from submit to the last one done"
