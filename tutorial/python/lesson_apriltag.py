#!/usr/bin/env python3
"""Lesson 2: detect the AprilTag on the frames of a recorded sequence (data/gate) from Python.

Each PNG is read as a uint8 array (H, W), AprilTagFeatureDetector returns the tag's centre, bearing and ranges,
build_feature() the spherical feature a controller takes. Plots the detected centre against the recorded truth.

    PYTHONPATH=build/python python3 tutorial/python/lesson_apriltag.py --sequence data/gate --out out/python-apriltag
"""
import argparse
import os
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import vispnmpc  # noqa: E402

SOURCE = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(SOURCE / "tools"))
from safe_output import Folder, figure_bytes, run_script  # noqa: E402  (the programs' output-folder policy)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sequence", default=str(SOURCE / "data/gate"), help="recorded sequence folder")
    parser.add_argument("--out", default="out/python-apriltag", help="output folder of the figure")
    args = parser.parse_args()
    out = Folder.claim(args.out, "lesson_apriltag.py")  # a new folder, or this lesson's previous output

    seq = vispnmpc.AprilTagSequence(args.sequence)
    options = vispnmpc.AprilTagDetectorOptions()
    options.useRoi = True  # search around the last detection first
    detector = vispnmpc.AprilTagFeatureDetector(seq.camera_parameters, seq.tag_size, options)
    rows = []  # frame, detected u, v, range, true u, v, range
    for k in range(seq.nb_frames):
        image = seq.read_frame(k)  # uint8 (H, W)
        truth = seq.state(k)
        d = detector.detect_id(image, seq.tag_id)
        if d is None:
            rows.append((k, np.nan, np.nan, np.nan, truth["true_u"], truth["true_v"], truth["true_range"]))
            continue
        s = detector.build_feature(d)  # bearing of the centre, range from the tag pose
        rows.append((k, d.centre[0], d.centre[1], s.range, truth["true_u"], truth["true_v"], truth["true_range"]))
    rows = np.array(rows)
    ok = np.isfinite(rows[:, 1])
    pixel_error = np.hypot(rows[ok, 1] - rows[ok, 4], rows[ok, 2] - rows[ok, 5])
    range_error = np.abs(rows[ok, 3] - rows[ok, 6]) / rows[ok, 6]

    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(rows[:, 4], rows[:, 5], "k-", lw=1, label="recorded truth")
    ax[0].plot(rows[ok, 1], rows[ok, 2], "r.", ms=3, label="detected centre")
    ax[0].set_xlim(0, seq.width)
    ax[0].set_ylim(seq.height, 0)
    ax[0].set_aspect("equal")
    ax[0].set_xlabel("u [px]")
    ax[0].set_ylabel("v [px]")
    ax[0].legend()
    ax[1].plot(rows[:, 0] * seq.dt, rows[:, 6], "k-", lw=1, label="true range")
    ax[1].plot(rows[ok, 0] * seq.dt, rows[ok, 3], "r.", ms=3, label="range from the pose")
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("range [m]")
    ax[1].legend()
    fig.tight_layout()
    out.write("apriltag_detections.png", figure_bytes(fig, dpi=90))
    print("%s: %d of %d frames detected, centre error median %.2f px, range error median %.2f %%, figure %s"
          % (args.sequence, ok.sum(), len(rows), np.median(pixel_error), 100 * np.median(range_error),
             os.path.join(out.path, "apriltag_detections.png")))
    if ok.sum() < len(rows) // 2 or np.median(pixel_error) > 2.0:
        raise SystemExit("the tag was not detected as recorded")


if __name__ == "__main__":
    sys.exit(run_script(main))
