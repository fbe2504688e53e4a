#!/usr/bin/env bash
# Time and per-rank peak memory of the one-click Multi-Material Mesh under ParaView's MPI
# (issue 18 item 3): Brodmann read as .vti by XMLImageDataReader, pvbatch on 1 and 2 ranks.
# Today piece 0 meshes the whole volume and the other ranks output empty blocks (the
# distributed algorithm is not done), so memory does not fall with the number of ranks: this
# prints how it stands.
#   bench/mpi.sh [BUILD_DIR]      (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
PLUGIN="$BUILD/lib/paraview-5.11/plugins/MultiMaterialMeshing/MultiMaterialMeshing.so"
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
pvbatch Testing/Python/TestMPI.py prepare "$W" > /dev/null 2>&1
cat > "$W/run.py" <<PY
import sys
from paraview.simple import LoadPlugin, XMLImageDataReader, servermanager
LoadPlugin('$PLUGIN', remote=False, ns=globals())
mesh = MultiMaterialMesh(Input=XMLImageDataReader(FileName=['$W/brodmann.vti']))
mesh.UpdatePipeline()
PY
for n in 1 2; do
  rm -f "$W"/time.*
  start=$(date +%s.%N)
  mpirun --allow-run-as-root --oversubscribe -np $n \
    bash -c "/usr/bin/time -f '%M' -o $W/time.\$OMPI_COMM_WORLD_RANK pvbatch --symmetric $W/run.py" > /dev/null 2>&1
  end=$(date +%s.%N)
  peaks=$(for f in "$W"/time.*; do echo "$(( $(tail -1 "$f") / 1024 ))"; done | paste -sd' ')
  printf "mpi: %d rank(s): %.1f s wall, peak MiB per rank: %s\n" "$n" "$(echo "$end - $start" | bc)" "$peaks"
done
