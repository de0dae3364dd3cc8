#!/usr/bin/env python3
"""Lesson 1: fly the gate scenario step by step from Python.

The scenario's simulated quadrotor and camera, and ServoNMPCTracking, the library's composition of a
TargetMotionEstimator (filters the detections, predicts the target) and a ServoNMPC (plans from the prediction),
called once per control period. Plots the camera-to-target range and the target's image trajectory.

    PYTHONPATH=build/python python3 tutorial/python/lesson_gate.py --out out/python-gate [--duration 20]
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

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tools"))
from safe_output import Folder, figure_bytes, run_script  # noqa: E402  (the programs' output-folder policy)


def fly(duration):
    scenario = vispnmpc.Scenario("gate", {"duration": duration})
    # The configuration the scenario runner flies: the library defaults with this camera and vehicle.
    tracking = vispnmpc.ServoNMPCTracking(scenario.nmpc_config())
    camera = scenario.make_camera()  # pixel noise, dropout and latency of the scenario
    sim = vispnmpc.QuadrotorSimulator(scenario.vehicle_parameters())
    sim.set_state(scenario.start_state())
    dt, steps = scenario.dt, int(round(duration / scenario.dt))
    t_log, range_log, uv_log = [], [], []
    for k in range(steps):
        t = k * dt
        x = sim.state
        target = scenario.target_position(t)
        m = camera.measure(x.wMb, target)  # taken camera.latency steps ago when valid
        if m["valid"]:
            u = tracking.compute_control_law_from_bearing(m["bearing"], m["range"], x.v_W, x.q_WB,
                                                          latency_steps=k - m["step_index"])
        else:
            u = tracking.compute_control_law_without_measurement(x.v_W, x.q_WB)
        truth = camera.project(x.wMb, target)
        t_log.append(t)
        range_log.append(truth["range"])
        uv_log.append((truth["u"], truth["v"]) if truth["in_front"] else (np.nan, np.nan))
        sim.step(u, dt)
    return scenario, camera, np.array(t_log), np.array(range_log), np.array(uv_log)


def plot(out, scenario, camera, t, r, uv):
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(t, r, label="range")
    ax[0].axhline(scenario.r_star, color="k", ls="--", label="r*")
    ax[0].set_xlabel("t [s]")
    ax[0].set_ylabel("camera-to-target range [m]")
    ax[0].legend()
    ax[1].plot(uv[:, 0], uv[:, 1], ".-", ms=2)
    ax[1].set_xlim(0, camera.width)
    ax[1].set_ylim(camera.height, 0)  # image rows grow downwards
    ax[1].set_aspect("equal")
    ax[1].set_xlabel("u [px]")
    ax[1].set_ylabel("v [px]")
    ax[1].set_title("target in the image")
    fig.tight_layout()
    out.write("gate_range_image.png", figure_bytes(fig, dpi=90))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/python-gate", help="output folder of the figure")
    parser.add_argument("--duration", type=float, default=20.0, help="flight duration [s]")
    args = parser.parse_args()
    out = Folder.claim(args.out, "lesson_gate.py")  # a new folder, or this lesson's previous output
    scenario, camera, t, r, uv = fly(args.duration)
    plot(out, scenario, camera, t, r, uv)
    second_half = r[t >= args.duration / 2]
    error = np.abs(second_half - scenario.r_star)
    print("gate, %d steps: mean range error %.3f m over the second half, figure %s"
          % (len(t), error.mean(), os.path.join(out.path, "gate_range_image.png")))
    if not np.isfinite(r).all() or error.mean() > 1.0:
        raise SystemExit("the vehicle did not follow the gate")


if __name__ == "__main__":
    sys.exit(run_script(main))
