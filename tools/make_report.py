#!/usr/bin/env python3
"""Builds the reproduction report (tables + comparison figures) from the runs written by tools/reproduce.sh.

Usage: make_report.py --runs OUT/reproduce --doc doc
Writes OUT/reproduce/report/ (report.md and the figures; a folder of this script's own, tools/safe_output.py) and
regenerates doc/reproduction.md with copies of the figures in doc/images/. Every number comes from the runs' metrics.json / log.csv; nothing is typed in except the paper's
published values, which are labelled as such.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from safe_input import open_text, read_input  # noqa: E402
from safe_output import Folder, figure_bytes, replace_project_file, run_script, write_file  # noqa: E402

PAPER = {  # values printed in the paper (Qin, Yu, Liu), for reference only
    "stationary": {"max_pitch_deg": 26.78, "max_speed_mps": 6.88},
    "moving": {"max_roll_deg": 41.62, "max_pitch_deg": 24.26, "max_speed_mps": 6.15},
    "ttc": {"ttc": 0.02, "distance": 0.55, "none": 0.82, "min_max_speed_mps": 6.0},
    # The real indoor experiment (moving gate, 5 m x 4.3 m x 3 m room), flown with the paper's NMPC only.
    "experiment": {"max_roll_deg": 14.93, "max_pitch_deg": 11.99, "max_speed_mps": 1.92},
}
NOT_IN_PAPER = "not in the paper"
METRICS = ["visible_fraction", "in_bound_fraction", "max_speed_mps", "max_roll_deg", "max_pitch_deg", "overshoot_m",
           "final_range_error_m", "settle_time_s", "min_range_m", "nan_commands", "solve_ms_median", "solve_ms_p99",
           "range_error_mean_m", "range_error_max_m", "image_error_rms_px", "terminal_pitch_variation_deg",
           "terminal_pitch_oscillation_deg", "room_violations"]
# The terminal stage of the approach (doc/simulator.md, metrics): what the TTC comparison is about.
TERMINAL = ["overshoot_m", "min_range_m", "max_speed_mps", "max_pitch_deg", "terminal_pitch_variation_deg",
            "terminal_pitch_oscillation_deg", "visible_fraction", "in_bound_fraction"]
SCENARIOS = ("stationary", "moving", "gate", "experiment")
# Tracking over the second half of the flight (doc/simulator.md, metrics).
TRACKING = ["range_error_mean_m", "range_error_max_m", "image_error_rms_px", "min_range_m", "visible_fraction"]


def png(fig):
    """The figure as PNG bytes (closed)."""
    fig.tight_layout()
    data = figure_bytes(fig, dpi=110)
    plt.close(fig)
    return data


def load(runs, name):
    d = os.path.join(runs, name)
    with open_text(os.path.join(d, "metrics.json")) as f:
        m = json.load(f)
    with open_text(os.path.join(d, "log.csv")) as f:
        rows = list(csv.DictReader(f))
    log = {k: [float(r[k]) for r in rows] for k in rows[0].keys()}
    return m, log


def fmt(v, nd=3):
    if v is None:
        return "never"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if abs(v) >= 100:
            return f"{v:.1f}"
        return f"{v:.{nd}f}"
    return str(v)


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(fmt(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def tracking_error(m, log, skip_s=2.0):
    """Mean |r_true - r*| after the first skip_s seconds (gate tracking error)."""
    r_star = m["parameters"]["r_star"]
    err = [abs(r - r_star) for t, r in zip(log["t"], log["true_range"]) if t >= skip_s]
    return sum(err) / len(err) if err else float("nan")


def image_box(ax, p):
    w, h = p["image_w"], p["image_h"]
    bw, bh = p["bound_w"], p["bound_h"]
    ax.add_patch(plt.Rectangle((0, 0), w, h, fill=False, color="k", lw=1.0, label="image"))
    ax.add_patch(plt.Rectangle(((w - bw) / 2, (h - bh) / 2), bw, bh, fill=False, color="g", lw=1.0, ls="--",
                               label="bound"))
    ax.set_xlim(-0.1 * w, 1.1 * w)
    ax.set_ylim(1.1 * h, -0.1 * h)
    ax.set_aspect("equal")
    ax.set_xlabel("u (px)")
    ax.set_ylabel("v (px)")


def in_front(log):
    return [i for i, f in enumerate(log["true_in_front"]) if f > 0.5]


def fig_compare(runs, scenario):
    return fig_compare_dirs(os.path.join(runs, f"nmpc-{scenario}"), os.path.join(runs, f"ibvs-{scenario}"), scenario)


def fig_compare_dirs(nmpc_dir, ibvs_dir, scenario):
    (mn, ln), (mi, li) = load(nmpc_dir, ""), load(ibvs_dir, "")
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.2))
    image_box(axs[0], mn["parameters"])
    for log, lab, col in ((ln, "NMPC", "tab:blue"), (li, "IBVS", "tab:red")):
        idx = in_front(log)
        axs[0].plot([log["true_u"][i] for i in idx], [log["true_v"][i] for i in idx], ".", ms=2, color=col, label=lab)
        axs[1].plot(log["t"], log["true_range"], color=col, label=lab)
    axs[1].axhline(mn["parameters"]["r_star"], color="k", ls=":", label="r*")
    axs[0].set_title(f"{scenario}: true target in the image")
    axs[0].legend(loc="upper right", fontsize=8)
    axs[1].set_xlabel("t (s)")
    axs[1].set_ylabel("range camera-target (m)")
    axs[1].set_title(f"{scenario}: range")
    axs[1].legend()
    return png(fig)


def fig_ttc(runs):
    fig, axs = plt.subplots(1, 2, figsize=(12, 4))
    for c, col in (("ttc", "tab:blue"), ("distance", "tab:orange"), ("none", "tab:red")):
        m, log = load(runs, f"ttc-compare-{c}")
        axs[0].plot(log["t"], [math.degrees(p) for p in log["pitch"]], color=col, label=c)  # log.csv: radians
        axs[1].plot(log["t"], log["true_range"], color=col, label=f"{c} (overshoot {m['overshoot_m']:.2f} m)")
    axs[1].axhline(m["parameters"]["r_star"], color="k", ls=":")
    axs[0].set_xlabel("t (s)")
    axs[0].set_ylabel("pitch (deg)")
    axs[0].set_title("Pitch angle, stationary approach (cf. paper Fig. 9)")
    axs[0].legend()
    axs[1].set_xlabel("t (s)")
    axs[1].set_ylabel("range (m)")
    axs[1].set_ylim(0, None)
    axs[1].set_title("Range")
    axs[1].legend()
    return png(fig)


def fig_ablation(runs):
    fig, ax = plt.subplots(1, 1, figsize=(7, 4.6))
    m0, _ = load(runs, "visibility-actual")
    image_box(ax, m0["parameters"])
    for v, col in (("actual", "tab:blue"), ("virtual", "tab:orange"), ("off", "tab:red")):
        m, log = load(runs, f"visibility-{v}")
        idx = in_front(log)
        ax.plot([log["true_u"][i] for i in idx], [log["true_v"][i] for i in idx], ".", ms=2, color=col,
                label=f"{v} (in bound {m['in_bound_fraction']:.3f})")
    ax.set_title("moving: visibility constraint in the actual vs virtual image plane")
    ax.legend(loc="upper right", fontsize=8)
    return png(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", help="folder of the runs written by tools/reproduce.sh")
    ap.add_argument("--doc", help="doc folder whose reproduction.md and images/ are regenerated")
    ap.add_argument("--compare", nargs=2, metavar=("NMPC_DIR", "IBVS_DIR"),
                    help="only draw the NMPC vs IBVS comparison figure of two runner outputs")
    ap.add_argument("--png", help="output of --compare")
    a = ap.parse_args()
    report(a, ap)
    return 0


def report(a, ap):
    if a.compare:
        if not a.png:
            ap.error("--compare needs --png")
        scenario = load(a.compare[0], "")[0]["scenario"]
        write_file(a.png, fig_compare_dirs(a.compare[0], a.compare[1], scenario))
        return
    if not a.runs or not a.doc:
        ap.error("--runs and --doc are required")
    runs = a.runs
    out = Folder.claim(os.path.join(runs, "report"), "make_report.py")
    figs = {}

    def save(name, fn, *args):
        figs[name] = fn(runs, *args)
        out.write(name, figs[name])

    for s in SCENARIOS:
        save(f"compare_{s}.png", fig_compare, s)
    save("ttc_pitch.png", fig_ttc)
    save("visibility_ablation.png", fig_ablation)
    # The paper's Fig. 6-8 views of the NMPC flights (and Fig. 11 for the experiment), with the runner's own
    # plotting script.
    here = os.path.dirname(os.path.abspath(__file__))
    for s in SCENARIOS:
        d = os.path.join(runs, f"nmpc-{s}")
        subprocess.run([sys.executable, os.path.join(here, "plot_flight.py"), d], check=True)
        for f in ("image_plane.png", "trajectory.png", "attitude_speed.png"):
            if os.path.exists(os.path.join(d, f)):
                name = f"nmpc_{s}_{f}"
                figs[name] = read_input(os.path.join(d, f))
                out.write(name, figs[name])

    M = {}
    for name in [f"{c}-{s}" for c in ("nmpc", "ibvs") for s in SCENARIOS] + \
                [f"{c}-experiment-apriltag" for c in ("nmpc", "ibvs")] + \
                [f"ttc-compare-{c}" for c in ("ttc", "distance", "none")] + \
                [f"visibility-{v}" for v in ("actual", "virtual", "off")]:
        M[name] = load(runs, name)

    st, _ = M["nmpc-stationary"]
    mv, _ = M["nmpc-moving"]
    gm, gl = M["nmpc-gate"]
    TC = {c: M[f"ttc-compare-{c}"][0] for c in ("ttc", "distance", "none")}
    ov = {c: TC[c]["overshoot_m"] for c in TC}
    tpv = {c: TC[c]["terminal_pitch_variation_deg"] for c in TC}
    exp_runs = {f"{c}-experiment{t}": M[f"{c}-experiment{t}"][0] for c in ("nmpc", "ibvs") for t in ("", "-apriltag")}
    goals = [
        ["stationary visible_fraction = 1.0", st["visible_fraction"], st["visible_fraction"] >= 1.0],
        ["stationary in_bound_fraction >= 0.98", st["in_bound_fraction"], st["in_bound_fraction"] >= 0.98],
        ["stationary max speed >= 6 m/s", st["max_speed_mps"], st["max_speed_mps"] >= 6.0],
        ["stationary overshoot <= 0.05 m", st["overshoot_m"], st["overshoot_m"] <= 0.05],
        ["moving visible_fraction = 1.0", mv["visible_fraction"], mv["visible_fraction"] >= 1.0],
        ["gate range_error_mean_m <= 0.25 m", gm["range_error_mean_m"], gm["range_error_mean_m"] <= 0.25],
        ["gate min_range_m >= 1.5 m", gm["min_range_m"], gm["min_range_m"] >= 1.5],
        ["gate visible_fraction = 1.0", gm["visible_fraction"], gm["visible_fraction"] >= 1.0],
        ["moving range_error_mean_m <= 0.3 m", mv["range_error_mean_m"], mv["range_error_mean_m"] <= 0.3],
        ["TTC overshoot <= 0.05 m", ov["ttc"], ov["ttc"] <= 0.05],
        ["TTC terminal pitch variation lowest of ttc / distance / none",
         f"{tpv['ttc']:.1f} / {tpv['distance']:.1f} / {tpv['none']:.1f} deg", tpv["ttc"] < min(tpv["distance"], tpv["none"])],
        ["TTC terminal pitch oscillation <= 5 deg", TC["ttc"]["terminal_pitch_oscillation_deg"],
         TC["ttc"]["terminal_pitch_oscillation_deg"] <= 5.0],
    ]
    for t, lab in (("", "point"), ("-apriltag", "apriltag")):
        e = exp_runs[f"nmpc-experiment{t}"]
        goals.append([f"experiment ({lab} target) NMPC room_violations = 0", e["room_violations"],
                      e["room_violations"] == 0])
        goals.append([f"experiment ({lab} target) NMPC visible_fraction >= 0.99", e["visible_fraction"],
                      e["visible_fraction"] >= 0.99])
    # Reported as measured (the safety distance r_min is not tuned to produce it).
    ordering = [["ttc < distance < none", f"{ov['ttc']:.3f} / {ov['distance']:.3f} / {ov['none']:.3f}",
                 "yes" if ov["ttc"] < ov["distance"] < ov["none"] else "no",
                 f"{PAPER['ttc']['ttc']} / {PAPER['ttc']['distance']} / {PAPER['ttc']['none']}"]]
    gate_err = {c: tracking_error(*M[f"{c}-gate"]) for c in ("nmpc", "ibvs")}

    def both(s, k):
        return [M[f"nmpc-{s}"][0][k], M[f"ibvs-{s}"][0][k]]

    repro = table(["scenario", "metric", "paper (NMPC)", "measured NMPC", "measured IBVS"], [
        ["stationary", "max pitch (deg)", PAPER["stationary"]["max_pitch_deg"]] + both("stationary", "max_pitch_deg"),
        ["stationary", "max speed (m/s)", PAPER["stationary"]["max_speed_mps"]] + both("stationary", "max_speed_mps"),
        ["stationary", "visible fraction", "1 (never left the image)"] + both("stationary", "visible_fraction"),
        ["stationary", "in-bound fraction", "< 1 (left the bound when accelerating and braking)"]
        + both("stationary", "in_bound_fraction"),
        ["moving", "max roll (deg)", PAPER["moving"]["max_roll_deg"]] + both("moving", "max_roll_deg"),
        ["moving", "max pitch (deg)", PAPER["moving"]["max_pitch_deg"]] + both("moving", "max_pitch_deg"),
        ["moving", "max speed (m/s)", PAPER["moving"]["max_speed_mps"]] + both("moving", "max_speed_mps"),
        ["moving", "visible fraction", "1 (visible at all times)"] + both("moving", "visible_fraction"),
        ["ttc-compare", "overshoot TTC (m)", PAPER["ttc"]["ttc"], ov["ttc"], "-"],
        ["ttc-compare", "overshoot distance (m)", PAPER["ttc"]["distance"], ov["distance"], "-"],
        ["ttc-compare", "overshoot none (m)", PAPER["ttc"]["none"], ov["none"], "-"],
        ["ttc-compare", "min of the three max speeds (m/s)", f"> {PAPER['ttc']['min_max_speed_mps']}",
         min(TC[c]["max_speed_mps"] for c in TC), "-"],
        ["ttc-compare", "terminal pitch variation TTC / distance / none (deg)",
         "TTC smooth, distance varies intensely (Fig. 9)",
         f"{tpv['ttc']:.1f} / {tpv['distance']:.1f} / {tpv['none']:.1f}", "-"],
        ["gate", "mean abs range error after 2 s (m)", NOT_IN_PAPER, gate_err["nmpc"], gate_err["ibvs"]],
        ["gate", "visible fraction", NOT_IN_PAPER] + both("gate", "visible_fraction"),
        ["experiment", "max roll (deg)", PAPER["experiment"]["max_roll_deg"]] + both("experiment", "max_roll_deg"),
        ["experiment", "max pitch (deg)", PAPER["experiment"]["max_pitch_deg"]] + both("experiment", "max_pitch_deg"),
        ["experiment", "max speed (m/s)", PAPER["experiment"]["max_speed_mps"]] + both("experiment", "max_speed_mps"),
        ["experiment", "visible fraction", "1 (kept inside the FOV)"] + both("experiment", "visible_fraction"),
        ["experiment", "room violations", "0 (stayed in the room)"] + both("experiment", "room_violations"),
    ])
    goal_tab = table(["goal", "measured", "met"], goals)
    order_tab = table(["overshoot ordering", "measured ttc / distance / none (m)", "holds", "paper (m)"], ordering)
    abl = table(["visibility constraint (moving)"] + METRICS[:9],
                [[v] + [M[f"visibility-{v}"][0][k] for k in METRICS[:9]] for v in ("actual", "virtual", "off")])
    ttc_tab = table(["constraint (stationary)"] + TERMINAL, [[c] + [TC[c][k] for k in TERMINAL] for c in TC])
    r_min = TC["distance"]["parameters"]["r_min"]
    exp_keys = ["visible_fraction", "in_bound_fraction", "room_violations", "max_roll_deg", "max_pitch_deg",
                "max_speed_mps", "range_error_mean_m", "min_range_m", "detection_rate", "detect_ms_median"]
    exp_tab = table(["run"] + exp_keys, [[n] + [m.get(k, "-") if m.get(k) is not None else "-" for k in exp_keys]
                                          for n, m in exp_runs.items()])
    ep = exp_runs["nmpc-experiment"]["parameters"]
    cmp_rows = []
    for s in SCENARIOS:
        for c in ("nmpc", "ibvs"):
            m, log = M[f"{c}-{s}"]
            # The mean range error after 2 s is a tracking measure: meaningful for the gate only (the stationary
            # approach takes ~8 s, the moving target is a pursuit whose lag shows in final_range_error_m).
            cmp_rows.append([s, c.upper()] + [m[k] for k in METRICS] + [tracking_error(m, log) if s == "gate" else "-"])
    cmp_tab = table(["scenario", "controller"] + METRICS + ["gate_mean_range_err_after_2s_m"], cmp_rows)
    track_tab = table(["scenario", "controller"] + TRACKING,
                      [[s, c.upper()] + [M[f"{c}-{s}"][0][k] for k in TRACKING]
                       for s in ("moving", "gate", "experiment") for c in ("nmpc", "ibvs")])

    body = f"""# Reproduction of the paper's results, and NMPC vs classical IBVS {{#page_reproduction}}

