#!/usr/bin/env bash
# libFuzzer on file reading, the pipeline entry points and writing (Testing/Fuzz/mmFuzzRead.cxx;
# writing to a fresh folder, an unwritable path and, as root, a small full tmpfs): builds
# the target with clang, -fsanitize=fuzzer,address, in its own folder, seeds a corpus with small
# .vti / .nii / .nii.gz volumes, and fuzzes for SECONDS (default 60). Not part of ctest.
#   scripts/fuzz-libfuzzer.sh [SECONDS]    env: BUILD_DIR (build-libfuzzer), JOBS (2: build)
# Findings (crash-*, leak-*, timeout-*, oom-* inputs) land in $BUILD_DIR/fuzz/artifacts; replay
# one with: $BUILD_DIR/bin/mmFuzzRead ARTIFACT. The corpus grows in $BUILD_DIR/fuzz/corpus.
# Exit status: 0 when the run found nothing, 1 otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
RUN_SECONDS=${1:-60}
BUILD_DIR=${BUILD_DIR:-build-libfuzzer}
JOBS=${JOBS:-2}
./scripts/setup.sh --fuzz

FLAGS="-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer -g"
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_C_FLAGS="$FLAGS" -DCMAKE_CXX_FLAGS="$FLAGS" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address" \
    -DMM_BUILD_FUZZERS=ON -DMM_BUILD_PLUGIN=OFF -DMM_BUILD_PYTHON=OFF -DMM_BUILD_TESTING=OFF
fi
cmake --build "$BUILD_DIR" --target mmFuzzRead mmphantom mmmesh -j "$JOBS"

# VTK's own static objects are never freed: leak checking at exit only reports VTK, so it is off
# for the helper tools; the fuzzer checks leaks per input (-detect_leaks=1).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:allocator_may_return_null=1}
F="$BUILD_DIR/fuzz"
mkdir -p "$F/corpus" "$F/artifacts"
rm -rf "$F/seeds"
mkdir -p "$F/seeds"
T=$(mktemp -d)
trap 'umount "$T/full" 2> /dev/null; rm -rf "$T"' EXIT
# Writing on a full disk (mode bit 7): a small tmpfs when this runs as root.
mkdir -p "$T/full"
if mount -t tmpfs -o size=48k tmpfs "$T/full" 2> /dev/null; then
  export MM_FUZZ_FULL_DIR="$T/full"
else
  echo "fuzz-libfuzzer: not root, no full-disk tmpfs (writing is fuzzed without it)"
fi
# seed MODE FILE: the mode byte (see mmFuzzRead.cxx) then the file.
seed() { { printf "\\x$(printf %02x "$1")"; cat "$2"; } > "$F/seeds/$(basename "$2").$1"; }
for p in sphere:8 nested-shells:10 blobs:8 noise:6 checkerboard:6 two-cubes-edge:2 two-cubes-vertex:2 capsid72:16; do
  name=${p%%:*}
  size=${p##*:}
  "$BUILD_DIR/bin/mmphantom" "$name" "$T/$name.vti" "$size" > /dev/null
  seed 0 "$T/$name.vti"
  seed 20 "$T/$name.vti"   # MinimumRegionSize 6
  seed 128 "$T/$name.vti"  # then write (.vtm)
  seed 140 "$T/$name.vti"  # then write (a directory of .ply), MinimumRegionSize 4
  "$BUILD_DIR/bin/mmmesh" --quiet --no-smooth --write-labels "$T/$name.nii" "$T/$name.vti" "$T/o.vtm"
  "$BUILD_DIR/bin/mmmesh" --quiet --no-smooth --write-labels "$T/$name.nii.gz" "$T/$name.vti" "$T/o.vtm"
  seed 1 "$T/$name.nii"
  seed 3 "$T/$name.nii.gz"
done
# Small ASCII images: point and cell labels, float labels, two components, 64-bit labels.
ascii() { # ascii FILE EXTENT ATTRIBUTE TYPE COMPONENTS VALUES
  cat > "$T/$1" <<EOF
<?xml version="1.0"?>
<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian" header_type="UInt64">
  <ImageData WholeExtent="$2" Origin="0 0 0" Spacing="1 2 0.5" Direction="0 1 0 1 0 0 0 0 1">
    <Piece Extent="$2">
      <$3 Scalars="labels">
        <DataArray type="$4" Name="labels" NumberOfComponents="$5" format="ascii">$6</DataArray>
      </$3>
    </Piece>
  </ImageData>
</VTKFile>
EOF
}
ascii a1.vti "0 1 0 1 0 1" PointData Int32 1 "0 1 1 2 0 1 2 2"
ascii a2.vti "0 2 0 2 0 1" CellData UInt8 1 "1 2 2 1"
ascii a3.vti "0 1 0 1 0 0" PointData Float32 1 "0 1.5 1 2"
ascii a4.vti "0 1 0 1 0 0" PointData Int16 2 "0 1 1 2 0 1 2 2"
ascii a5.vti "0 1 0 0 0 0" PointData UInt64 1 "18446744073709551615 9007199254740993"
ascii a6.vti "0 0 0 0 0 0" PointData Int64 1 "-9223372036854775808"
for a in a1 a2 a3 a4 a5 a6; do seed 0 "$T/$a.vti"; done
seed 64 "$T/a2.vti" # cell labels

echo "fuzz-libfuzzer: $(ls "$F/seeds" | wc -l) seeds, $(ls "$F/corpus" | wc -l) corpus inputs, $RUN_SECONDS s"
before=$(ls "$F/artifacts" | wc -l)
set +e
# Allocations above 2 GB throw std::bad_alloc (mmmesh caps its address space while reading the
# same way); the target refuses an input whose reading throws, and any other throw is a finding.
ASAN_OPTIONS=allocator_may_return_null=1:max_allocation_size_mb=2048 "$BUILD_DIR/bin/mmFuzzRead" \
  "$F/corpus" "$F/seeds" \
  -max_total_time="$RUN_SECONDS" -max_len=65536 -timeout=30 -rss_limit_mb=4096 \
  -malloc_limit_mb=4096 -dict=Testing/Fuzz/vti.dict -artifact_prefix="$F/artifacts/" \
  -print_final_stats=1 2> "$F/last-run.log"
rc=$?
set -e
grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb|INFO: Loaded|==[0-9]+==ERROR|SUMMARY)' \
  "$F/last-run.log" || true
after=$(ls "$F/artifacts" | wc -l)
if [ $rc -ne 0 ] || [ "$after" -ne "$before" ]; then
  echo "fuzz-libfuzzer: FINDING (exit $rc); new artifacts:"
  ls -t "$F/artifacts" | head -$((after - before + 1))
  echo "log: $F/last-run.log"
  exit 1
fi
echo "fuzz-libfuzzer: nothing found in $RUN_SECONDS s"
