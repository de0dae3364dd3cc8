#!/usr/bin/env python3
"""Operating envelope from nmpc-montecarlo --envelope output: success rate per cell (target acceleration x relative
range noise) for every controller, and success vs target acceleration with all controllers on the same axes.

usage: /usr/bin/python3 tools/plot_envelope.py DIR [DIR ...] [--out-dir OUT]
Each DIR holds the runs.csv (and summary.json) of one controller's envelope sweep. Writes envelope_heatmap.png and
envelope_success.png into the first DIR (under its output-folder policy), or into OUT when given (a folder of figures
of several sweeps, e.g. out/envelope), and prints the success table (and, per controller and motion, the largest
acceleration up to which every level keeps success >= 0.9).
"""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from montecarlo_runs import campaign_arguments, load_campaign  # noqa: E402
from safe_output import Folder, figure_bytes, run_script  # noqa: E402

# The grid of mcEnvelopeCells() (apps/montecarlo/mcFlight.cpp).
ACCELERATIONS = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
RANGE_NOISES = [0.0, 0.04, 0.08]
MOTIONS = [("gate", "gate: along the line of sight"), ("moving", "S path: across the line of sight")]
THRESHOLD = 0.9
# The physical limits of the default vehicle and camera (doc/robustness.md, "Physical limit"): along the line of
# sight g tan(beta_v), tan(beta_v) = (bound_h / 2) / f_y = 168 / 448.1; across it the tilt limit's g tan(45 deg).
GRAVITY = 9.81  # vpStandardGravity of <visp3/vispnmpc_config.h>
LIMITS = [(GRAVITY * 168.0 / 448.1, "along", "tab:red"), (GRAVITY * math.tan(math.radians(45.0)), "across", "tab:purple")]


def nearest(levels, x):
    return min(levels, key=lambda v: abs(v - x))


def acceleration(row):
    """Peak target acceleration of a run [m/s^2]: gate v^2 / A, S path A (2 pi / T)^2."""
    a, v = float(row["target_amplitude"]), float(row["target_speed"])
    if row["scenario"] == "gate":
        return v * v / a
    return a * (2.0 * math.pi / float(row["target_period"])) ** 2


def load(d):
    name, rows, _ = load_campaign(d)
    cells = {}
    for r in rows:
        if r["scenario"] not in ("gate", "moving"):
            continue
        key = (r["scenario"], nearest(ACCELERATIONS, acceleration(r)), nearest(RANGE_NOISES, float(r["range_noise"])))
        s, n = cells.get(key, (0, 0))
        cells[key] = (s + int(r["success"]), n + 1)
    collisions = sum(int(r["collision"]) for r in rows)
    min_range = min((float(r["min_range_m"]) for r in rows if r["crashed"] == "0"), default=float("nan"))
    return name, cells, len(rows), collisions, min_range


def rate(cells, motion, a, noise=None):
    keys = [k for k in cells if k[0] == motion and k[1] == a and (noise is None or k[2] == noise)]
    s = sum(cells[k][0] for k in keys)
    n = sum(cells[k][1] for k in keys)
    return (s / n if n else float("nan")), n


def edge(cells, motion):
    """Largest acceleration level up to which every level has success >= THRESHOLD (0 if the first fails)."""
    last = 0.0
    for a in ACCELERATIONS:
        r, n = rate(cells, motion, a)
        if not n or r < THRESHOLD:
            break
        last = a
    return last


def main(argv):
    out_dir, dirs, data = campaign_arguments(argv, "--out-dir", load)
    if data is None:
        print(__doc__)
        return 2

    # Heat maps: one row per controller, one column per motion.
    fig, axes = plt.subplots(len(data), 2, figsize=(10, 2.4 * len(data) + 0.8), squeeze=False,
                             constrained_layout=True)
    for row, (name, cells, runs, collisions, _) in enumerate(data):
        for col, (motion, label) in enumerate(MOTIONS):
            ax = axes[row][col]
            grid = [[rate(cells, motion, a, z)[0] for a in ACCELERATIONS] for z in RANGE_NOISES]
            im = ax.imshow(grid, origin="lower", aspect="auto", vmin=0.0, vmax=1.0, cmap="RdYlGn",
                           extent=(0.5, len(ACCELERATIONS) + 0.5, -0.5, len(RANGE_NOISES) - 0.5))
            for i, z in enumerate(RANGE_NOISES):
                for j, a in enumerate(ACCELERATIONS):
                    r, n = rate(cells, motion, a, z)
                    if n:
                        ax.text(j + 1, i, "%.2f\n(%d)" % (r, n), ha="center", va="center", fontsize=7)
            ax.set_xticks(range(1, len(ACCELERATIONS) + 1))
            ax.set_xticklabels(["%g" % a for a in ACCELERATIONS])
            ax.set_yticks(range(len(RANGE_NOISES)))
            ax.set_yticklabels(["%g" % z for z in RANGE_NOISES])
            if row == len(data) - 1:
                ax.set_xlabel("peak target acceleration [m/s^2]")
            if col == 0:
                ax.set_ylabel("range noise sigma")
            ax.set_title("%s, %s" % (name, label), fontsize=9)
    fig.colorbar(im, ax=axes, shrink=0.6, label="success rate")
    fig.suptitle("Success per cell (visible >= 99 % of steps, second-half mean range error <= 0.3 m), "
                 "(runs per cell)", fontsize=9)

    # Success vs acceleration, every controller on the same axes.
    fig2, ax2 = plt.subplots(figsize=(8, 4.5))
    for name, cells, runs, collisions, _ in data:
        for motion, label in MOTIONS:
            xs = [a for a in ACCELERATIONS if rate(cells, motion, a)[1]]
            ys = [rate(cells, motion, a)[0] for a in xs]
            ax2.plot(xs, ys, "o-" if motion == "gate" else "s--",
                     label="%s, %s (%d runs, %d collisions)" % (name, label.split(":")[0], runs, collisions))
    ax2.axhline(THRESHOLD, color="grey", lw=0.8, ls=":")
    for a, side, colour in LIMITS:
        ax2.axvline(a, color=colour, lw=1, ls="-.", label="physical limit %s the line of sight, %.2f m/s^2" % (side, a))
    ax2.set_xlabel("peak target acceleration [m/s^2] (gate: along the line of sight; S path: across it)")
    ax2.set_ylabel("success rate (all range noise levels)")
    ax2.set_ylim(-0.05, 1.05)
    ax2.grid(True, alpha=0.3)
    ax2.legend(fontsize=7, loc="lower left")
    fig2.tight_layout()

    # Figures of several sweeps: into a folder of this script's own; else into the sweep's folder (its run record).
    folder = Folder.claim(out_dir, "plot_envelope.py") if out_dir else Folder.existing(dirs[0])
    for f, fname in ((fig, "envelope_heatmap.png"), (fig2, "envelope_success.png")):
        folder.write(fname, figure_bytes(f, dpi=110))
        print("wrote", os.path.join(folder.path, fname))
    folder.close()

    for name, cells, runs, collisions, min_range in data:
        print("%s: %d runs, %d collisions, min range %.2f m" % (name, runs, collisions, min_range))
        for motion, label in MOTIONS:
            line = " ".join("%g:%.2f" % (a, rate(cells, motion, a)[0]) for a in ACCELERATIONS)
            print("  %s: success by acceleration %s; >= %.1f up to %g m/s^2" % (motion, line, THRESHOLD,
                                                                                 edge(cells, motion)))
    return 0


if __name__ == "__main__":
    sys.exit(run_script(main, sys.argv[1:]))
