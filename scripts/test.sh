#!/usr/bin/env bash
# README command 2: install what is missing, build from a clean folder, run ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build-ci}
rm -rf "$BUILD_DIR"
BUILD_DIR="$BUILD_DIR" ./scripts/build.sh
cd "$BUILD_DIR"
ctest --output-on-failure -j "${JOBS:-2}" --timeout 1500
