#!/usr/bin/env python3
"""Success rate vs camera noise, dropouts and latency from nmpc-montecarlo output.

usage: /usr/bin/python3 tools/plot_montecarlo.py DIR [DIR ...] [--out FILE]
Each DIR holds runs.csv (and summary.json); several DIRs (e.g. ibvs and nmpc with the same seed) are overlaid.
Writes DIR/success_vs_noise.png for the first DIR unless --out is given.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from montecarlo_runs import campaign_arguments, load_campaign  # noqa: E402
from safe_output import figure_bytes, run_script, write_file  # noqa: E402

PANELS = [("pixel_noise", "pixel noise sigma [px]", [0, 0.5, 1.0, 1.5, 2.0]),
          ("range_noise", "relative range noise sigma", [0, 0.025, 0.05, 0.075, 0.1]),
          ("dropout", "dropout fraction", [0, 0.075, 0.15, 0.225, 0.3]),
          ("latency_steps", "latency [steps]", [-0.5, 0.5, 1.5, 2.5])]


def load(d):
    name, rows, summary = load_campaign(d)
    if summary.get("disturbances") is False:
        name += ", no disturbances"
    return name, rows


def binned(rows, key, edges):
    xs, ys, ns = [], [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = [r for r in rows if lo <= float(r[key]) < hi or (hi == edges[-1] and float(r[key]) == hi)]
        if not sel:
            continue
        xs.append(0.5 * (lo + hi))
        ys.append(sum(int(r["success"]) for r in sel) / len(sel))
        ns.append(len(sel))
    return xs, ys, ns


def main(argv):
    out, dirs, data = campaign_arguments(argv, "--out", load)
    if data is None:
        print(__doc__)
        return 2
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for ax, (key, label, edges) in zip(axes.flat, PANELS):
        for name, rows in data:
            xs, ys, ns = binned(rows, key, edges)
            ax.plot(xs, ys, "o-", label="%s (%d runs)" % (name, len(rows)))
            for x, y, n in zip(xs, ys, ns):
                ax.annotate(str(n), (x, y), textcoords="offset points", xytext=(0, 5), fontsize=7, ha="center")
        ax.set_xlabel(label)
        ax.set_ylabel("success rate")
        ax.set_ylim(-0.05, 1.1)
        ax.grid(True, alpha=0.3)
    axes.flat[0].legend(loc="lower left", fontsize=8)
    fig.suptitle("Monte-Carlo success (visible >= 99 % of steps and second-half mean range error <= 0.3 m); "
                 "numbers = runs per bin", fontsize=9)
    fig.tight_layout()
    # A figure of several campaigns wherever the user asks (never over a file the project did not write), else into
    # the campaign folder (its run record).
    path = out if out else os.path.join(dirs[0], "success_vs_noise.png")
    write_file(path, figure_bytes(fig, dpi=110))
    print("wrote", path)
    return 0


if __name__ == "__main__":
    sys.exit(run_script(main, sys.argv[1:]))
