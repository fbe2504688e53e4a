#!/usr/bin/env bash
# The GoogleTest suites under AddressSanitizer + UndefinedBehaviorSanitizer: a separate build
# (${BUILD_DIR:-build-asan}) configured with -DMM_SANITIZE=ON (the top-level option: ASan +
# UBSan, UB fatal), no ParaView plugin and no Python wrapping (both would load the instrumented
# library into uninstrumented ParaView / Python processes), then ctest on the gtest suites.
# Excluded, for time (each takes 5 to 80 minutes under ASan): the atlas cases (Brodmann, AAL)
# and the exhaustive 3- and 4-label cube enumerations of TestVoxelCures (6561 and 65536 cubes;
# the 2-label one runs); the Release run of scripts/test.sh covers them.
#   scripts/test-sanitizers.sh        env: BUILD_DIR, JOBS (2), KEEP=1 (reuse the build folder)
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build-asan}
JOBS=${JOBS:-2}
# LeakSanitizer stays on: these python-less VTK executables report no leak at exit (checked
# with ParaView 5.11's VTK of Debian 12). Should a VTK update bring exit-time leaks of its
# singletons, run with ASAN_OPTIONS=detect_leaks=0.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
if [ "${KEEP:-0}" != 1 ]; then
  rm -rf "$BUILD_DIR"
fi
GEN=()
command -v ninja > /dev/null 2>&1 && GEN=(-G Ninja)
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD_DIR" "${GEN[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMM_SANITIZE=ON \
    -DMM_BUILD_PLUGIN=OFF -DMM_BUILD_PYTHON=OFF
fi
# The gtest suites, mmphantom (its read test) and nothing else: no benchmarks, no mmmesh.
TARGETS=(TestPhantoms TestVoxelCures TestCureFilters TestPartition TestFlow TestBadInput
  TestChainFuzz TestDeterminism TestMeshChecks TestImplicitFairing TestFlowEndPhase TestIO
  TestMultiMaterialMesh TestParallel
  TestPieces TestLabelTable mmphantom)
cmake --build "$BUILD_DIR" -j "$JOBS" --target "${TARGETS[@]}"
cd "$BUILD_DIR"
# The gtest cases (named Suite.Case.Test, 300 s each at most) and the phantom file round trip.
ctest --output-on-failure -j "$JOBS" \
  -R '^(Test[A-Za-z]+\.|mmphantom\.)' -E '(Brodmann|AAL|Atlas|AllCubesThreeLabels|AllCubesFourLabels)'
