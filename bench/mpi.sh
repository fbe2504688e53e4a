#!/usr/bin/env bash
# Time and per-rank peak memory of the one-click Multi-Material Mesh under ParaView's MPI
# (issue 18 item 3): pvbatch on 1 and 2 ranks, each volume read as .vti by XMLImageDataReader:
# Brodmann and, unless MPI_BENCH_LARGE=0, Brodmann upsampled 3x (nearest neighbour, 192 M
# voxels; minutes per run, about 6 GB). Today piece 0 meshes the whole volume and the other ranks
# output empty blocks (the distributed algorithm is not done), so memory does not fall with the
# number of ranks: this prints how it stands.
#   bench/mpi.sh [BUILD_DIR]      (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
PLUGIN="$BUILD/lib/paraview-5.11/plugins/MultiMaterialMeshing/MultiMaterialMeshing.so"
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
pvbatch Testing/Python/TestMPI.py prepare "$W" > /dev/null 2>&1
VOLUMES="brodmann:$W/brodmann.vti"
if [ "${MPI_BENCH_LARGE:-1}" != 0 ]; then
  "$BUILD/bin/mmupsample" /usr/share/mricron/templates/brodmann.nii.gz 3 "$W/brodmann3x.vti" > /dev/null
  VOLUMES+=" brodmann3x:$W/brodmann3x.vti"
fi
cat > "$W/run.py" <<PY
import sys
from paraview.simple import LoadPlugin, XMLImageDataReader, servermanager
LoadPlugin('$PLUGIN', remote=False, ns=globals())
mesh = MultiMaterialMesh(Input=XMLImageDataReader(FileName=[sys.argv[1]]))
mesh.UpdatePipeline()
PY
for v in $VOLUMES; do
  name=${v%%:*}
  file=${v#*:}
  for n in 1 2; do
    rm -f "$W"/time.*
    start=$(date +%s.%N)
    mpirun --allow-run-as-root --oversubscribe -np $n \
      bash -c "/usr/bin/time -f '%M' -o $W/time.\$OMPI_COMM_WORLD_RANK pvbatch --symmetric $W/run.py $file" > /dev/null 2>&1
    end=$(date +%s.%N)
    peaks=$(for f in "$W"/time.*; do echo "$(( $(tail -1 "$f") / 1024 ))"; done | paste -sd' ')
    printf "mpi: %s, %d rank(s): %.1f s wall, peak MiB per rank: %s\n" "$name" "$n" "$(echo "$end - $start" | bc)" "$peaks"
  done
done
