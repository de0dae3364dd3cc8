#!/usr/bin/env python3
"""Per-call overhead of the Python module over C++, measured in one run (doc/python.md, "Overhead").

1. ServoNMPC.compute_control_law on the closed-loop problem of bench-nmpc's BM_NMPC/stationary/20 (library defaults,
   N = 20, target 20 m ahead, 3 flights of 15 s against the same 1 kHz truth plant, here in numpy). The flights'
   inputs (feature, v_W, q_WB) are recorded, then replayed on a fresh task: the same solves (same states, warm
   starts and horizon, the replayed commands equal to the flown ones), once from Python and timed per call, each
   call also timed in C++ by the library (ServoNMPCSummary.solveTime, the whole computeControlLaw()). Rounds of
   bench-nmpc (a C++ process flying the same problem) alternate with the Python rounds.
2. A 20 s gate flight: vispnmpc.run_scenario() against the C++ runner tutorial-nmpc-quadrotor (whole process, log
   and metrics written), alternated, median of the rounds.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/bench_overhead.py [--build build] [--rounds 5]
"""
import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

import vispnmpc

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
from so3 import quaternion, rot  # noqa: E402

R_BC = np.array([[0, 0, 1], [-1, 0, 0], [0, -1, 0]], float)
P_BC = np.array([0.1, 0.0, 0.0])
G = np.array([0, 0, -vispnmpc.STANDARD_GRAVITY])


def new_task():
    task = vispnmpc.ServoNMPC()  # the library defaults, N = 20
    task.set_desired_relative_position([2.1, 0.0, 0.0])  # camera range 2 m, as bench-nmpc
    return task


def flight(steps=300, dt=0.05):
    """One flight of bench-nmpc's stationary problem: the inputs of each call, its command, the Python call time and
    the C++ time (s) of each call."""
    task = new_task()
    p, v, R, pT = np.array([0.0, 0, 1]), np.zeros(3), np.eye(3), np.array([20.0, 0, 1])
    inputs, commands, call, cpp = [], [], [], []
    for _ in range(steps):
        c = R_BC.T @ (R.T @ (pT - p) - P_BC)
        r = np.linalg.norm(c)
        s = vispnmpc.FeatureSphereSO3.from_bearing(c / r, r)
        q = quaternion(R)
        t0 = time.perf_counter()
        u = task.compute_control_law(s, v, q)
        call.append(time.perf_counter() - t0)
        cpp.append(task.last_solve_summary.solveTime)
        inputs.append((s, v, q))
        commands.append(u)
        h = 1e-3
        for _ in range(int(round(dt / h))):  # the plant: 1 ms substeps, attitude by the exact exponential
            Rm = R @ rot(0.5 * h * u[1:])
            a = Rm @ np.array([0, 0, u[0]]) + G
            p = p + h * v + 0.5 * h * h * a
            v = v + h * a
            R = R @ rot(h * u[1:])
    return inputs, commands, call, cpp


def replay(inputs, commands):
    """The recorded calls on a fresh task: Python call times, C++ times (s), iterations, and the number of commands
    that differ from the flown ones (a solve cut by the time cap under the machine's load: not the same solve)."""
    task = new_task()
    call, cpp, iters, differ = [], [], [], 0
    for (s, v, q), flown in zip(inputs, commands):
        t0 = time.perf_counter()
        u = task.compute_control_law(s, v, q)
        call.append(time.perf_counter() - t0)
        summary = task.last_solve_summary
        cpp.append(summary.solveTime)
        iters.append(summary.iterations)
        differ += 0 if np.array_equal(u, flown) else 1
    return call, cpp, iters, differ


def bench_nmpc(build):
    """bench-nmpc's median step (s) and mean iterations on BM_NMPC/stationary/20."""
    out = subprocess.run([str(build / "bin/bench-nmpc"), "--benchmark_filter=BM_NMPC/stationary/20/",
                          "--benchmark_format=json"], check=True, capture_output=True, text=True).stdout
    b = json.loads(out)["benchmarks"][0]
    return b["median_ms"] * 1e-3, b["iters"]