Generated by `./run reproduce` (tools/reproduce.sh + tools/make_report.py); do not edit by hand. Every measured
number below comes from the simulator runs in `out/reproduce/` (truth simulator of doc/simulator.md, scenario
defaults of doc/simulator.md: no sensor noise except in the experiment, which models its sensors). Paper values are
the ones printed in the paper.

## Paper figures vs this implementation

{repro}

## Goals

{goal_tab}

{order_tab}

## Tracking a moving target (second half of the flight; the target's motion is estimated, never given)

{track_tab}

## Time to collision vs distance vs no constraint (stationary approach)

The distance constraint is the safety bound r >= r_min = {r_min:g} m (below the standoff r* =
{TC["distance"]["parameters"]["r_star"]:g} m); the terminal stage is the braking, from the peak speed until the
vehicle has settled at the standoff (doc/simulator.md, metrics). The paper's constraints alone: flown without the
safety-distance row (`--set nmpc_safety_weight=0`), which the default adds beside any of them.

{ttc_tab}

![pitch traces](images/ttc_pitch.png)

## Ablation: visibility in the actual vs the virtual (yaw-only) image plane (moving scenario)

{abl}

![ablation](images/visibility_ablation.png)

## NMPC vs classical IBVS (all metrics of doc/simulator.md)

