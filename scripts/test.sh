#!/usr/bin/env bash
# Installs the dependencies, then runs three stages; its exit status is 0 only if all pass:
#   1. Release build (GCC, warnings as errors) in $BUILD_DIR (default build), the whole CTest suite,
#      with the real clients' checks of what guidesim writes (label "client": the Khronos glTF
#      validator and Blender 3.4 on every shipped scene's export, -DGUIDESIM_BLENDER_FULL=ON;
#      Chromium on the report; a real single-node Slurm running the render farm, tests/farm,
#      which needs root);
#   2. sanitized build (clang, ASan + UBSan, -DGUIDESIM_SANITIZE=ON) in $ASAN_BUILD_DIR
#      (default build-asan), the whole suite again but the "client" tests (they check the files,
#      which stage 1 did, and take minutes), the guidesim binary the tests run included; the
#      libFuzzer targets are built there too (-DGUIDESIM_FUZZ=ON: libFuzzer with ASan + UBSan,
#      lib/ compiled once for both);
#   3. each libFuzzer target for $FUZZ_SECONDS (default 60) from the seed corpus, the three at
#      once (scripts/fuzz.sh, the targets of stage 2; with SANITIZE=0 it builds its own folder,
#      build-fuzz, and runs $JOBS at a time).
# Each stage prints its time when it ends, and the last line the time of every stage.
#   scripts/test.sh            everything (CI: bash .ci/run)
#   scripts/test.sh -R scene   only the tests matching a CTest regex, in stages 1 and 2 (extra
#                              args go to ctest)
#   SANITIZE=0 FUZZ_SECONDS=0 scripts/test.sh -R scene    a quick run: stage 1 only
# Environment: SANITIZE=0 skips stage 2, FUZZ_SECONDS=0 skips stage 3, JOBS=N (default: nproc).
# Stage 2 exports ASAN_OPTIONS, UBSAN_OPTIONS and LSAN_OPTIONS (suppressions: tests/lsan.supp);
# to run the sanitized suite by hand, export the same (see sanitizer_env below).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
ASAN_BUILD_DIR=${ASAN_BUILD_DIR:-build-asan}
JOBS=${JOBS:-$(nproc)}
SANITIZE=${SANITIZE:-1}
FUZZ_SECONDS=${FUZZ_SECONDS:-60}
launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# Stage times: "== test.sh: <stage> (clock)" when one starts; its time when it ends.
T0=$(date +%s)
T_STAGE=$T0
CURRENT=""
TIMES=()
end_stage() {
  [ -n "$CURRENT" ] || return 0
  local now; now=$(date +%s)
  echo "== test.sh: $CURRENT took $(( (now - T_STAGE) / 60 ))m$(( (now - T_STAGE) % 60 ))s"
  TIMES+=("$CURRENT $(( (now - T_STAGE) / 60 ))m$(( (now - T_STAGE) % 60 ))s")
  T_STAGE=$now
}
stage() { end_stage; CURRENT=${1%% *}; echo "== test.sh: $* ($(date -u +%H:%M:%S))"; }

stage "deps scripts/install-deps.sh"
scripts/install-deps.sh
stage "1/3-build Release build ($BUILD_DIR)"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGUIDESIM_WERROR=ON \
  -DGUIDESIM_BLENDER_FULL=ON "${launcher[@]}" >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"
stage "1/3-suite Release suite"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" "$@"

sanitizer_env() {
  export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp:print_suppressions=0
}

if [ "$SANITIZE" != 0 ]; then
  stage "2/3-build sanitized build ($ASAN_BUILD_DIR: clang, ASan + UBSan, the fuzz targets too)"
  # -O2 without asserts, like the Release build (so the same tests apply), and -g1 for stacks.
  # Benchmarks off: they measure speed, which a sanitized build does not tell.
  cmake -S . -B "$ASAN_BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -DCMAKE_CXX_COMPILER=clang++ \
    -DGUIDESIM_SANITIZE=ON -DGUIDESIM_FUZZ=ON -DGUIDESIM_BENCHMARKS=OFF -DGUIDESIM_WERROR=ON \
    "${launcher[@]}" >/dev/null
  cmake --build "$ASAN_BUILD_DIR" -j "$JOBS"
  stage "2/3-suite sanitized suite"
  (sanitizer_env && ctest --test-dir "$ASAN_BUILD_DIR" --output-on-failure -j "$JOBS" -LE client "$@")
fi

if [ "$FUZZ_SECONDS" != 0 ]; then
  stage "3/3-fuzz fuzzing, ${FUZZ_SECONDS} s per target"
  if [ "$SANITIZE" != 0 ]; then
    # The targets stage 2 built, beside the sanitized tests; the three at once (on 2 cores each
    # has about 2/3 of one for its time).
    FUZZ_BUILD_DIR=$ASAN_BUILD_DIR FUZZ_BUILD=0 FUZZ_JOBS=3 scripts/fuzz.sh "$FUZZ_SECONDS"
  else
    FUZZ_JOBS=$JOBS JOBS_BUILD=$JOBS scripts/fuzz.sh "$FUZZ_SECONDS"
  fi
fi
end_stage
echo "== test.sh: all stages passed in $(( ($(date +%s) - T0) / 60 ))m$(( ($(date +%s) - T0) % 60 ))s: ${TIMES[*]/%/;}"
