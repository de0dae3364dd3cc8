#!/usr/bin/env bash
# ./run demo calls: tools/demo.sh BUILD_DIR OUT_DIR PYTHON
# 1. The main job: the stationary scenario (doc/simulator.md) flown by the NMPC and by the classical IBVS
#    baseline, with their figures and the comparison figure, into OUT_DIR/demo.
# 2. The classical IBVS example (vpFeatureSphereSO3 vs vpFeaturePoint, 150 deg about the optical axis) into
#    OUT_DIR/example.
set -euo pipefail
BUILD_DIR="${1:?usage: demo.sh BUILD_DIR OUT_DIR PYTHON}"
OUT_DIR="${2:?usage: demo.sh BUILD_DIR OUT_DIR PYTHON}"
PY="${3:-/usr/bin/python3}"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# Every output folder is a program's run folder (reused run after run under the programs' output policy); the figures
# the scripts add are entered in its run record (tools/safe_output.py), so nothing is deleted here.
DEMO="$OUT_DIR/demo"
mkdir -p "$DEMO"
for c in nmpc ibvs; do
  "$BUILD_DIR/bin/tutorial-nmpc-quadrotor" --scenario stationary --controller "$c" --out "$DEMO/$c-stationary"
done
"$PY" "$ROOT/tools/make_report.py" --compare "$DEMO/nmpc-stationary" "$DEMO/ibvs-stationary" \
  --png "$DEMO/nmpc-stationary/compare_stationary.png"

"$BUILD_DIR/bin/servoSimuSphereSO3FourPointsCamVelocity" --out "$OUT_DIR/example"
"$PY" "$ROOT/tools/plot_example_trajectories.py" "$OUT_DIR/example"

"$BUILD_DIR/bin/servoSimuSphereSO3FourPointsNMPCCamVelocity" --out "$OUT_DIR/example-nmpc"
"$PY" "$ROOT/tools/plot_example_trajectories.py" "$OUT_DIR/example-nmpc"

echo "[demo] stationary scenario, NMPC vs IBVS: $DEMO (metrics.json, log.csv, figures; the comparison:"
echo "       $DEMO/nmpc-stationary/compare_stationary.png)"
echo "[demo] classical IBVS example, sphere vs point feature: $OUT_DIR/example"
echo "[demo] eye-in-hand NMPC example, vpServoNMPCCamera vs classical sphere and point IBVS: $OUT_DIR/example-nmpc"