{cmp_tab}

![stationary](images/compare_stationary.png)
![moving](images/compare_moving.png)
![gate](images/compare_gate.png)

## The indoor experiment (paper Section V, Fig. 11)

A {ep["room_x_max"] - ep["room_x_min"]:g} m x {ep["room_y_max"] - ep["room_y_min"]:g} m x
{ep["room_z_max"] - ep["room_z_min"]:g} m room, a {ep["tag_size"]:g} m target moved sideways by hand (peak
{ep["target_speed"]:g} m/s), r* = {ep["r_star"]:g} m, a {ep["image_w"]:g} x {ep["image_h"]:g} camera with fx = fy =
{ep["fx"]:g} px, velocity from a tracking camera with {ep["velocity_noise"]:g} m/s noise; `-apriltag`: the tag is
rendered and detected every step (range from the detection, {ep["latency_steps"]:g} step latency).

{exp_tab}

![experiment](images/compare_experiment.png)

## NMPC flights (paper Figs. 6-8, 11)

""" + "\n".join(f"![{f}](images/{f})" for f in figs if f.startswith("nmpc_")) + "\n"
    out.write("report.md", body.encode())
    img = os.path.join(a.doc, "images")
    os.makedirs(img, exist_ok=True)
    for name, data in figs.items():  # the project's own documentation, regenerated
        replace_project_file(os.path.join(img, name), data)
    replace_project_file(os.path.join(a.doc, "reproduction.md"), body.encode())
    print(body)


if __name__ == "__main__":
    sys.exit(run_script(main))
