#!/usr/bin/env bash
# The benchmark: our pipeline (each stage and whole, as mmmesh reports it) against the peers on
# Brodmann, AAL and 2x / 3x nearest-neighbour upsampled Brodmann, same machine, same run.
# Medians of RUNS runs (default 3); wall time and peak memory from GNU time.
#   bench/run.sh [THREADS]       -> prints the table and writes bench/results.md
set -euo pipefail
cd "$(dirname "$0")/.."
THREADS=${1:-$(nproc)}
RUNS=${RUNS:-3}
RUNS_LARGE=${RUNS_LARGE:-1} # runs on the upsampled volumes (minutes each)
./scripts/setup.sh
command -v /usr/bin/time >/dev/null || apt-get install -y -qq time
./scripts/build.sh
B=build/bin
T=/usr/share/mricron/templates
W=${BENCH_DIR:-/tmp/mm-bench}
mkdir -p "$W"
[ -f "$W/brodmann2x.vti" ] || $B/mmupsample $T/brodmann.nii.gz 2 "$W/brodmann2x.vti"
[ -f "$W/brodmann3x.vti" ] || $B/mmupsample $T/brodmann.nii.gz 3 "$W/brodmann3x.vti"
DATASETS="brodmann:$T/brodmann.nii.gz aal:$T/aal.nii.gz brodmann2x:$W/brodmann2x.vti brodmann3x:$W/brodmann3x.vti"
[ -n "${BENCH_DATASETS:-}" ] && DATASETS=$BENCH_DATASETS

median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
measure() { # measure NAME CMD... -> "wall_s peak_kb" medians
  shift
  local walls="" mems=""
  for r in $(seq 1 "$RUNS"); do
    /usr/bin/time -f "%e %M" -o "$W/time.txt" "$@" > "$W/out.txt" 2>&1 || { cat "$W/out.txt"; return 1; }
    walls+="$(cut -d' ' -f1 "$W/time.txt")"$'\n'
    mems+="$(cut -d' ' -f2 "$W/time.txt")"$'\n'
  done
  echo "$(printf '%s' "$walls" | median) $(printf '%s' "$mems" | median)"
}
OUT=bench/results.md
{
  echo "| dataset | voxels | tool | wall s | peak MB | triangles | ours / tool |"
  echo "|---|---|---|---|---|---|---|"
} > "$OUT"
for ds in $DATASETS; do
  name=${ds%%:*}; file=${ds#*:}
  RUNS_SMALL=$RUNS
  case $name in *2x|*3x) RUNS=$RUNS_LARGE ;; esac
  read -r ow om < <(measure ours $B/mmmesh --quiet --threads "$THREADS" "$file" "$W/$name.vtm" --stats "$W/$name.json")
  stats=$(/usr/bin/python3 -c "
import json; s=json.load(open('$W/$name.json')); t=s['times']
tri=sum(m['Triangles'] for m in s['materials'])
print(tri, ' '.join('%s=%.3f' % (k, v) for k, v in t.items()))")
  otri=${stats%% *}; stages=${stats#* }
  vox=$(/usr/bin/python3 -c "
from vtkmodules.vtkIOImage import vtkNIFTIImageReader
from vtkmodules.vtkIOXML import vtkXMLImageDataReader
f='$file'; r = vtkXMLImageDataReader() if f.endswith('.vti') else vtkNIFTIImageReader()
r.SetFileName(f); r.UpdateInformation(); e=r.GetOutputInformation(0).Get(r.GetExecutive().WHOLE_EXTENT())
print((e[1]-e[0]+1)*(e[3]-e[2]+1)*(e[5]-e[4]+1))")
  echo "| $name | $vox | ours ($stages) | $ow | $((om / 1024)) | $otri | 1 |" >> "$OUT"
  for peer in slicer dmc; do
    read -r pw pm < <(measure $peer $B/mmpeers $peer "$file" "$THREADS")
    ptri=$(awk '{print $4}' "$W/out.txt")
    ratio=$(awk -v a="$ow" -v b="$pw" 'BEGIN {printf "%.2f", a / b}')
    echo "| $name | $vox | peer $peer | $pw | $((pm / 1024)) | $ptri | $ratio |" >> "$OUT"
  done
  RUNS=$RUNS_SMALL
done
echo "threads: $THREADS; medians of $RUNS runs ($RUNS_LARGE on the upsampled volumes); $(nproc) cores" >> "$OUT"
cat "$OUT"
