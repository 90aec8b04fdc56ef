#!/usr/bin/env bash
# Installs the Debian 12 packages guidesim needs to build, test and render.
# Non-interactive and idempotent: when everything is present it only checks and returns.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libfcl-dev libccd-dev libassimp-dev libosmesa6-dev libqhull-dev
  libyaml-cpp-dev libpng-dev libcli11-dev zlib1g-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev ffmpeg
  # render --compare's panel labels: FreeType and the DejaVu Sans font (found at run time).
  libfreetype-dev fonts-dejavu-core
  # The sanitized build and the fuzz targets (scripts/test.sh, scripts/fuzz.sh): clang 14 with
  # its sanitizer and libFuzzer runtimes, llvm-symbolizer (in llvm) for readable stacks, and
  # ccache to rebuild the three build folders fast.
  clang libclang-rt-14-dev llvm ccache
  # glTF export (guidesim export) and the real clients its tests check it with: tinygltf writes
  # it; Blender 3.4 imports it headless (tests/gltf); the report is looked at in a headless
  # Chromium (tests/report). Node.js runs the Khronos glTF validator (npm package, below).
  # Blender 3.4's glTF importer needs numpy, which Debian's blender package does not pull in.
  libtinygltf-dev blender python3-numpy chromium
  # The render farm's test (tests/farm): a single-node Slurm and its authentication daemon,
  # started by the test itself (no systemd), on localhost.
  slurm-wlm munge
)
# Node.js and npm: the machine's own when it has them (a newer Node.js may ship its own npm,
# which Debian's npm package would conflict with); else Debian's.
command -v node >/dev/null 2>&1 || PACKAGES+=(nodejs)
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -ne 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null 2>&1 || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    SUDO="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "install-deps: done" >&2
fi

# The Khronos glTF validator, at the version tests/gltf/package-lock.json pins, into
# tests/gltf/node_modules (not in git).
here=$(cd "$(dirname "$0")/.." && pwd)
if [ ! -f "$here/tests/gltf/node_modules/gltf-validator/package.json" ]; then
  echo "install-deps: installing the npm package gltf-validator (tests/gltf)" >&2
  (cd "$here/tests/gltf" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
fi
