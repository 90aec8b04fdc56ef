#!/usr/bin/env bash
# Installs the Debian 12 packages guidesim needs to build, test and render.
# Non-interactive and idempotent: when everything is present it only checks and returns.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libfcl-dev libccd-dev libassimp-dev libosmesa6-dev libqhull-dev
  libyaml-cpp-dev libpng-dev libcli11-dev zlib1g-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev ffmpeg
  # The sanitized build and the fuzz targets (scripts/test.sh, scripts/fuzz.sh): clang 14 with
  # its sanitizer and libFuzzer runtimes, llvm-symbolizer (in llvm) for readable stacks, and
  # ccache to rebuild the three build folders fast.
  clang libclang-rt-14-dev llvm ccache
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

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
