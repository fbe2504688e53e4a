#!/usr/bin/env bash
# mmmesh and label tables (issue 17 item 1): --labels-table, auto-detection beside the input,
# --no-labels-table; names in the .vtm and in a directory's file names, OBJ materials, PLY
# colours, --stats; bad tables warn in one line each and never stop the meshing. AAL cases are
# skipped when mricron-data is not installed (the rest still runs).
set -u
MM=$1
ATLAS=${2:-/usr/share/mricron/templates}
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
PH=$(dirname "$MM")/mmphantom
"$PH" nested-shells "$W/s.vti" 20 > /dev/null 2>&1 || fail "mmphantom"
# An ITK-SNAP table for the phantom's labels 1..3 (2 has a space, 3 is missing: its number).
cat > "$W/shells.label" <<'T'
# ITK-SNAP Label Description File
    0     0    0    0        0  0  0    "Clear Label"
    1   255    0    0        1  1  1    "Core"
    2     0  255    0        1  1  1    "Middle shell"
T
"$MM" --quiet --no-smooth --labels-table "$W/shells.label" "$W/s.vti" "$W/s.vtm" --stats "$W/s.json" \
  2> "$W/err" || fail "explicit table"
[ ! -s "$W/err" ] || fail "unexpected warnings: $(cat "$W/err")"
grep -q 'name="Core"' "$W/s.vtm" && grep -q 'name="Middle shell"' "$W/s.vtm" && grep -q 'name="3"' "$W/s.vtm" \
  || fail "block names: $(grep -o 'name="[^"]*"' "$W/s.vtm" | tr '\n' ' ')"
/usr/bin/python3 - "$W/s.json" "$W/shells.label" <<'P' || fail "stats"
import json, sys
s = json.load(open(sys.argv[1]))
t = s["labelTable"]
assert t["files"] == [sys.argv[2]] and t["namedMaterials"] == 2 and t["warnings"] == [], t
assert [m["Name"] for m in s["materials"]] == ["Core", "Middle shell", "3"], s["materials"]
P
# Directory outputs: sanitised names, OBJ materials, PLY colours.
"$MM" --quiet --no-smooth --labels-table "$W/shells.label" --format obj "$W/s.vti" "$W/obj" || fail "obj"
for f in material_Core.obj material_Core.mtl material_Middle_shell.obj material_Middle_shell.mtl material_3.obj; do
  [ -s "$W/obj/$f" ] || fail "missing obj/$f: $(ls "$W/obj")"
done
grep -qx "Kd 1 0 0" "$W/obj/material_Core.mtl" || fail "Kd: $(cat "$W/obj/material_Core.mtl")"
sed -n 2,3p "$W/obj/material_Core.obj" | tr '\n' '|' | grep -qx "mtllib material_Core.mtl|usemtl material_Core|" \
  || fail "obj header: $(head -3 "$W/obj/material_Core.obj")"
"$MM" --quiet --no-smooth --labels-table "$W/shells.label" --format ply "$W/s.vti" "$W/ply" || fail "ply"
head -c 400 "$W/ply/material_Core.ply" | grep -aq "property uchar red" || fail "no PLY colours"
# No table: names are numbers, no colours.
"$MM" --quiet --no-smooth --no-labels-table --format ply "$W/s.vti" "$W/ply0" || fail "ply without table"
[ -s "$W/ply0/material_1.ply" ] || fail "material_1.ply: $(ls "$W/ply0")"
head -c 400 "$W/ply0/material_1.ply" | grep -aq "property uchar red" && fail "PLY colours without a table"
# Auto-detection beside the input (s.txt for s.vti), and --no-labels-table turning it off.
printf '1\tInner\n2\tOuter\n' > "$W/s.txt"
"$MM" --quiet --no-smooth "$W/s.vti" "$W/auto.vtm" || fail "auto"
grep -q 'name="Inner"' "$W/auto.vtm" || fail "auto-detected names: $(grep -o 'name="[^"]*"' "$W/auto.vtm" | tr '\n' ' ')"
"$MM" --quiet --no-smooth --no-labels-table "$W/s.vti" "$W/none.vtm" || fail "--no-labels-table"
grep -q 'name="Inner"' "$W/none.vtm" && fail "--no-labels-table still names"
# Bad tables: one warning line each, exit 0, the meshes written.
printf '1 A\n1 B\n99 Z\n' > "$W/s.txt"
"$MM" --quiet --no-smooth "$W/s.vti" "$W/bad.vtm" 2> "$W/err" || fail "bad table stopped the run"
[ -s "$W/bad.vtm" ] || fail "no output with a bad table"
[ "$(wc -l < "$W/err")" -eq 2 ] || fail "expected 2 warning lines: $(cat "$W/err")"
grep -q "^mmmesh: warning: label table '.*s.txt': 1 duplicate id" "$W/err" || fail "duplicate: $(cat "$W/err")"
grep -q "^mmmesh: warning: label table .*not a label of the volume (99)" "$W/err" || fail "not in volume: $(cat "$W/err")"
echo "This is not a label table." > "$W/s.txt"
"$MM" --quiet --no-smooth "$W/s.vti" "$W/bad2.vtm" 2> "$W/err" || fail "unknown format stopped the run"
[ "$(wc -l < "$W/err")" -eq 1 ] && grep -q "unknown format" "$W/err" || fail "unknown format: $(cat "$W/err")"
grep -q 'name="1"' "$W/bad2.vtm" || fail "unknown format: numbers expected"
# Usage errors: exit 2, one line.
for args in "--labels-table $W/missing.txt" "--labels-table $W/shells.label --no-labels-table" "--labels-table"; do
  "$MM" $args "$W/s.vti" "$W/u.vtm" > /dev/null 2> "$W/err"; rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l < "$W/err")" -eq 1 ] || fail "expected exit 2 and one line for $args: $rc $(cat "$W/err")"
done
# AAL: blocks named from aal.nii.txt, colours from aal.nii.lut, files material_Precentral_L.vtp.
if [ -f "$ATLAS/aal.nii.gz" ] && [ -f "$ATLAS/aal.nii.txt" ]; then
  "$MM" --quiet --no-smooth --threads 2 "$ATLAS/aal.nii.gz" "$W/aal" --stats "$W/aal.json" 2> "$W/err" || fail "aal"
  [ ! -s "$W/err" ] || fail "aal warnings: $(cat "$W/err")"
  [ -s "$W/aal/material_Precentral_L.vtp" ] && [ -s "$W/aal/material_Vermis_10.vtp" ] || fail "aal files: $(ls "$W/aal" | head)"
  [ "$(ls "$W/aal" | wc -l)" -eq 116 ] || fail "aal: $(ls "$W/aal" | wc -l) files"
  /usr/bin/python3 - "$W/aal.json" <<'P' || fail "aal stats"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["labelTable"]["namedMaterials"] == 116, s["labelTable"]
assert len(s["labelTable"]["files"]) == 2, s["labelTable"]
assert s["materials"][0]["Name"] == "Precentral_L", s["materials"][0]
P
else
  echo "aal.nii.gz or aal.nii.txt not found in $ATLAS: AAL part skipped"
fi
echo "CLI label tables OK"
