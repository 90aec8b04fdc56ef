#!/usr/bin/env bash
# Runs the libFuzzer targets of tests/fuzz for a given time each, from the seed corpus.
#   scripts/fuzz.sh [SECONDS] [TARGET...]   default: 60 s, every target (fuzz_scene fuzz_mesh fuzz_cache)
#   scripts/fuzz.sh --replay [TARGET...]    only replay the saved findings (see below)
# First it replays every input saved under tests/fuzz/findings/TARGET/ (each a past finding,
# kept as a regression input: it must pass now), then it fuzzes.
# Builds $FUZZ_BUILD_DIR (default build-fuzz: clang, -DGUIDESIM_FUZZ=ON) when needed, copies
# the seeds (tests/fuzz/make-corpus.sh) to $FUZZ_BUILD_DIR/fuzz/<target>/corpus (a fresh copy
# each run; FUZZ_KEEP_CORPUS=1 keeps the grown corpus of the last run) and runs each target
# in libFuzzer's fork mode, which goes on after a crash, a timeout or an out-of-memory, so one
# run reports them all. Findings are saved in $FUZZ_BUILD_DIR/fuzz/<target>/findings/.
# Prints per target: executions, coverage (cov, ft), corpus size and findings (with the
# sanitizer's one-line summary of each distinct one). Exit status: 0 when no target found
# anything that happens again when its input is run alone, 1 otherwise (2: usage or build
# failure).
# Environment: FUZZ_JOBS=N runs N targets at once (default 1), FUZZ_BUILD_DIR, FUZZ_KEEP_CORPUS,
# FUZZ_BUILD=0 (run the targets as built, without rebuilding).
# Bounds per input (also in CI): 2 GB of RSS, 10 s, 64 KiB of input.
set -uo pipefail
cd "$(dirname "$0")/.." || exit 2
ROOT=$PWD
REPLAY_ONLY=0
if [ "${1:-}" = "--replay" ]; then REPLAY_ONLY=1; shift; set -- 0 "$@"; fi
SECONDS_EACH=${1:-60}
[ $# -gt 0 ] && shift
case $SECONDS_EACH in ''|*[!0-9]*) echo "usage: scripts/fuzz.sh [SECONDS] [TARGET...]" >&2; exit 2;; esac
ALL_TARGETS=(fuzz_scene fuzz_mesh fuzz_cache)
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=("${ALL_TARGETS[@]}")
for t in "${TARGETS[@]}"; do
  case " ${ALL_TARGETS[*]} " in *" $t "*) ;; *) echo "fuzz: unknown target '$t' (${ALL_TARGETS[*]})" >&2; exit 2;; esac
done
BUILD_DIR=${FUZZ_BUILD_DIR:-build-fuzz}
JOBS=${FUZZ_JOBS:-1}

if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  launcher=()
  command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" \
    -DCMAKE_CXX_COMPILER=clang++ -DGUIDESIM_FUZZ=ON -DGUIDESIM_TESTS=OFF -DGUIDESIM_BENCHMARKS=OFF \
    -DGUIDESIM_WERROR=ON "${launcher[@]}" >/dev/null || { echo "fuzz: cmake failed" >&2; exit 2; }
fi
if [ "${FUZZ_BUILD:-1}" != 0 ]; then
  cmake --build "$BUILD_DIR" -j "${JOBS_BUILD:-$(nproc)}" --target "${TARGETS[@]}" >"$BUILD_DIR/fuzz-build.log" 2>&1 \
    || { tail -30 "$BUILD_DIR/fuzz-build.log" >&2; echo "fuzz: build failed (cmake --build $BUILD_DIR --target ${TARGETS[*]})" >&2; exit 2; }
fi

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/tests/lsan.supp:print_suppressions=0}

# The sanitizer's one-line summary of running TARGET on FILE once (empty if it passes).
summary_of() {
  local out status tmp="$ROOT/$BUILD_DIR/fuzz/replay-tmp"
  mkdir -p "$tmp"
  out=$(TMPDIR=$tmp timeout 60 "$ROOT/$BUILD_DIR/tests/fuzz/$1" -rss_limit_mb=2048 -malloc_limit_mb=2048 \
    -timeout=10 "$2" 2>&1)
  status=$?
  [ $status -eq 0 ] && return 0
  out=$(grep -m1 -E '^SUMMARY: ' <<<"$out" | cut -c1-200)
  echo "${out:-"(exit status $status, no sanitizer summary)"}"
}

