#!/usr/bin/env python3
"""Figure of servoSimuSphereSO3FourPointsCamVelocity and servoSimuSphereSO3FourPointsNMPCCamVelocity: image
trajectories of the four points, camera retreat and task error, for each controller in trajectory.csv (classical
vpServo with vpFeatureSphereSO3 / vpFeaturePoint, vpServoNMPCCamera); the image bound when metrics.json gives one.

Usage: plot_example_trajectories.py DIR   (reads DIR/trajectory.csv and DIR/metrics.json, writes DIR/image_trajectories.png
and enters it in the example's run record, so that the example's next run into DIR replaces it)
Needs Debian's python3-matplotlib (/usr/bin/python3).
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from safe_input import open_text  # noqa: E402
from safe_output import run_script, save_figure  # noqa: E402

WIDTH, HEIGHT = 640, 480
STYLE = {"sphere": ("tab:blue", "vpFeatureSphereSO3"), "point": ("tab:red", "vpFeaturePoint"),
         "nmpc": ("tab:purple", "vpServoNMPCCamera")}
# The NMPC example labels the classical controllers as such.
STYLE_NMPC = {"sphere": ("tab:blue", "vpServo + vpFeatureSphereSO3"), "point": ("tab:red", "vpServo + vpFeaturePoint"),
              "nmpc": ("tab:purple", "vpServoNMPCCamera + vpFeatureSphereSO3")}


def load(path):
    rows = {}
    with open_text(path) as f:
        for r in csv.DictReader(f):
            rows.setdefault(r["feature"], []).append({k: (v if k == "feature" else float(v)) for k, v in r.items()})
    return rows


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    out = sys.argv[1]
    rows = load(os.path.join(out, "trajectory.csv"))
    with open_text(os.path.join(out, "metrics.json")) as f:
        metrics = json.load(f)

    style = STYLE_NMPC if "nmpc" in rows else STYLE
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    ax = axes[0]
    bound = metrics.get("scenario", {}).get("image_bound_px")
    if bound:
        u0, u1, v0, v1 = bound
        ax.plot([u0, u1, u1, u0, u0], [v0, v0, v1, v1, v0], "k--", lw=0.8, label="image bound")
    for name, data in rows.items():
        color, label = style.get(name, ("k", name))
        for i in range(4):
            u = [d[f"u{i}"] for d in data]
            v = [d[f"v{i}"] for d in data]
            dashed = name == "nmpc"  # drawn over the classical sphere run, which it often follows closely
            ax.plot(u, v, color=color, lw=2.0 if dashed else 1.5, ls="--" if dashed else "-", zorder=3 if dashed else 2,
                    label=label if i == 0 else None)
            if not math.isnan(u[0]):
                ax.plot(u[0], v[0], "o", color=color, ms=5)
            if not math.isnan(u[-1]):
                ax.plot(u[-1], v[-1], "x", color="tab:green", ms=9, mew=2)
    ax.set_xlim(0, WIDTH)
    ax.set_ylim(HEIGHT, 0)
    ax.set_aspect("equal")
    ax.set_xlabel("u (px)")
    ax.set_ylabel("v (px)")
    ax.set_title("Image trajectories (o: start, x: end)")
    ax.legend(loc="lower right", fontsize=7)

    ax = axes[1]
    for name, data in rows.items():
        color, label = style.get(name, ("k", name))
        ax.plot([d["t"] for d in data], [d["retreat_m"] for d in data], color=color,
                label=f"{label} (max {metrics[name]['max_retreat_m']:.3f} m)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("retreat along initial optical axis (m)")
    ax.set_title("Camera retreat")
    ax.legend(fontsize=7)

    ax = axes[2]
    for name, data in rows.items():
        color, label = style.get(name, ("k", name))
        ax.semilogy([d["t"] for d in data], [max(d["error"], 1e-12) for d in data], color=color,
                    label=f"{label} ({metrics[name]['iterations']} it.)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|e| (task error norm)")
    ax.set_title("Task error")
    ax.legend(fontsize=7)

    rot = metrics.get("scenario", {}).get("rotation_deg")
    fig.suptitle(metrics.get("scenario", {}).get("title", f"Classical IBVS, 4 points, {rot} deg about the optical axis"))
    fig.tight_layout()
    path = os.path.join(out, "image_trajectories.png")
    save_figure(fig, out, "image_trajectories.png", dpi=110)  # entered in the example's run record
    print(f"Wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(run_script(main))
