#!/usr/bin/env python3
"""Figures of one simulated flight (tutorial-nmpc-quadrotor): DIR/log.csv + DIR/metrics.json -> DIR/*.png.

  image_plane.png     target in the real image, coloured by vehicle speed, image and image bound drawn (paper fig. 5)
  trajectory.png      3D and top-view trajectories of the vehicle and the target (paper fig. 6)
  attitude_speed.png  roll, pitch and speed over time (paper fig. 7)

Usage: /usr/bin/python3 tools/plot_flight.py DIR   (needs Debian's python3-matplotlib)
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from safe_input import open_text  # noqa: E402
from safe_output import run_script, save_figure  # noqa: E402


def load(out_dir):
    with open_text(os.path.join(out_dir, "log.csv")) as f:
        rows = list(csv.DictReader(f))
    cols = {k: [float(r[k]) for r in rows] for k in rows[0].keys()} if rows else {}
    with open_text(os.path.join(out_dir, "metrics.json")) as f:
        metrics = json.load(f)
    return cols, metrics


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    out_dir = sys.argv[1]
    c, m = load(out_dir)
    if not c:
        print("plot_flight.py: empty log", file=sys.stderr)
        return 1
    p = m["parameters"]
    w, h, bw, bh = p["image_w"], p["image_h"], p["bound_w"], p["bound_h"]
    speed = [math.sqrt(a * a + b * b + d * d) for a, b, d in zip(c["vx"], c["vy"], c["vz"])]
    title = "%s / %s" % (m["scenario"], m["controller"])

    # Image plane: true projection of the target (only the steps where it is in front of the camera).
    fig, ax = plt.subplots(figsize=(7.5, 5))
    idx = [i for i, f in enumerate(c["true_in_front"]) if f > 0.5]
    sc = ax.scatter([c["true_u"][i] for i in idx], [c["true_v"][i] for i in idx], c=[speed[i] for i in idx],
                    cmap="viridis", s=8)
    fig.colorbar(sc, ax=ax, label="vehicle speed [m/s]")
    ax.add_patch(plt.Rectangle((0, 0), w, h, fill=False, color="k", lw=1.5, label="image"))
    ax.add_patch(plt.Rectangle(((w - bw) / 2, (h - bh) / 2), bw, bh, fill=False, color="r", ls="--", lw=1.5,
                               label="image bound"))
    ax.set_xlim(-0.25 * w, 1.25 * w)
    ax.set_ylim(1.25 * h, -0.25 * h)  # image rows grow downwards
    ax.set_aspect("equal")
    ax.set_xlabel("u [px]")
    ax.set_ylabel("v [px]")
    ax.set_title("%s: target in the image (in bound %.1f %%)" % (title, 100 * m["in_bound_fraction"]))
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    save_figure(fig, out_dir, "image_plane.png", dpi=110)
    plt.close(fig)

    # Trajectories: 3D and top view.
    fig = plt.figure(figsize=(12, 5))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax3.plot(c["x"], c["y"], c["z"], label="vehicle")
    ax3.plot(c["target_x"], c["target_y"], c["target_z"], "r--", label="target")
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    zs = c["z"] + c["target_z"]
    ax3.set_zlim(min(zs) - 1.0, max(zs) + 1.0)
    ax3.legend()
    ax3.set_title(title + ": 3D")
    ax2 = fig.add_subplot(1, 2, 2)
    sc = ax2.scatter(c["x"], c["y"], c=speed, cmap="viridis", s=6, label="vehicle")
    ax2.plot(c["target_x"], c["target_y"], "r--", label="target")
    step = max(1, len(c["t"]) // 20)
    for i in range(0, len(c["t"]), step):  # heading arrows
        ax2.arrow(c["x"][i], c["y"][i], 0.6 * math.cos(c["yaw"][i]), 0.6 * math.sin(c["yaw"][i]), head_width=0.15,
                  color="gray", alpha=0.6)
    fig.colorbar(sc, ax=ax2, label="speed [m/s]")
    ax2.set_aspect("equal", adjustable="box")
    ax2.set_xlabel("x [m]")
    ax2.set_ylabel("y [m]")
    ax2.set_title("top view")
    ax2.legend()
    fig.tight_layout()
    save_figure(fig, out_dir, "trajectory.png", dpi=110)
    plt.close(fig)

    # Roll, pitch, speed, range over time.
    fig, axs = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    axs[0].plot(c["t"], [math.degrees(a) for a in c["roll"]], label="roll")
    axs[0].plot(c["t"], [math.degrees(a) for a in c["pitch"]], label="pitch")
    axs[0].set_ylabel("angle [deg]")
    axs[0].legend()
    axs[0].set_title(title)
    axs[1].plot(c["t"], speed)
    axs[1].set_ylabel("speed [m/s]")
    axs[2].plot(c["t"], c["true_range"], label="range")
    axs[2].axhline(p["r_star"], color="r", ls="--", label="r*")
    axs[2].set_ylabel("range [m]")
    axs[2].set_xlabel("t [s]")
    axs[2].legend()
    for a in axs:
        a.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, out_dir, "attitude_speed.png", dpi=110)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(run_script(main))
