#!/usr/bin/env bash
# The remesh on the atlases: for each target edge length, triangles (per-material sum, before and
# after), smallest angle, share below 30 degrees, worst volume error, vertex distance,
# intersecting pairs (mmmesh's own check), and the time of the flow and of the remesh.
#   bench/remesh.sh [THREADS] [EDGE_LENGTHS...]     (default: 2 threads; 1.5 2 3)
# An edge length ending in "a" (e.g. 2a) runs the adaptive mode (--adaptive) at that length.
# BENCH_DATASETS="name:path ..." overrides the inputs (default Brodmann and AAL).
set -euo pipefail
cd "$(dirname "$0")/.."
THREADS=${1:-2}
shift || true
LENGTHS=${*:-1.5 2 3}
B=build/bin
T=/usr/share/mricron/templates
W=${BENCH_DIR:-/tmp/mm-remesh-bench}
mkdir -p "$W"
DATASETS=${BENCH_DATASETS:-"brodmann:$T/brodmann.nii.gz aal:$T/aal.nii.gz"}
PY=/usr/bin/python3
printf '| data | L | triangles before -> after | smallest angle | below 30 deg | worst volume error | max distance (voxel) | intersections | flow s | remesh s | wall s | peak MiB |\n'
printf '|---|---|---|---|---|---|---|---|---|---|---|---|\n'
for d in $DATASETS; do
  name=${d%%:*}
  path=${d#*:}
  [ -f "$path" ] || { echo "skip $name: $path missing" >&2; continue; }
  # The flow alone, for the triangle count before the remesh.
  $B/mmmesh --threads "$THREADS" --quiet --stats "$W/$name-flow.json" "$path" "$W/$name-flow.vtm"
  before=$($PY -c "import json,sys; print(sum(m['Triangles'] for m in json.load(open(sys.argv[1]))['materials']))" "$W/$name-flow.json")
  for L in $LENGTHS; do
    ADAPT=()
    [ "${L%a}" != "$L" ] && ADAPT=(--adaptive)
    /usr/bin/time -f "%e %M" -o "$W/time.txt" $B/mmmesh --threads "$THREADS" --edge-length "${L%a}" "${ADAPT[@]}" \
      --stats "$W/$name-$L.json" "$path" "$W/$name-$L.vtm" > "$W/out.txt" 2>&1 || { cat "$W/out.txt"; exit 1; }
    line=$(grep '^remesh:' "$W/out.txt")
    $PY - "$W/$name-$L.json" "$line" "$(cat "$W/time.txt")" "$name" "$L" "$before" <<'EOF'
import json, re, sys
stats = json.load(open(sys.argv[1]))
line, tm, name, L, before = sys.argv[2:7]
wall, peak = tm.split()
after = sum(m['Triangles'] for m in stats['materials'])
angle = re.search(r'smallest angle ([0-9.]+)', line).group(1)
below = re.search(r'([0-9.]+) % below 30', line).group(1)
vol = re.search(r'worst volume error ([0-9.e-]+) %', line).group(1)
dist = re.search(r'distance ([0-9.]+) voxel', line).group(1)
inter = re.search(r'(\d+) intersecting', line).group(1)
t = stats['times']
print(f"| {name} | {L} | {int(before):,} -> {after:,} | {angle} | {below} % | {vol} % | {dist} | {inter} | "
      f"{t['flow']:.1f} | {t['remesh']:.1f} | {float(wall):.1f} | {int(peak) // 1024} |")
EOF
  done
done
