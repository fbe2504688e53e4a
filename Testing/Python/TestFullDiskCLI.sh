#!/usr/bin/env bash
# mmmesh on a full disk (issue 16 item 1): a small tmpfs fills while writing. Every output kind
# (.vtm, a directory of each format, --write-labels .vti/.nii/.nii.gz, --stats) must give exit 2
# and one line "no space left on device while writing ...", and leave nothing that looks like
# an output: no file at all in the tmpfs (temporary files removed, created folders removed),
# and files that were there before untouched. Needs root to mount a tmpfs: skipped (exit 77)
# otherwise, and failed instead under MM_REQUIRE_ALL_TESTS=1 (CI).
set -u
MM=$1
PH=$(dirname "$MM")/mmphantom
W=$(mktemp -d)
M="$W/full"
mkdir -p "$M"
cleanup() { umount "$M" 2> /dev/null; rm -rf "$W"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
if ! mount -t tmpfs -o size=96k tmpfs "$M" 2> "$W/mount.err"; then
  if [ "${MM_REQUIRE_ALL_TESTS:-0}" = 1 ]; then
    fail "cannot mount a tmpfs (MM_REQUIRE_ALL_TESTS=1): $(cat "$W/mount.err")"
  fi
  echo "SKIP: cannot mount a tmpfs (needs root): $(cat "$W/mount.err")"
  exit 77
fi
"$PH" blobs "$W/in.vti" 40 > /dev/null 2>&1 || fail "mmphantom"
# The meshes of this volume need about 10 times the tmpfs.
"$MM" --quiet --no-smooth "$W/in.vti" "$W/ref.vtm" || fail "reference run"
[ "$(du -sk "$W/ref" | cut -f1)" -gt 300 ] || fail "reference meshes too small to fill the tmpfs"
expect_full() { # args...: exit 2, one line naming a full disk, nothing left in the tmpfs
  "$MM" --quiet --no-smooth "$@" > "$W/out" 2> "$W/err"; rc=$?
  [ $rc -eq 2 ] || fail "expected exit 2, got $rc for: $* :: $(cat "$W/err")"
  [ "$(wc -l < "$W/err")" -eq 1 ] || fail "expected one line for: $* :: $(cat "$W/err")"
  grep -q "no space left on device while writing '$M/" "$W/err" || fail "message for: $* :: $(cat "$W/err")"
  left=$(cd "$M" && find . -mindepth 1 ! -name keep.txt | head -3)
  [ -z "$left" ] || fail "left behind for: $* :: $left"
}
echo "the user's file" > "$M/keep.txt"
expect_full "$W/in.vti" "$M/out.vtm"
for f in vtp stl ply obj; do expect_full --format $f "$W/in.vti" "$M/dir_$f"; done
# Labels and stats fit alone, so fill the disk with the meshes: the small files staged first
# must go too.
for l in c.vti c.nii c.nii.gz; do expect_full --write-labels "$M/$l" "$W/in.vti" "$M/out.vtm"; done
expect_full --stats "$M/s.json" "$W/in.vti" "$M/out.vtm"
# The labels alone on a disk too small for them.
dd if=/dev/zero of="$M/filler" bs=1k count=90 2> /dev/null
for l in c.vti c.nii.gz; do
  "$MM" --quiet --no-smooth --write-labels "$M/$l" "$W/in.vti" "$W/o2.vtm" 2> "$W/err"
  [ $? -eq 2 ] && grep -q "no space left on device while writing '$M/$l'" "$W/err" || fail "labels $l: $(cat "$W/err")"
  [ ! -e "$W/o2.vtm" ] && [ ! -e "$W/o2" ] || fail "labels $l: the meshes appeared although the labels failed"
done
rm -f "$M/filler"
[ "$(cat "$M/keep.txt")" = "the user's file" ] || fail "an existing file changed"
# An existing output is replaced only by a complete one: a failed run keeps the old .vtm.
"$MM" --quiet --no-smooth "$W/in.vti" "$W/ok.vtm" || fail "ok run"
cp "$W/ok.vtm" "$M/old.vtm"
"$MM" --quiet --no-smooth "$W/in.vti" "$M/old.vtm" 2> /dev/null && fail "old.vtm: expected a failure"
cmp -s "$W/ok.vtm" "$M/old.vtm" || fail "the old .vtm changed after a failed run"
echo "full disk OK"
