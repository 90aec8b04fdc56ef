#!/usr/bin/env bash
# scripts/farm-submit.sh without a cluster: --dry-run's sbatch lines (absolute paths, the
# chunks, the dependencies, the options where they belong), the scenes checked before anything
# is submitted, the refusals, --tasks, and no sbatch. Usage: farm_submit_test.sh SOURCE_DIR
# GUIDESIM_BINARY
set -uo pipefail
SRC=$1
BIN=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "farm_submit_test: FAIL: $*" >&2; [ -f "$T/work/log.txt" ] && cat "$T/work/log.txt" >&2; exit 1; }
mkdir -p "$T/work/shots" "$T/bin" "$T/nobin"
cp "$SRC/tests/app/data/small.yaml" "$T/work/shots/a.yaml"   # 6 frames, 0:5
cp "$SRC/tests/app/data/rest.yaml" "$T/work/shots/b.yaml"
cp "$SRC/tests/app/data/bad.yaml" "$T/work/shots/bad.yaml"
ln -s "$BIN" "$T/bin/guidesim"
cd "$T/work" || exit 1
# No Slurm on this PATH: --dry-run needs none.
run() { env -u GUIDESIM -u OUT_ROOT PATH="$T/bin:/usr/bin:/bin" bash "$SRC/scripts/farm-submit.sh" "$@" >log.txt 2>&1; }
has() { grep -qF -- "$1" log.txt || fail "no '$1' in the output"; }

printf '%s\n' 'options: --width 32 --height 32' '../shots/a.yaml --frames 1: --force   # 1:5' \
  >shots.batch
mkdir -p batches && mv shots.batch batches/
run --dry-run -o farm -c 2 -p gpu -t 10 --mem 2G --sbatch '--qos=low --nice=5' --video mp4 \
  --batch batches/shots.batch shots/b.yaml -- --samples 1 || fail "the dry run failed"
W=$T/work
has "farm-submit: using $T/bin/guidesim (from PATH)"
has "sbatch --parsable --job-name=sim-shots_a --output=$W/farm/logs/shots_a/simulate_%j.log --chdir=$W/farm --partition=gpu --time=10 --mem=2G --qos=low --nice=5 $SRC/scripts/farm-job.sh simulate $T/bin/guidesim $W/shots/a.yaml $W/farm/cache/shots_a.gscache"
# frames 1:5 in chunks of 2: tasks 0-2 (1:2, 3:4, 5:5); the render options, --force to both.
has "sbatch --parsable --job-name=render-shots_a --array=0-2 --dependency=afterok:<SIM_ID:shots_a> --kill-on-invalid-dep=yes --output=$W/farm/logs/shots_a/render_%A_%a.log"
has "farm-job.sh render $T/bin/guidesim $W/shots/a.yaml $W/farm/cache/shots_a.gscache $W/farm/shots_a 1 5 2 --width 32 --height 32 --force --samples 1"
has "sbatch --parsable --job-name=merge-shots_a --dependency=afterok:<RENDER_ID:shots_a> --kill-on-invalid-dep=yes"
has "farm-job.sh merge $T/bin/guidesim $W/shots/a.yaml $W/farm/shots_a 1 5 --force --video $W/farm/shots_a.mp4"
has "shot shots_a: simulate=<SIM_ID:shots_a> render=<RENDER_ID:shots_a> merge=<MERGE_ID:shots_a> tasks=0-2 frames=1:5 chunk=2 out=$W/farm/shots_a logs=$W/farm/logs/shots_a"
grep -q "^shot shots_b: .* frames=0:.* chunk=2 " log.txt || fail "no line for shots_b"
has "farm-submit: dry run: 2 shots, nothing submitted"
[ ! -e farm ] || fail "the dry run wrote $W/farm"

# A bad scene: exit 2, its errors shown, nothing submitted (sbatch would not even be looked for).
run --dry-run -o farm shots/a.yaml shots/bad.yaml
[ $? -eq 2 ] || fail "a bad scene did not fail with status 2"
has "farm-submit: shots/bad.yaml is not a valid scene (guidesim check: exit 2):"
grep -q "^  .*bad.yaml:5:.*: error: " log.txt || fail "the scene's error is not shown"
has "farm-submit: nothing submitted"

