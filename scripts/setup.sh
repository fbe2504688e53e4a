#!/usr/bin/env bash
# Install, idempotently, every Debian 12 package MultiMaterialMeshing needs to build, test and run.
# Run as root, or as a user with sudo. Packages already present are not reinstalled.
#   setup.sh [--fuzz]   --fuzz: also FUZZ_PACKAGES (below), for scripts/fuzz-libfuzzer.sh
set -euo pipefail

PACKAGES=(
  cmake g++ make ninja-build ccache
  libgtest-dev
  paraview-dev python3-paraview mpi-default-dev libdouble-conversion-dev
  xvfb xauth imagemagick time
  mricron-data
  tetgen gmsh
)
# Only for scripts/fuzz-libfuzzer.sh, which runs `setup.sh --fuzz`: clang and its libFuzzer and
# sanitizer runtimes.
FUZZ_PACKAGES=(clang libclang-rt-14-dev)
if [ "${1:-}" = "--fuzz" ]; then
  PACKAGES+=("${FUZZ_PACKAGES[@]}")
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null 2>&1 || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
