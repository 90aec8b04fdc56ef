#!/usr/bin/env bash
# scripts/farm-submit.sh against a real Slurm: a single-node cluster on localhost started here
# (tests/farm/local_slurm.sh: munged, slurmctld, slurmd, all files in a temporary folder).
#  1. two shipped scenes at 96x54, in uneven chunks, from a batch file: each shot's simulate
#     job, render array and merge job (with --video mp4) run, and the frames and the merged
#     manifest.json are those of a single-process guidesim render of the same scene and
#     options, the videos have every frame;
#  2. one chunk made to fail (a folder where one of its frames goes): the array task fails,
#     the merge job is cancelled (never left pending), the failure shows in squeue; that task
#     resubmitted alone with --tasks, the shot merges and matches the reference again.
# Every daemon it started is stopped by its PID on exit, whatever happens. Needs root (exit 77,
# skipped, otherwise). Usage: slurm_test.sh SOURCE_DIR GUIDESIM_BINARY (SLURM_TEST_KEEP=1: keep
# its temporary folder, the cluster's and the jobs' logs, for a look).
set -uo pipefail
SRC=$1
BIN=$2
if [ "$(id -u)" -ne 0 ]; then
  echo "slurm_test: skipped: needs root (it starts munged, slurmctld and slurmd of its own)"
  exit 77
fi
START=$(date +%s.%N)
elapsed() { awk -v a="$START" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }
for tool in munged slurmctld slurmd sbatch squeue scontrol python3 ffprobe; do
  command -v "$tool" >/dev/null || {
    echo "slurm_test: FAIL: no $tool (scripts/install-deps.sh installs slurm-wlm and munge)" >&2
    exit 1
  }
done
T=$(mktemp -d)
# shellcheck source=local_slurm.sh
source "$SRC/tests/farm/local_slurm.sh"
cleanup() {
  local status=$?
  local_slurm_stop
  if [ -n "${SLURM_TEST_KEEP:-}" ]; then echo "slurm_test: kept $T"; else rm -rf "$T"; fi
  echo "slurm_test: $( [ $status -eq 0 ] && echo ok || echo "failed (exit $status)" ) in $(elapsed) s"
  exit $status
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
fail() { echo "slurm_test: FAIL: $*" >&2; exit 1; }

local_slurm_start "$T/cluster" || fail "the local Slurm did not start"
echo "slurm_test: a Slurm node is idle after $(elapsed) s"

# Polls until every job given has ended (at most $2 s, and never past the test's deadline, well
# inside CTest's TIMEOUT, whose kill would leave the daemons behind): 0 if each ended in
# state $1.
DEADLINE=$(( $(date +%s) + ${SLURM_TEST_DEADLINE:-240} ))
job_state() { scontrol show job "$1" -o 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n 1 | cut -d= -f2; }
wait_jobs() {
  local want=$1 until=$(( $(date +%s) + $2 )) id s all
  shift 2
  [ "$until" -le "$DEADLINE" ] || until=$DEADLINE
  while :; do
    all=1
    for id in "$@"; do
      s=$(job_state "$id")
      case "$s" in COMPLETED|FAILED|CANCELLED|TIMEOUT|OUT_OF_MEMORY|NODE_FAIL|BOOT_FAIL|DEADLINE|PREEMPTED) ;; *) all=0 ;; esac
    done
    [ $all = 1 ] || [ "$(date +%s)" -ge "$until" ] && break
    sleep 0.25
  done
  for id in "$@"; do
    s=$(job_state "$id")
    [ "$s" = "$want" ] || { echo "slurm_test: job $id is ${s:-gone}, not $want" >&2; return 1; }
  done
}
show_logs() {
  squeue -t all -o '%.12i %.20j %.10T %r' >&2
  local f
  for f in $(find "$1" -name '*.log' | LC_ALL=C sort); do echo "--- $f" >&2; tail -n 8 "$f" >&2; done
}
# The single-process reference of a shot, and the farm's output against it: the same PNG bytes
# frame by frame, the same frames and header in manifest.json, no chunks/ left.
same_as_reference() {
  local dir=$1 ref=$2 f
  [ ! -e "$dir/chunks" ] || { echo "slurm_test: $dir/chunks is still there after the merge" >&2; return 1; }
  for f in "$ref"/frame_*.png; do
    cmp -s "$f" "$dir/$(basename "$f")" || { echo "slurm_test: $dir/$(basename "$f") differs from the reference" >&2; return 1; }
  done
  [ "$(cd "$dir" && ls frame_*.png)" = "$(cd "$ref" && ls frame_*.png)" ] ||
    { echo "slurm_test: $dir has other frames than the reference" >&2; return 1; }
  python3 - "$dir/manifest.json" "$ref/manifest.json" <<'EOF' || return 1
import json, sys
farm, ref = (json.load(open(p)) for p in sys.argv[1:])
if farm != ref:
    keys = sorted(k for k in set(farm) | set(ref) if farm.get(k) != ref.get(k))
    print("slurm_test: the merged manifest.json differs from the reference in", keys, file=sys.stderr)
    sys.exit(1)
EOF
}

# 1. Two shots through a batch file, in uneven chunks of 8 frames: 0:24 -> 8,8,8,1 and
# 100:130 -> 8,8,8,7.
OUT=$T/shots
SIZE=(--width 96 --height 54 --samples 1)
cat >"$T/two.batch" <<EOF
# the farm test's two shots
options: ${SIZE[*]}
$SRC/scenes/demo.yaml --frames 0:24
$SRC/scenes/bird.yaml --frames 100:130 --overlay paths,targets
EOF
GUIDESIM=$BIN bash "$SRC/scripts/farm-submit.sh" -o "$OUT" -c 8 -t 5 --video mp4 --batch "$T/two.batch" \
  >"$T/submit.txt" 2>&1 ||
  { cat "$T/submit.txt" >&2; fail "farm-submit failed"; }
