#!/usr/bin/env bash
# Installs the dependencies, builds guidesim (Release) and renders the demo scene into
# out/demo. Prints where the frames are.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j "$(nproc)" --target guidesim
SCENE=${1:-scenes/demo.yaml}
"$BUILD_DIR/app/guidesim" render "$SCENE" -o out/demo
echo "frames: $(pwd)/out/demo/frame_*.png"
