#!/usr/bin/env bash
# ./run demo calls: tools/demo.sh BUILD_DIR OUT_DIR PYTHON
# Runs the classical IBVS example (vpFeatureSphereSO3 vs vpFeaturePoint) into OUT_DIR/example and draws its figure.
set -euo pipefail
BUILD_DIR="${1:?usage: demo.sh BUILD_DIR OUT_DIR PYTHON}"
OUT_DIR="${2:?usage: demo.sh BUILD_DIR OUT_DIR PYTHON}"
PY="${3:-/usr/bin/python3}"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

mkdir -p "$OUT_DIR/example"
"$BUILD_DIR/bin/servoSimuSphereSO3FourPointsCamVelocity" --out "$OUT_DIR/example"
"$PY" "$ROOT/tools/plot_example_trajectories.py" "$OUT_DIR/example"
echo "[demo] example outputs: $OUT_DIR/example (metrics.json, trajectory.csv, image_trajectories.png)"