# Refusals: the farm's own folders and chunks; frames outside the shot; --tasks of a task that
# does not exist, or for two shots.
run --dry-run shots/a.yaml -- -o elsewhere
[ $? -eq 2 ] && grep -qF -- "-o is not for the farm" log.txt || fail "-o in the render options was not refused"
run --dry-run shots/a.yaml -- --video x.mp4
[ $? -eq 2 ] && grep -qF -- "--video goes to farm-submit" log.txt || fail "--video in the render options was not refused"
run --dry-run shots/a.yaml -- --frames 3:9
[ $? -eq 2 ] && grep -qF -- "--frames 3:9 is outside the scene's frames 0:5" log.txt || fail "frames outside were not refused"
run --dry-run -c 2 --tasks 3 shots/a.yaml
[ $? -eq 2 ] && grep -qF -- "--tasks: no task 3: frames 0:5 in chunks of 2 are tasks 0-2" log.txt ||
  fail "a task that does not exist was not refused"
run --dry-run --tasks 0 shots/a.yaml shots/b.yaml
[ $? -eq 2 ] && grep -qF -- "--tasks resubmits tasks of one shot" log.txt || fail "--tasks of two shots was not refused"
run --dry-run --chunk 0 shots/a.yaml
[ $? -eq 2 ] || fail "--chunk 0 was not refused"

# --tasks: no simulate job, the array of those tasks only, a new merge job.
run --dry-run -c 2 --tasks 0,2 shots/a.yaml || fail "--tasks failed"
grep -q "job-name=sim-" log.txt && fail "--tasks submitted a simulate job"
has "--array=0\\,2 --output="
has "shot shots_a: simulate=- render=<RENDER_ID:shots_a> merge=<MERGE_ID:shots_a> tasks=0,2 frames=0:5 chunk=2"

# Without --dry-run and without sbatch (a PATH of /usr/bin's and /bin's programs but Slurm's):
# a clear error, nothing written.
mkdir -p "$T/noslurm"
for d in /usr/bin /bin; do
  find "$d"/ -maxdepth 1 ! -type d ! -name sbatch ! -name scancel -print0 | xargs -0 ln -sf -t "$T/noslurm"
done
env -u GUIDESIM -u OUT_ROOT PATH="$T/bin:$T/noslurm" bash "$SRC/scripts/farm-submit.sh" -o farm shots/a.yaml >log.txt 2>&1
[ $? -eq 1 ] && grep -qF "farm-submit: no sbatch on PATH" log.txt || fail "no message for a missing sbatch"
[ ! -e farm ] || fail "wrote $W/farm without sbatch"
# An sbatch that takes the first job and refuses the second: the shot's queued job is
# cancelled, exit 1 with sbatch's message.
mkdir -p "$T/fake"
cat >"$T/fake/sbatch" <<EOF
#!/bin/bash
n=\$(cat "$T/fake/count" 2>/dev/null || echo 0); echo \$((n + 1)) >"$T/fake/count"
[ "\$n" = 0 ] && { echo "101;cluster"; exit 0; }
echo "sbatch: error: Batch job submission failed: Invalid partition name specified" >&2; exit 1
EOF
printf '#!/bin/bash\necho "$*" >>"%s/fake/cancelled"\n' "$T" >"$T/fake/scancel"
chmod +x "$T/fake/sbatch" "$T/fake/scancel"
env -u GUIDESIM -u OUT_ROOT PATH="$T/bin:$T/fake:$T/noslurm" bash "$SRC/scripts/farm-submit.sh" -o farm shots/a.yaml >log.txt 2>&1
[ $? -eq 1 ] || fail "a refused sbatch did not fail with status 1"
has "farm-submit: sbatch failed (exit 1): sbatch: error: Batch job submission failed: Invalid partition name specified"
has "farm-submit: shots_a: cancelled its jobs 101"
[ "$(cat "$T/fake/cancelled")" = 101 ] || fail "the simulate job 101 was not cancelled"

# No guidesim anywhere.
env -u GUIDESIM PATH=/usr/bin:/bin bash -c "cp -r '$SRC/scripts' '$T/s' && bash '$T/s/farm-submit.sh' --dry-run shots/a.yaml" >log.txt 2>&1
[ $? -eq 1 ] && grep -qF "farm-submit: no guidesim: put it on PATH, set GUIDESIM=/path/to/guidesim" log.txt ||
  fail "no message for a missing guidesim"
echo "farm_submit_test: ok"
