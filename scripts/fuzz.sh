#!/usr/bin/env bash
# The long property test of the whole chain (Testing/Cxx/TestChainFuzz.cxx): COUNT random label
# volumes (default 10000) through vtkNonManifoldCure -> vtkMultiMaterialPartition ->
# vtkConstrainedGeometricFlow, every invariant checked after every stage (no label vanishes; on
# every 4th volume the outputs are written to a fresh folder, an unwritable path and, as root, a
# small full tmpfs: all or nothing). Prints the volumes
# tried, the volumes with violations and the invariant violations (in all and per invariant);
# exit 1 when there is any violation.
#   scripts/fuzz.sh [COUNT]     env: BUILD_DIR (build), JOBS (2 shards), BUILD_JOBS (JOBS),
#                               FIRST (seed 1),
#                               MM_FUZZ_DUMP=DIR (write violating volumes as DIR/fuzz-SEED.vti)
# Reproduce one volume: MM_FUZZ_FIRST=SEED MM_FUZZ_COUNT=1 $BUILD_DIR/bin/TestChainFuzz
# Each violating volume is listed in $BUILD_DIR/fuzz-violations.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
COUNT=${1:-10000}
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-2}
FIRST=${FIRST:-1}
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  GEN=()
  command -v ninja > /dev/null 2>&1 && GEN=(-G Ninja)
  cmake -S . -B "$BUILD_DIR" "${GEN[@]}" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$BUILD_DIR" --target TestChainFuzz -j "${BUILD_JOBS:-$JOBS}" > /dev/null
EXE="$BUILD_DIR/bin/TestChainFuzz"
LOGS=$(mktemp -d)
trap 'for m in "$LOGS"/full*; do umount "$m" 2> /dev/null; done; rm -rf "$LOGS"' EXIT
start=$(date +%s)
pids=()
for ((s = 0; s < JOBS; s++)); do
  lo=$((FIRST + COUNT * s / JOBS))
  hi=$((FIRST + COUNT * (s + 1) / JOBS))
  [ $hi -gt $lo ] || continue
  # Writing on a full disk: a small tmpfs per shard when this runs as root (else skipped).
  full=""
  mkdir -p "$LOGS/full$s"
  if mount -t tmpfs -o size=48k tmpfs "$LOGS/full$s" 2> /dev/null; then full="$LOGS/full$s"; fi
  MM_FUZZ_FULL_DIR=$full MM_FUZZ_VERBOSE=1 MM_FUZZ_FIRST=$lo MM_FUZZ_COUNT=$((hi - lo)) \
    "$EXE" --gtest_filter=ChainFuzz.RandomVolumes > "$LOGS/shard$s.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p" || true; done
for f in "$LOGS"/shard*.log; do # a shard without its summary died: name the volume it was on
  if ! grep -q '^fuzz: [0-9]* volumes tried' "$f"; then
    echo "fuzz: a shard died on $(grep '^fuzz: running seed' "$f" | tail -1 | cut -d' ' -f3-):"
    tail -5 "$f"
  fi
done
# Every violating volume, one line each, in $BUILD_DIR/fuzz-violations.txt; the reproducers of
# the first ones; then the sums over the shards.
grep -h '^fuzz: violating seed' "$LOGS"/shard*.log | sort -t' ' -k4n > "$BUILD_DIR/fuzz-violations.txt" || true
echo "fuzz: $(wc -l < "$BUILD_DIR/fuzz-violations.txt") violating volumes listed in $BUILD_DIR/fuzz-violations.txt"
grep -h -E '^(seed [0-9]+:|    (cure|partition|flow): )' "$LOGS"/shard*.log | head -60 || true
awk -v secs=$(($(date +%s) - start)) -v jobs=${#pids[@]} '
  /^fuzz: [0-9]+ volumes tried/ { tried += $2; bad += $5; viol += $9; shards++ }
  /^fuzz: writes checked:/ { wok += $4; wbad += $6; wfull += $10 }
  /^fuzz:   [a-z]/ { cat[$2] += $3; vols[$2] += $6 }
  END {
    for (c in cat) printf "fuzz:   %-28s %8d violations in %6d volumes\n", c, cat[c], vols[c]
    printf "fuzz: writes checked: %d written, %d refused (unwritable path), %d refused (full disk)\n", wok, wbad, wfull
    printf "fuzz: %d volumes tried, %d volumes with violations, %d invariant violations (%d s, %d shards)\n", tried, bad, viol, secs, shards
    if (shards < jobs) printf "fuzz: %d of %d shards died (see above)\n", jobs - shards, jobs
    exit (viol > 0 || shards < jobs) ? 1 : 0
  }' "$LOGS"/shard*.log
