#!/usr/bin/env bash
# The filters under MPI (issue 18 item 1): run TestMPI.py's pipelines with pvbatch on 1 rank, under
# `mpirun -np 2 pvbatch`, and on `mpirun -np 2 pvserver` from a pvpython client, and compare what
# the two ranks output together, each way, with the serial result (blocks, names, cells per
# block, point and connectivity digests, table rows).
# Usage: TestMPI.sh MPIRUN PVBATCH PLUGIN.so. Without mpirun or pvbatch: skipped (exit 77), or
# failed when MM_REQUIRE_ALL_TESTS=1 (CI sets it).
set -u
MPIRUN=$1
PVBATCH=$2
PLUGIN=$3
if [ ! -x "$MPIRUN" ] || [ ! -x "$PVBATCH" ]; then
  if [ "${MM_REQUIRE_ALL_TESTS:-0}" = 1 ]; then
    echo "FAIL: mpirun or pvbatch missing (MM_REQUIRE_ALL_TESTS=1)"; exit 1
  fi
  echo "SKIP: mpirun ('$MPIRUN') or pvbatch ('$PVBATCH') missing"; exit 77
fi
HERE=$(cd "$(dirname "$0")" && pwd)
DIR=$(mktemp -d /tmp/mmTestMPI-XXXXXX)
trap 'rm -rf "$DIR"' EXIT
MPI=("$MPIRUN" --allow-run-as-root --oversubscribe)
"$PVBATCH" "$HERE/TestMPI.py" prepare "$DIR" || { echo "FAIL: prepare"; exit 1; }
for n in 1 2; do
  "${MPI[@]}" -np $n "$PVBATCH" --symmetric "$HERE/TestMPI.py" run "$PLUGIN" "$DIR" np$n ||
    { echo "FAIL: the run on $n ranks"; exit 1; }
done
/usr/bin/python3 "$HERE/TestMPI.py" compare "$DIR" np1 np2 || { echo "FAIL: pvbatch, 2 ranks"; exit 1; }
# pvserver on 2 ranks (beside pvbatch), a free port, the client in pvpython.
BIN=$(dirname "$PVBATCH")
PORT=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"${MPI[@]}" -np 2 "$BIN/pvserver" --server-port="$PORT" > "$DIR/server.log" 2>&1 &
SERVER=$!
trap 'kill $SERVER 2>/dev/null; rm -rf "$DIR"' EXIT
for _ in $(seq 1 120); do
  grep -q "Accepting connection" "$DIR/server.log" && break
  kill -0 $SERVER 2>/dev/null || break
  sleep 0.5
done
grep -q "Accepting connection" "$DIR/server.log" || { echo "FAIL: pvserver did not start"; cat "$DIR/server.log"; exit 1; }
timeout 600 "$BIN/pvpython" "$HERE/TestMPI.py" client "$PLUGIN" "$DIR" server "$PORT" ||
  { echo "FAIL: the pvserver client"; cat "$DIR/server.log"; exit 1; }
wait $SERVER
/usr/bin/python3 "$HERE/TestMPI.py" compare "$DIR" np1 server || { echo "FAIL: pvserver, 2 ranks"; exit 1; }
