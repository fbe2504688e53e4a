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
# A good run on a small volume made by the phantom generator when present, else skip.
PH=$(dirname "$MM")/mmphantom
if [ -x "$PH" ]; then
  "$PH" nested-shells "$W/s.vti" 20 > /dev/null 2>&1 || true
fi
if [ -f "$W/s.vti" ]; then
  "$MM" --quiet "$W/s.vti" "$W/s.vtm" --stats "$W/s.json" --write-labels "$W/c.vti" || fail "good run"
  [ -s "$W/s.vtm" ] && [ -s "$W/s.json" ] && [ -s "$W/c.vti" ] || fail "outputs missing"
  for f in vtp stl ply obj; do
    "$MM" --quiet --no-smooth --format $f "$W/s.vti" "$W/dir_$f" || fail "format $f"
    ls "$W/dir_$f"/*.$f > /dev/null || fail "no .$f files"
  done
  expect2 "$W/s.vti" /proc/forbidden/out.vtm
fi
echo "CLI OK"
