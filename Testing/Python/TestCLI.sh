#!/usr/bin/env bash
# mmmesh: exit status 2 with a one-line reason on bad usage and bad input; 0 and the outputs
# on a good run; every --format.
set -u
MM=$1
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
expect2() { # expect exit 2 and exactly one stderr line
  "$MM" "$@" > "$W/out" 2> "$W/err"; rc=$?
  [ $rc -eq 2 ] || fail "expected 2, got $rc for: $*"
  [ "$(wc -l < "$W/err")" -eq 1 ] || fail "expected one line for: $* :: $(cat "$W/err")"
}
expect2
expect2 --bogus in.nii out.vtm
expect2 --iterations -3 in.nii out.vtm
expect2 /nonexistent.nii.gz "$W/o.vtm"
echo "garbage" > "$W/bad.nii.gz"; expect2 "$W/bad.nii.gz" "$W/o.vtm"
echo "garbage" > "$W/bad.vti"; expect2 "$W/bad.vti" "$W/o.vtm"
expect2 "$W/bad.txt" "$W/o.vtm"
"$MM" --help > /dev/null || fail "--help"
# A good run on a small volume made by the phantom generator (built beside mmmesh).
PH=$(dirname "$MM")/mmphantom
[ -x "$PH" ] || fail "$PH missing"
"$PH" nested-shells "$W/s.vti" 20 > /dev/null 2>&1 || fail "mmphantom"
"$MM" --quiet "$W/s.vti" "$W/s.vtm" --stats "$W/s.json" --write-labels "$W/c.vti" || fail "good run"
[ -s "$W/s.vtm" ] && [ -s "$W/s.json" ] && [ -s "$W/c.vti" ] || fail "outputs missing"
for f in vtp stl ply obj; do
  "$MM" --quiet --no-smooth --format $f "$W/s.vti" "$W/dir_$f" || fail "format $f"
  ls "$W/dir_$f"/*.$f > /dev/null || fail "no .$f files"
done
# The statistics parse as JSON and say what was written: one row per material file, closed
# manifold meshes keeping their volume, the stage times, the cure loops, the flow's figures.
/usr/bin/python3 - "$W/s.json" "$(ls "$W/dir_vtp" | wc -l)" "$W/s.vti" <<'EOF' || fail "s.json"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["input"] == sys.argv[3], s["input"]
assert s["threads"] >= 1
m = s["materials"]
assert len(m) == int(sys.argv[2]) > 0, (len(m), sys.argv[2])
for row in m:
    assert row["Closed"] == 1 and row["NonManifoldEdges"] == 0, row
    assert row["NonManifoldVertices"] == 0 and abs(row["RelativeVolumeError"]) < 1e-6, row
t = s["times"]
for k in ("read", "cure", "partition", "flow", "write", "check"):
    assert t[k] >= 0, k
assert abs(t["total"] - sum(v for k, v in t.items() if k != "total")) < 1e-6, t
assert s["nonManifoldLoops"] and s["voxelsRelabelled"] >= 0
assert s["vanishedLabels"] == [], s["vanishedLabels"]
assert s["flow"]["iterations"] >= 1 and s["flow"]["remainingIntersections"] == 0, s["flow"]
assert s["flow"]["MinimumAngleAfter"] > 0, s["flow"]
EOF
expect2 "$W/s.vti" /proc/forbidden/out.vtm
echo "CLI OK"
