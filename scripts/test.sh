#!/usr/bin/env bash
# Installs the dependencies, builds guidesim (Release, warnings as errors) and runs the whole
# CTest suite. Its exit status is the suite's result.
#   scripts/test.sh            everything
#   scripts/test.sh -R scene   only the tests matching a CTest regex (extra args go to ctest)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGUIDESIM_WERROR=ON >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" "$@"
