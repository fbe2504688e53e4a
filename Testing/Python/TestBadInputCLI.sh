#!/usr/bin/env bash
# mmmesh on bad input files: a missing file, truncated .nii.gz (a real one cut with head -c),
# corrupt .vti (truncated, damaged data, damaged header), float labels, no labels, unwritable
# outputs: each must exit 2 with exactly one line on stderr. Then good runs on a one-voxel .vti
# and an all-background .vti: exit 0, nothing on stderr, a valid (for the background: empty)
# output, checked through --stats and, when /usr/bin/python3 has VTK, by reading it back.
#   TestBadInputCLI.sh path/to/mmmesh
set -u
MM=$1
BIN=$(dirname "$MM")
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
FAILS=0
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); } # every case runs; the status is at the end
# Corrupt headers can make readers ask for tens of GB: cap the address space (4 GB) so that such
# a run fails fast instead of eating the machine's memory; not under AddressSanitizer, which
# reserves terabytes of address space.
LIMIT="ulimit -v 4000000"
if ldd "$MM" 2> /dev/null | grep -q libasan; then LIMIT=":"; fi
expect2() { # expect exit 2 and exactly one stderr line
  (eval "$LIMIT"; exec "$MM" "$@") > "$W/out" 2> "$W/err"; rc=$?
  if [ $rc -ne 2 ]; then
    fail "expected exit 2, got $rc for: $* :: $(cat "$W/err")"
  elif [ "$(wc -l < "$W/err")" -ne 1 ]; then
    fail "expected one stderr line for: $* :: $(cat "$W/err")"
  else
    echo "ok (exit 2): $(cat "$W/err")"
  fi
}
# vti NAME TYPE EXTENT VALUES [SPACING]: a small ASCII .vti with point labels.
vti() {
  cat > "$W/$1" <<EOF
<?xml version="1.0"?>
<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian" header_type="UInt64">
  <ImageData WholeExtent="$3" Origin="0 0 0" Spacing="${5:-1 1 1}" Direction="1 0 0 0 1 0 0 0 1">
    <Piece Extent="$3">
      <PointData Scalars="labels">
        <DataArray type="$2" Name="labels" format="ascii">$4</DataArray>
      </PointData>
    </Piece>
  </ImageData>
</VTKFile>
EOF
}

#------------------------------------------------------------------ bad input: exit 2, one line
expect2 "$W/missing.nii.gz" "$W/o.vtm"
expect2 "$W/missing.vti" "$W/o.vtm"

# Real volumes to damage: a phantom .vti and its .nii.gz written by mmmesh itself.
"$BIN/mmphantom" nested-shells "$W/s.vti" 20 > /dev/null || { echo "FAIL: mmphantom"; exit 1; }
"$MM" --quiet --no-smooth --write-labels "$W/s.nii.gz" "$W/s.vti" "$W/s0.vtm" ||
  { echo "FAIL: writing s.nii.gz"; exit 1; }
size=$(stat -c %s "$W/s.nii.gz")
for n in 0 10 200 $((size / 2)) $((size - 20)); do
  head -c "$n" "$W/s.nii.gz" > "$W/t$n.nii.gz"
  expect2 "$W/t$n.nii.gz" "$W/o.vtm"
done
# Cut inside the gzip trailer (CRC, length) only: every voxel is still there. VTK's gzip reading
# does not check the trailer, so either exit 2 with one line, or exit 0 with exactly the labels
# of the intact file.
"$MM" --quiet --no-smooth --write-labels "$W/intact.vti" "$W/s.nii.gz" "$W/i.vtm" || fail "intact"
"$MM" --quiet --no-smooth --write-labels "$W/intact2.vti" "$W/s.vti" "$W/i.vtm" || fail "intact"
same_or2() { # same_or2 INPUT INTACT_LABELS
  rm -f "$W/same.vti"
  (eval "$LIMIT"; exec "$MM" --quiet --no-smooth --write-labels "$W/same.vti" "$1" "$W/o.vtm") 2> "$W/err"; rc=$?
  if [ $rc -eq 0 ]; then
    if cmp -s "$W/same.vti" "$2"; then
      echo "ok (exit 0, same labels as intact): $1"
    else
      fail "$1: exit 0 but other labels than the intact file's"
    fi
  elif [ $rc -eq 2 ] && [ "$(wc -l < "$W/err")" -eq 1 ]; then
    echo "ok (exit 2): $(cat "$W/err")"
  else
    fail "$1: exit $rc :: $(cat "$W/err")"
  fi
}
for c in 4 8; do
  head -c $((size - c)) "$W/s.nii.gz" > "$W/tail$c.nii.gz"
  same_or2 "$W/tail$c.nii.gz" "$W/intact.vti"
