#!/usr/bin/env bash
# Regenerates the committed AprilTag image sequences in data/ (deterministic: same bytes for the same build).
#   tools/record_sequences.sh [BUILD_DIR] [DATA_DIR]
# gate:      the gate scenario (doc/simulator.md), classical IBVS baseline, 8 s at 20 Hz.
# fast-pass: the moving (S path) scenario with the IBVS tilt limit raised to 40 deg, 6 s at 20 Hz: roll and pitch
#            above 40 deg, the tag leaves the image several times (outages).
# Both: 376x240 grayscale (the 752x480 camera at half resolution, intrinsics scaled), 36h11 tag id 0 with a 0.5 m
# black border on a 0.75 m white square, generated background (compresses better than a photo).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${1:-$ROOT/build}"
DATA_DIR="${2:-$ROOT/data}"
REC="$BUILD_DIR/bin/tutorial-apriltag-record-sequence"
[ -x "$REC" ] || { echo "missing $REC (build the target tutorial-apriltag-record-sequence)" >&2; exit 1; }
# The camera of the recordings: 752x480 with fx = fy = 376 (recorded at half resolution: 188).
COMMON=(--controller ibvs --scale 2 --tag-size 0.5 --background generated --seed 1 --set fx=376 --set fy=376)
# Each sequence folder carries the recorder's run record: the recorder reuses it (and removes only the files it
# recorded) under the programs' output policy; nothing is deleted here.
"$REC" --scenario gate --out "$DATA_DIR/gate" --duration 8 "${COMMON[@]}"
"$REC" --scenario moving --out "$DATA_DIR/fast-pass" --duration 6 --set ibvs_max_tilt_deg=40 "${COMMON[@]}"