# Replay: every input saved under tests/fuzz/findings/TARGET/ (the regression inputs of
# the findings) must now pass.
replay_failed=0
for t in "${TARGETS[@]}"; do
  for f in tests/fuzz/findings/"$t"/*; do
    [ -f "$f" ] || continue
    s=$(summary_of "$t" "$f")
    if [ -n "$s" ]; then echo "fuzz: replay FAILS $f: $s"; replay_failed=1; else echo "fuzz: replay ok    $f"; fi
  done
done
[ $REPLAY_ONLY -eq 1 ] && exit $replay_failed

WORK="$ROOT/$BUILD_DIR/fuzz"
rm -rf "$WORK/seeds" && tests/fuzz/make-corpus.sh "$WORK/seeds" 2>/dev/null || { echo "fuzz: seed corpus failed" >&2; exit 2; }
max_len() { case $1 in fuzz_scene) echo 65536;; fuzz_mesh) echo 65536;; fuzz_cache) echo 131072;; esac; }
dict() { case $1 in fuzz_scene) echo tests/fuzz/scene.dict;; fuzz_mesh) echo tests/fuzz/mesh.dict;; fuzz_cache) echo tests/fuzz/cache.dict;; esac; }

run_one() {
  local t=$1 dir="$WORK/$1"
  mkdir -p "$dir"
  if [ "${FUZZ_KEEP_CORPUS:-0}" != 1 ]; then rm -rf "$dir/corpus" "$dir/findings"; fi
  # Temporary files (fuzz_mesh's, libFuzzer's) stay in the build folder, even after a kill.
  rm -rf "$dir/tmp"; mkdir -p "$dir/corpus" "$dir/findings" "$dir/tmp"
  cp -n "$WORK/seeds/$t"/* "$dir/corpus/" 2>/dev/null
  # -fork=1: one child at a time, restarted after each finding; the parent merges the corpus.
  (cd "$dir" && TMPDIR="$dir/tmp" "$ROOT/$BUILD_DIR/tests/fuzz/$t" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 \
     -ignore_ooms=1 -max_total_time="$SECONDS_EACH" -rss_limit_mb=2048 -malloc_limit_mb=2048 \
     -timeout=10 -max_len="$(max_len "$t")" -dict="$ROOT/$(dict "$t")" -artifact_prefix=findings/ \
     -print_final_stats=1 -print_funcs=0 corpus >log.txt 2>&1)
  echo $? >"$dir/status"
}

pids=()
for t in "${TARGETS[@]}"; do
  echo "fuzz: $t for ${SECONDS_EACH} s ($BUILD_DIR/fuzz/$t/log.txt)"
  run_one "$t" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$JOBS" ]; then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
wait

failed=$replay_failed
for t in "${TARGETS[@]}"; do
  dir="$WORK/$t"
  last=$(grep -E '^#[0-9]+: cov: ' "$dir/log.txt" | tail -1)
  execs=$(sed -nE 's/^#([0-9]+): .*/\1/p' <<<"$last")
  cov=$(sed -nE 's/.* cov: ([0-9]+) .*/\1/p' <<<"$last")
  ft=$(sed -nE 's/.* ft: ([0-9]+) .*/\1/p' <<<"$last")
  corp=$(sed -nE 's/.* corp: ([0-9]+) .*/\1/p' <<<"$last")
  mapfile -t found < <(find "$dir/findings" -type f | sort)
  printf 'fuzz: %-10s execs=%s cov=%s ft=%s corpus=%s findings=%d (libFuzzer exit %s)\n' \
    "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "${#found[@]}" "$(cat "$dir/status")"
  if [ -z "$last" ]; then
    echo "fuzz: $t did not run; the end of its log:" >&2; tail -20 "$dir/log.txt" >&2; failed=1
  fi
  [ ${#found[@]} -eq 0 ] && continue
  # One line per distinct finding: re-run each input alone and keep the sanitizer's summary.
  # Only a finding that happens again when its input runs alone fails the run: a time-out or
  # an out-of-memory of the fork-mode child on a loaded machine (its memory is the sum of many
  # inputs) that does not come back is listed, not counted.
  declare -A seen=()
  shown=0
  for f in "${found[@]}"; do
    summary=$(summary_of "$t" "$f")
    if [ -n "$summary" ]; then
      failed=1
    else
      summary="(did not happen again when run alone: $(basename "$f" | cut -d- -f1); not counted)"
    fi
    [ -n "${seen[$summary]:-}" ] && continue
    seen[$summary]=1; shown=$((shown + 1))
    [ $shown -le 8 ] && echo "    ${f#"$ROOT"/}: $summary"
  done
  [ $shown -gt 8 ] && echo "    ... (${#found[@]} inputs in $dir/findings)"
  unset seen
done
exit $failed