done
# The Brodmann atlas cut in half, when installed.
ATLAS=/usr/share/mricron/templates/brodmann.nii.gz
if [ -f "$ATLAS" ]; then
  head -c $(($(stat -c %s "$ATLAS") / 2)) "$ATLAS" > "$W/brodmann-half.nii.gz"
  expect2 "$W/brodmann-half.nii.gz" "$W/o.vtm"
fi
# An uncompressed .nii cut inside its data.
"$MM" --quiet --no-smooth --no-cure --write-labels "$W/s.nii" "$W/s.vti" "$W/s1.vtm" || fail "write .nii"
head -c $(($(stat -c %s "$W/s.nii") - 100)) "$W/s.nii" > "$W/t.nii"
expect2 "$W/t.nii" "$W/o.vtm"
# Corrupt NIfTI headers (VTK's reader crashes on some; libFuzzer found the first one): each is
# refused with one line, as .nii and as .nii.gz. patch NAME OFFSET BYTES(printf escapes)
patch() {
  cp "$W/s.nii" "$W/$1.nii"
  printf "$3" | dd of="$W/$1.nii" bs=1 seek="$2" conv=notrunc status=none
}
patch nomagic-badtype 344 '\0\0\0\0' && printf '\x61\x74' |
  dd of="$W/nomagic-badtype.nii" bs=1 seek=70 conv=notrunc status=none
patch badtype 70 '\x61\x74'
patch badbitpix 72 '\x07\x00'
patch nodims 40 '\0\0'
patch zeroaxis 42 '\0\0'
patch badoffset 108 '\0\0\0\0'
patch badsize 0 '\x01\x02\x03\x04'
for c in nomagic-badtype badtype badbitpix nodims zeroaxis badoffset badsize; do
  expect2 "$W/$c.nii" "$W/o.vtm"
  gzip -c "$W/$c.nii" > "$W/$c.nii.gz"
  expect2 "$W/$c.nii.gz" "$W/o.vtm"
done

# A 1 KB .vti whose compression header claims about 10 GB (libFuzzer): VTK's reader asks for
# it; mmmesh caps the address space while reading, so this fails at once with one line. Run
# without the test's own 4 GB limit (that cap is what is tested), with a 60 s timeout.
cat > "$W/claims10gb.vti" <<'EOF'
<?xml version="1.0"?>
<VTKFile type="ImageData" version="0.1" byte_order="LittleEndian" header_type="UInt32" compressor="vtkZLibDataCompressor">
  <ImageData WholeExtent="0 5 0 5 0 5" Origin="0 0 0" Spacing="1 1 1" Direction="1 0 0 0 1 0 0 0 1">
  <Piece Extent="0 5 0 5 0 5">
    <PointData Scalars="labels">
      <DataArray type="UInt16" Name="labels" format="binary" RangeMin="0" RangeMax="3">
        AQAAm2mRHU5uaexJ2yP7O5zU8jBe/Bw5Sc1u4bDhf26lGre0myqxxuMj+uQ6gHNrgEB
      </DataArray>
    </PointData>
    <CellData>
    </CellData>
  </Piece>
  </ImageData>
</VTKFile>
EOF
if ! ldd "$MM" 2> /dev/null | grep -q libasan; then
  timeout 60 "$MM" "$W/claims10gb.vti" "$W/o.vtm" > "$W/out" 2> "$W/err"; rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l < "$W/err")" -eq 1 ]; then
    echo "ok (exit 2): $(cat "$W/err")"
  else
    fail "claims10gb.vti: exit $rc (124: timeout) :: $(cat "$W/err")"
  fi
fi

# Corrupt .vti: truncated, base64 data damaged, header of the data block damaged, garbage.
vsize=$(stat -c %s "$W/s.vti")
head -c $((vsize / 2)) "$W/s.vti" > "$W/trunc.vti"
expect2 "$W/trunc.vti" "$W/o.vtm"
head -c $((vsize - 40)) "$W/s.vti" > "$W/trunc2.vti" # the end of the data
expect2 "$W/trunc2.vti" "$W/o.vtm"
# Only the closing tags missing (data complete): exit 2, or exit 0 with the intact labels.
head -c $((vsize - 30)) "$W/s.vti" > "$W/notags.vti"
same_or2 "$W/notags.vti" "$W/intact2.vti"
# The labels' base64 data: after '_' in <AppendedData>, or inline after the first binary
# DataArray's '>' and its indentation. Overwrite some of it with other base64.
if grep -q '<AppendedData' "$W/s.vti"; then
  start=$(grep -abo '<AppendedData' "$W/s.vti" | head -1 | cut -d: -f1)
  under=$(tail -c +$((start + 1)) "$W/s.vti" | grep -abo '_' | head -1 | cut -d: -f1)
  data=$((start + under + 1))
