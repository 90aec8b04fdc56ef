#!/usr/bin/env bash
# scripts/render-all.sh, run from another folder: scene paths and the output root are relative
# to where it runs, it finds guidesim on PATH (and says so), builds nothing, and writes nothing
# outside the output root. Usage: render_all_test.sh SOURCE_DIR GUIDESIM_BINARY
set -uo pipefail
SRC=$1
BIN=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "render_all_test: FAIL: $*" >&2; [ -f "$T/work/log.txt" ] && cat "$T/work/log.txt" >&2; exit 1; }
mkdir -p "$T/work/shots" "$T/bin"
cp "$SRC/tests/app/data/small.yaml" "$T/work/shots/a.yaml"
cp "$SRC/tests/app/data/rest.yaml" "$T/work/shots/b.yaml"
cp "$SRC/tests/app/data/bad.yaml" "$T/work/shots/bad.yaml"
ln -s "$BIN" "$T/bin/guidesim"
cd "$T/work"
run() { env -u GUIDESIM -u OUT_ROOT PATH="$T/bin:$PATH" bash "$SRC/scripts/render-all.sh" "$@" >log.txt 2>&1; }

run -j 2 -o renders shots/a.yaml shots/b.yaml -- --width 32 --height 32 --samples 1 ||
  fail "two good scenes failed"
grep -qxF "render-all: using $T/bin/guidesim (from PATH)" log.txt || fail "does not say which guidesim"
grep -qxF "ok      shots/a.yaml -> renders/shots_a" log.txt || fail "no ok line for shots/a.yaml"
grep -q "^render-all: 2/2 scenes rendered, 0 failed" log.txt || fail "no summary"
[ -f renders/shots_a/frame_00005.png ] && [ -f renders/shots_b/manifest.json ] &&
  [ -f renders/logs/shots_a.log ] || fail "missing outputs under renders/"
# Nothing outside renders/ but the inputs and this test's log.
outside=$(cd "$T" && find . -path ./work/renders -prune -o -print | LC_ALL=C sort | tr '\n' ' ')
expected=". ./bin ./bin/guidesim ./work ./work/log.txt ./work/shots ./work/shots/a.yaml ./work/shots/b.yaml ./work/shots/bad.yaml "
[ "$outside" = "$expected" ] || fail "wrote outside the output root: $outside"
# Nor in the repository (the old script wrote out/ there, whatever -o said).
[ ! -e "$SRC/out/shots_a" ] && [ ! -e "$SRC/out/logs/shots_a.log" ] || fail "wrote into $SRC/out"

# A failing scene: exit 1, and the error is shown, not only the log's name.
run -o renders shots/a.yaml shots/bad.yaml -- --width 32 --height 32 --samples 1
[ $? -eq 1 ] || fail "a bad scene did not fail with status 1"
grep -qxF "FAILED  shots/bad.yaml (exit 2; log: renders/logs/shots_bad.log)" log.txt ||
  fail "no FAILED line for shots/bad.yaml"
grep -q "^          .*bad.yaml:5:.*: error: " log.txt || fail "the scene's error is not shown"
grep -q "^render-all: 1/2 scenes rendered, 1 failed" log.txt || fail "no summary of the failure"

# Two scenes that would share one output folder: refused up front (usage, status 2).
mkdir -p x y/x
cp shots/a.yaml x/a.yaml
cp shots/a.yaml y/x/a.yaml
run -o renders x/a.yaml y/x/a.yaml
[ $? -eq 2 ] || fail "two scenes for one folder were not refused"
grep -qF "'x/a.yaml' and 'y/x/a.yaml' would both render into renders/x_a" log.txt ||
  fail "no message for the shared folder"
[ ! -e renders/x_a ] || fail "rendered despite the clash"

# A batch file: scenes relative to its folder, its options, each scene's own, and the command
# line's options after -- replacing those of the same name.
mkdir -p batches
printf '%s\n' '# two shots' 'options: --width 32 --height 32 --samples 1' \
  '../shots/a.yaml --height 24   # its own' '../shots/b.yaml' >batches/two.batch
run -o batched --batch batches/two.batch -- --width 16 || fail "the batch failed"
grep -qxF "ok      shots/a.yaml -> batched/shots_a" log.txt || fail "no ok line for the batch's a.yaml"
grep -q '"width": 16,' batched/shots_a/manifest.json && grep -q '"height": 24,' batched/shots_a/manifest.json &&
  grep -q '"width": 16,' batched/shots_b/manifest.json && grep -q '"height": 32,' batched/shots_b/manifest.json ||
  fail "the batch's options were not applied"
printf '%s\n' 'options: --width 32' '--height 32 ../shots/a.yaml' >batches/bad.batch
run -o batched --batch batches/bad.batch
[ $? -eq 2 ] || fail "a bad batch line was not refused"
grep -qF "batches/bad.batch:2: expected a scene or 'options:', got '--height'" log.txt ||
  fail "no message for the bad batch line"

# No guidesim anywhere: a clear error, no build.
env -u GUIDESIM PATH=/usr/bin:/bin bash -c "cd '$T/work' && cp -r '$SRC/scripts' '$T/s' && bash '$T/s/render-all.sh' -o r2 shots/a.yaml" >log.txt 2>&1
[ $? -eq 1 ] || fail "no binary: status is not 1"
grep -qF "render-all: no guidesim: put it on PATH, set GUIDESIM=/path/to/guidesim, or pass --build" log.txt ||
  fail "no message for a missing guidesim"
echo "render_all_test: ok"
