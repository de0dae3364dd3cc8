#!/usr/bin/env python3
"""Figure of servoSimuSphereSO3FourPointsCamVelocity: image trajectories of the four points, camera retreat and
task error, for vpFeatureSphereSO3 and vpFeaturePoint.

Usage: plot_example_trajectories.py DIR   (reads DIR/trajectory.csv and DIR/metrics.json, writes DIR/*.png)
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

WIDTH, HEIGHT = 640, 480
STYLE = {"sphere": ("tab:blue", "vpFeatureSphereSO3"), "point": ("tab:red", "vpFeaturePoint")}


def load(path):
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.setdefault(r["feature"], []).append({k: (v if k == "feature" else float(v)) for k, v in r.items()})
    return rows


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    out = sys.argv[1]
    rows = load(os.path.join(out, "trajectory.csv"))
    with open(os.path.join(out, "metrics.json")) as f:
        metrics = json.load(f)

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    ax = axes[0]
    for name, data in rows.items():
        color, label = STYLE.get(name, ("k", name))
        for i in range(4):
            u = [d[f"u{i}"] for d in data]
            v = [d[f"v{i}"] for d in data]
            ax.plot(u, v, color=color, lw=1.5, label=label if i == 0 else None)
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
    ax.legend(loc="lower right")

    ax = axes[1]
    for name, data in rows.items():
        color, label = STYLE.get(name, ("k", name))
        ax.plot([d["t"] for d in data], [d["retreat_m"] for d in data], color=color,
                label=f"{label} (max {metrics[name]['max_retreat_m']:.3f} m)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("retreat along initial optical axis (m)")
    ax.set_title("Camera retreat")
    ax.legend()

    ax = axes[2]
    for name, data in rows.items():
        color, label = STYLE.get(name, ("k", name))
        ax.semilogy([d["t"] for d in data], [max(d["error"], 1e-12) for d in data], color=color,
                    label=f"{label} ({metrics[name]['iterations']} it.)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|e| (task error norm)")
    ax.set_title("Task error")
    ax.legend()

    rot = metrics.get("scenario", {}).get("rotation_deg")
    fig.suptitle(f"Classical IBVS, 4 points, {rot} deg about the optical axis")
    fig.tight_layout()
    path = os.path.join(out, "image_trajectories.png")
    fig.savefig(path, dpi=110)
    print(f"Wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