cat "$T/submit.txt"
ids() { sed -n "s/^shot $1: .*$2=\([0-9][0-9]*\) .*/\1/p" "$T/submit.txt"; }
for name in demo bird; do
  [ -n "$(ids $name simulate)" ] && [ -n "$(ids $name render)" ] && [ -n "$(ids $name merge)" ] ||
    fail "no job ids printed for $name"
done
grep -q '^shot demo: .* tasks=0-3 frames=0:24 chunk=8 ' "$T/submit.txt" || fail "demo is not 4 tasks of frames 0:24"
grep -q '^shot bird: .* tasks=0-3 frames=100:130 chunk=8 ' "$T/submit.txt" || fail "bird is not 4 tasks of frames 100:130"
# Meanwhile, the references.
"$BIN" render "$SRC/scenes/demo.yaml" -o "$T/ref/demo" --frames 0:24 "${SIZE[@]}" -q >/dev/null &&
  "$BIN" render "$SRC/scenes/bird.yaml" -o "$T/ref/bird" --frames 100:130 "${SIZE[@]}" \
    --overlay paths,targets -q >/dev/null || fail "the reference renders failed"
wait_jobs COMPLETED 120 "$(ids demo merge)" "$(ids bird merge)" ||
  { show_logs "$OUT/logs"; fail "the two shots did not finish"; }
echo "slurm_test: two shots (2 simulate jobs, 8 render tasks, 2 merge jobs) done after $(elapsed) s"
for name in demo bird; do
  same_as_reference "$OUT/$name" "$T/ref/$name" || fail "$name: the farm's frames are not the reference's"
  ls "$OUT/logs/$name"/render_*_3.log >/dev/null 2>&1 || fail "no log of $name's task 3 in $OUT/logs/$name"
done
# The merge jobs' videos: every frame.
[ "$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
       -of csv=p=0 "$OUT/demo.mp4")" = 25 ] || fail "$OUT/demo.mp4 does not hold the 25 frames"
[ "$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
       -of csv=p=0 "$OUT/bird.mp4")" = 31 ] || fail "$OUT/bird.mp4 does not hold the 31 frames"
echo "slurm_test: the farm's frames and manifests are those of a single render"

# 2. A failing chunk, of a new submission of demo (its cache copied: the simulate job only
# continues it). A folder in place of frame 13: task 1 (frames 8:15) cannot write it.
OUT2=$T/again
mkdir -p "$OUT2/cache" "$OUT2/demo/frame_00013.png"
cp "$OUT/cache/demo.gscache" "$OUT2/cache/"
GUIDESIM=$BIN bash "$SRC/scripts/farm-submit.sh" -o "$OUT2" -c 8 "$SRC/scenes/demo.yaml" -- \
  --frames 0:24 "${SIZE[@]}" >"$T/submit.txt" 2>&1 || { cat "$T/submit.txt" >&2; fail "farm-submit failed (2)"; }
cat "$T/submit.txt"
render=$(ids demo render)
merge=$(ids demo merge)
wait_jobs CANCELLED 120 "$merge" || { show_logs "$OUT2/logs"; fail "the merge job was not cancelled"; }
for t in 0 2 3; do
  wait_jobs COMPLETED 30 "${render}_$t" || { show_logs "$OUT2/logs"; fail "task $t did not complete"; }
done
wait_jobs FAILED 30 "${render}_1" || { show_logs "$OUT2/logs"; fail "task 1 did not fail"; }
scontrol show job "$merge" -o | grep -q 'Reason=DependencyNeverSatisfied' ||
  fail "the cancelled merge job does not say DependencyNeverSatisfied"
squeue -t all -h -j "$render" -o '%i %t %r' >"$T/squeue.txt"
cat "$T/squeue.txt"
grep -qx "${render}_1 F NonZeroExitCode" "$T/squeue.txt" || fail "squeue does not show task 1 failed"
grep -q "frame_00013.png" "$OUT2/logs/demo/render_${render}_1.log" ||
  fail "task 1's log does not name the frame it could not write"
grep -q "ended with status 1" "$OUT2/logs/demo/render_${render}_1.log" || fail "task 1's log has no status"
echo "slurm_test: a failed chunk fails its task and cancels the merge job ($(elapsed) s)"
rmdir "$OUT2/demo/frame_00013.png"
GUIDESIM=$BIN bash "$SRC/scripts/farm-submit.sh" -o "$OUT2" --tasks 1 "$SRC/scenes/demo.yaml" -- \
  --frames 0:24 "${SIZE[@]}" >"$T/submit.txt" 2>&1 || { cat "$T/submit.txt" >&2; fail "farm-submit --tasks failed"; }
cat "$T/submit.txt"
grep -q '^shot demo: simulate=- .* tasks=1 frames=0:24 chunk=8 ' "$T/submit.txt" ||
  fail "--tasks 1 did not resubmit task 1 alone (chunks of 8, as recorded)"
wait_jobs COMPLETED 60 "$(ids demo merge)" || { show_logs "$OUT2/logs"; fail "the resubmitted task did not merge"; }
# It kept the 5 frames (8:12) it had finished before the folder stopped it.
grep -q "wrote 3 frames, kept 5 by --resume" "$OUT2/logs/demo/render_$(ids demo render)_1.log" ||
  fail "the resubmitted task did not keep the frames it had finished"
same_as_reference "$OUT2/demo" "$T/ref/demo" || fail "after --tasks, the frames are not the reference's"
echo "slurm_test: task 1 resubmitted alone with --tasks, and the shot merged ($(elapsed) s)"