else
  start=$(grep -abo 'format="binary"' "$W/s.vti" | head -1 | cut -d: -f1)
  gt=$(tail -c +$((start + 1)) "$W/s.vti" | grep -abo '>' | head -1 | cut -d: -f1)
  data=$((start + gt + 1))
  while [ "$(tail -c +$((data + 1)) "$W/s.vti" | head -c 1 | tr -d ' \n')" = "" ]; do data=$((data + 1)); done
fi
[ "$(tail -c +$((data + 1)) "$W/s.vti" | head -c 4)" = "AQAA" ] || { echo "FAIL: no base64 data block found in s.vti"; exit 1; }
{ head -c $((data + 40)) "$W/s.vti"; printf 'AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA'; tail -c +$((data + 81)) "$W/s.vti"; } > "$W/damaged.vti"
cmp -s "$W/damaged.vti" "$W/s.vti" && fail "damaged.vti not damaged"
expect2 "$W/damaged.vti" "$W/o.vtm"
{ head -c "$data" "$W/s.vti"; printf '/////w//'; tail -c +$((data + 9)) "$W/s.vti"; } > "$W/header.vti"
expect2 "$W/header.vti" "$W/o.vtm"
head -c 3000 /dev/urandom > "$W/random.vti"
expect2 "$W/random.vti" "$W/o.vtm"
printf '<?xml version="1.0"?>\n<VTKFile type="PolyData"><PolyData></PolyData></VTKFile>\n' > "$W/poly.vti"
expect2 "$W/poly.vti" "$W/o.vtm"

# Float labels (integer-valued and not), two-component labels, no labels at all.
vti float.vti Float32 "0 1 0 1 0 1" "0 1 1 2 0 1 1 2"
expect2 "$W/float.vti" "$W/o.vtm"
vti float2.vti Float64 "0 1 0 1 0 1" "0 0.5 1.5 2 0 1 1 2.25"
expect2 "$W/float2.vti" "$W/o.vtm"
vti two0.vti Int32 "0 1 0 1 0 0" "0 1 1 2 0 1 1 2"
sed 's/Name="labels"/Name="labels" NumberOfComponents="2"/' "$W/two0.vti" > "$W/two.vti"
expect2 "$W/two.vti" "$W/o.vtm"
cat > "$W/nolabels.vti" <<EOF
<?xml version="1.0"?>
<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian" header_type="UInt64">
  <ImageData WholeExtent="0 1 0 1 0 1" Origin="0 0 0" Spacing="1 1 1">
    <Piece Extent="0 1 0 1 0 1"><PointData></PointData><CellData></CellData></Piece>
  </ImageData>
</VTKFile>
EOF
expect2 "$W/nolabels.vti" "$W/o.vtm"

# Unwritable outputs (the tests may run as root: a regular file as parent folder, /proc).
touch "$W/afile"
expect2 "$W/s.vti" "$W/afile/out.vtm"
expect2 "$W/s.vti" "$W/afile/outdir"
expect2 "$W/s.vti" /proc/forbidden/out.vtm
expect2 --stats "$W/afile/s.json" "$W/s.vti" "$W/ok.vtm"
expect2 --write-labels "$W/afile/c.vti" "$W/s.vti" "$W/ok.vtm"
expect2 --write-labels "$W/afile/c.nii.gz" "$W/s.vti" "$W/ok.vtm"

#------------------------------------------------------------------ good runs: exit 0
# readback FILE.vtm BLOCKS: the written multiblock holds BLOCKS closed blocks (VTK's reader).
readback() {
  if /usr/bin/python3 -c "import vtkmodules.vtkIOXML" 2> /dev/null; then
    /usr/bin/python3 - "$1" "$2" <<'EOF' || fail "readback of $1"
import sys
from vtkmodules.vtkIOXML import vtkXMLMultiBlockDataReader
from vtkmodules.vtkFiltersCore import vtkFeatureEdges
r = vtkXMLMultiBlockDataReader()
r.SetFileName(sys.argv[1])
r.Update()
mb = r.GetOutput()
n = mb.GetNumberOfBlocks()
assert n == int(sys.argv[2]), f"{n} blocks, expected {sys.argv[2]}"
for b in range(n):
    pd = mb.GetBlock(b)
    assert pd.GetNumberOfCells() > 0, f"block {b} empty"
    fe = vtkFeatureEdges()
    fe.SetInputData(pd)
    fe.BoundaryEdgesOn(); fe.NonManifoldEdgesOn(); fe.FeatureEdgesOff(); fe.ManifoldEdgesOff()
    fe.Update()
    assert fe.GetOutput().GetNumberOfCells() == 0, f"block {b} not closed"
EOF
  fi
}
good() { # good ARGS...: exit 0, no stderr
  "$MM" --quiet "$@" > "$W/out" 2> "$W/err"; rc=$?
  [ $rc -eq 0 ] || fail "expected exit 0, got $rc for: $* :: $(cat "$W/err")"
  [ ! -s "$W/err" ] || fail "stderr not empty for: $* :: $(cat "$W/err")"
  echo "ok (exit 0): $*"
}
materials() { /usr/bin/python3 -c 'import json, sys; print(len(json.load(open(sys.argv[1]))["materials"]))' "$1"; }

