#!/usr/bin/env bash
# Install the build tree into a fresh prefix, build Examples/cpp against it with
# find_package(MultiMaterialMeshing), and run it.
set -euo pipefail
BUILD=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cmake --install "$BUILD" --prefix "$WORK/prefix" > "$WORK/install.log"
test -f "$WORK/prefix/lib/cmake/MultiMaterialMeshing/MultiMaterialMeshingConfig.cmake"
test -f "$WORK/prefix/lib/paraview-5.11/plugins/MultiMaterialMeshing/MultiMaterialMeshing.so" || echo "note: no plugin installed (VTK-only build)"
GEN=()
command -v ninja >/dev/null 2>&1 && GEN=(-G Ninja)
cmake -S "$SRC/Examples/cpp" -B "$WORK/build" "${GEN[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$WORK/prefix" > "$WORK/configure.log" || { cat "$WORK/configure.log"; exit 1; }
cmake --build "$WORK/build" > "$WORK/build.log" || { cat "$WORK/build.log"; exit 1; }
LD_LIBRARY_PATH="$WORK/prefix/lib:${LD_LIBRARY_PATH:-}" "$WORK/build/mm_example"