def control_law(build, rounds):
    """Rounds of bench-nmpc alternated with replays of the recorded flights; the comparison is per round (the
    machine's load changes between rounds, not within one)."""
    flight(20)  # warm-up: the first solves of a process page its memory in (tens of ms, cut by the time cap)
    flights = [flight() for _ in range(3)]
    loop_call = np.array(sum((f[2] for f in flights), []))
    loop_cpp = np.array(sum((f[3] for f in flights), []))
    med = np.median
    rows, iters, differ = [], [], 0
    for _ in range(rounds):
        bench, bench_iters = bench_nmpc(build)
        call, cpp = [], []
        for inputs, commands, _, _ in flights:  # each flight on its fresh task, as flown
            c, k, i, d = replay(inputs, commands)
            call += c
            cpp += k
            iters += i
            differ += d
        call, cpp = np.array(call), np.array(cpp)
        rows.append((bench, med(call), med(cpp), med(call - cpp), bench_iters))
    bench, call, cpp, overhead, bench_iters = np.array(rows).T
    us = 1e6
    print("compute_control_law, stationary, N = 20, %d calls per round, %d rounds (per round: bench-nmpc's median, "
          "then the replay's):" % (len(loop_call), rounds))
    for r in rows:
        print("  round: bench-nmpc %6.1f us, Python call %6.1f us (%+5.1f us), its C++ time %6.1f us, per-call "
              "overhead %+5.2f us" % (us * r[0], us * r[1], us * (r[1] - r[0]), us * r[2], us * r[3]))
    print("  mean iterations: bench-nmpc %.3f, replay %.3f; %d replayed commands not the flown ones"
          % (np.mean(bench_iters), np.mean(iters), differ))
    print("  median over rounds: Python call - bench-nmpc %+.1f us (limit +10 us); Python call - its C++ time "
          "(the binding) %+.2f us" % (us * med(call - bench), us * med(overhead)))
    print("  flight loop (numpy plant between calls): Python call median %.1f us, its C++ time %.1f us, per-call "
          "overhead %+.2f us" % (us * med(loop_call), us * med(loop_cpp), us * med(loop_call - loop_cpp)))


def flight_times(build, rounds):
    """Per round: (C++ runner wall, C++ flight CPU, Python run_scenario wall, Python flight CPU), seconds. The runner's
    wall time includes its process start and the files it writes (log.csv, metrics.json, the run record); its flight
    CPU time is the "simulation CPU" it prints."""
    sets = {"duration": 20, "nmpc_time_cap": 1000}
    vispnmpc.run_scenario("gate", "nmpc", sets)  # warm-up: the first flight of a process pages the libraries in
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(rounds):
            cmd = [str(build / "bin/tutorial-nmpc-quadrotor"), "--scenario", "gate", "--controller", "nmpc", "--out",
                   "%s/run%d" % (tmp, i), "--no-plots"] + ["--set=%s=%s" % kv for kv in sets.items()]
            t0 = time.perf_counter()
            out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
            cpp_wall = time.perf_counter() - t0
            cpp_cpu = float(out.split("simulation CPU ")[1].split()[0])
            t0, c0 = time.perf_counter(), time.process_time()
            vispnmpc.run_scenario("gate", "nmpc", sets)
            rows.append((cpp_wall, cpp_cpu, time.perf_counter() - t0, time.process_time() - c0))
    cpp_wall, cpp_cpu, py_wall, py_cpu = np.median(np.array(rows), axis=0)
    print("20 s gate flight, median of %d:" % rounds)
    print("  wall: C++ runner process %.3f s, Python run_scenario %.3f s -> %+.1f %%"
          % (cpp_wall, py_wall, 100 * (py_wall / cpp_wall - 1)))
    print("  flight CPU: C++ runner %.3f s, Python run_scenario %.3f s -> %+.1f %% (limit 5 %%)"
          % (cpp_cpu, py_cpu, 100 * (py_cpu / cpp_cpu - 1)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=str(pathlib.Path(__file__).resolve().parents[2] / "build"))
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    build = pathlib.Path(args.build)
    vispnmpc.tune_process_for_real_time()  # as bench-nmpc and the runner do
    control_law(build, args.rounds)
    flight_times(build, max(3, args.rounds))


if __name__ == "__main__":
    main()
