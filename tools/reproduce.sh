#!/usr/bin/env bash
# Regenerates every number, table and figure of the paper reproduction into OUT/reproduce and the
# doc page doc/reproduction.md (+ doc/images/). Usage: tools/reproduce.sh BUILD_DIR OUT_DIR PYTHON
set -euo pipefail
BUILD="$1"; OUT="$2/reproduce"; PY="${3:-/usr/bin/python3}"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
RUNNER="$BUILD/bin/tutorial-nmpc-quadrotor"
# Each flight is a run folder of the runner (reused run after run under the programs' output policy), the report a
# folder of make_report.py's own (tools/safe_output.py): nothing is deleted here.
mkdir -p "$OUT"

fly() { # name scenario controller [--set ...]
  local name="$1" scenario="$2" controller="$3"; shift 3
  echo "[reproduce] $name" >&2
  "$RUNNER" --scenario "$scenario" --controller "$controller" --out "$OUT/$name" --no-plots "$@" > /dev/null
}

for s in stationary moving gate experiment; do
  fly "nmpc-$s" "$s" nmpc
  fly "ibvs-$s" "$s" ibvs
done
# The indoor experiment with the camera image rendered and the tag detected every step.
fly "nmpc-experiment-apriltag" experiment nmpc --target apriltag
fly "ibvs-experiment-apriltag" experiment ibvs --target apriltag
# The paper's constraints alone: the safety-distance row, beside any of them by default, is off here.
for c in ttc distance none; do
  fly "ttc-compare-$c" stationary nmpc --set constraint=$c --set nmpc_safety_weight=0
done
for v in actual virtual off; do
  fly "visibility-$v" moving nmpc --set visibility=$v
done

"$PY" "$ROOT/tools/make_report.py" --runs "$OUT" --doc "$ROOT/doc"
echo "[reproduce] report: $OUT/report/report.md, doc page: doc/reproduction.md" >&2