# One voxel, label 7, anisotropic spacing: one closed block of 12 triangles, volume 3.
vti one.vti Int32 "0 0 0 0 0 0" "7" "0.5 2 3"
good --stats "$W/one.json" "$W/one.vti" "$W/one.vtm"
[ -s "$W/one.vtm" ] || fail "one.vtm missing"
[ "$(materials "$W/one.json")" -eq 1 ] || fail "one voxel: expected 1 material in one.json"
/usr/bin/python3 - "$W/one.json" <<'EOF' || fail "one voxel: block 7 is not a closed 12-triangle box"
import json, sys
m = json.load(open(sys.argv[1]))["materials"][0]
want = {"Name": "7", "Label": 7, "Triangles": 12, "Vertices": 8, "Closed": 1}
got = {k: m.get(k) for k in want}
assert got == want, got
assert abs(m["Volume"] - 3.0) < 1e-9, m["Volume"]
EOF
readback "$W/one.vtm" 1
good --no-smooth --format stl "$W/one.vti" "$W/onedir"
[ "$(ls "$W/onedir" | wc -l)" -eq 1 ] && [ -s "$W/onedir/material_7.stl" ] || fail "one voxel: onedir/material_7.stl"
# A one-voxel background image.
vti zero.vti UInt8 "0 0 0 0 0 0" "0"
good --stats "$W/zero.json" "$W/zero.vti" "$W/zero.vtm"
[ "$(materials "$W/zero.json")" -eq 0 ] || fail "one background voxel: expected 0 materials"
readback "$W/zero.vtm" 0

# All background (3x4x5 zeros): exit 0, an empty multiblock, an empty directory.
vti bg.vti Int16 "0 2 0 3 0 4" "$(printf '0 %.0s' $(seq 60))"
good --stats "$W/bg.json" --write-labels "$W/bg-cured.vti" "$W/bg.vti" "$W/bg.vtm"
[ -s "$W/bg.vtm" ] && [ -s "$W/bg-cured.vti" ] || fail "all background: outputs missing"
[ "$(materials "$W/bg.json")" -eq 0 ] || fail "all background: expected 0 materials"
readback "$W/bg.vtm" 0
good "$W/bg.vti" "$W/bgdir"
[ -d "$W/bgdir" ] && [ -z "$(ls -A "$W/bgdir")" ] || fail "all background: bgdir should be an empty directory"
# No output may be the input, also through a symbolic link or a detour: exit 2, input intact.
vti keep.vti Int32 "0 1 0 1 0 1" "1 1 2 2 1 1 2 2"
ln -sf "$W/keep.vti" "$W/keep-link.vti"
sum0=$(md5sum < "$W/keep.vti")
expect2 --write-labels "$W/keep.vti" "$W/keep.vti" "$W/keep.vtm"
expect2 --write-labels "$W/keep-link.vti" "$W/keep.vti" "$W/keep.vtm"
expect2 --write-labels "$W/../$(basename "$W")/keep.vti" "$W/keep.vti" "$W/keep.vtm"
expect2 --stats "$W/keep.vti" "$W/keep.vti" "$W/keep.vtm"
expect2 --no-smooth "$W/keep.vti" "$W/keep-link.vti"
[ "$(md5sum < "$W/keep.vti")" = "$sum0" ] || fail "an output overwrote the input keep.vti"
[ ! -e "$W/keep.vtm" ] || fail "a refused run wrote keep.vtm"
good --write-labels "$W/keep-cured.vti" "$W/keep.vti" "$W/keep.vtm"
if [ $FAILS -ne 0 ]; then
  echo "BAD INPUT CLI: $FAILS failure(s)"
  exit 1
fi
echo "BAD INPUT CLI OK"
