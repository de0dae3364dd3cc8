#!/usr/bin/env python3
"""Per-call overhead of the Python module over C++, measured in one run (doc/python.md, "Overhead").

1. ServoNMPC.compute_control_law on the closed-loop problem of bench-nmpc's BM_NMPC/stationary/20 (library defaults,
   N = 20, target 20 m ahead, 3 flights of 15 s against the same 1 kHz truth plant, here in numpy): the median wall
   time of the Python call against the median bench-nmpc reports for the C++ call, and against the C++ time of the
   same calls (ServoNMPCSummary.solveTime).
2. A 20 s gate flight: vispnmpc.run_scenario() against the C++ runner tutorial-nmpc-quadrotor (whole process, log
   and metrics written), median of 3 each.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/bench_overhead.py [--build build]
"""
import argparse
import json
import pathlib
import subprocess
import tempfile
import time

import numpy as np

import vispnmpc

R_BC = np.array([[0, 0, 1], [-1, 0, 0], [0, -1, 0]], float)
P_BC = np.array([0.1, 0.0, 0.0])


def expm_so3(w):
    th = np.linalg.norm(w)
    if th < 1e-15:
        return np.eye(3)
    k = w / th
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K


def quaternion(R):
    w = 0.5 * np.sqrt(max(1e-300, 1 + R[0, 0] + R[1, 1] + R[2, 2]))
    return np.array([(R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w), w])


def flight(steps=300, dt=0.05):
    """One flight of the stationary problem of bench-nmpc; returns the Python call times and the C++ solve times [s]."""
    task = vispnmpc.ServoNMPC()  # the library defaults, N = 20
    task.set_desired_relative_position([2.1, 0.0, 0.0])
    p, v, R, pT = np.array([0.0, 0, 1]), np.zeros(3), np.eye(3), np.array([20.0, 0, 1])
    g = np.array([0, 0, -9.81])
    call, cpp = [], []
    for _ in range(steps):
        c = R_BC.T @ (R.T @ (pT - p) - P_BC)
        r = np.linalg.norm(c)
        s = vispnmpc.FeatureSphereSO3.from_bearing(c / r, r)
        q = quaternion(R)
        t0 = time.perf_counter()
        u = task.compute_control_law(s, v, q)
        call.append(time.perf_counter() - t0)
        cpp.append(task.last_solve_summary.solveTime)
        h = 1e-3
        for _ in range(int(round(dt / h))):  # the plant: 1 ms substeps, attitude by the exact exponential
            Rm = R @ expm_so3(0.5 * h * u[1:])
            a = Rm @ np.array([0, 0, u[0]]) + g
            p = p + h * v + 0.5 * h * h * a
            v = v + h * a
            R = R @ expm_so3(h * u[1:])
    return call, cpp


def bench_nmpc_median(build):
    out = subprocess.run([str(build / "bin/bench-nmpc"), "--benchmark_filter=BM_NMPC/stationary/20/",
                          "--benchmark_format=json"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)["benchmarks"][0]["median_ms"] * 1e-3


def flight_times(build, repeats=3):
    """Medians of (C++ runner wall, C++ flight CPU, Python run_scenario wall, Python flight CPU), seconds. The runner's
    wall time includes its process start and the files it writes (log.csv, metrics.json, the run record); its flight
    CPU time is the "simulation CPU" it prints."""
    sets = {"duration": 20, "nmpc_time_cap": 1000}
    vispnmpc.run_scenario("gate", "nmpc", sets)  # warm-up: the first flight of a process pages the libraries in
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeats):
            cmd = [str(build / "bin/tutorial-nmpc-quadrotor"), "--scenario", "gate", "--controller", "nmpc", "--out",
                   "%s/run%d" % (tmp, i), "--no-plots"] + ["--set=%s=%s" % kv for kv in sets.items()]
            t0 = time.perf_counter()
            out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
            cpp_wall = time.perf_counter() - t0
            cpp_cpu = float(out.split("simulation CPU ")[1].split()[0])
            t0, c0 = time.perf_counter(), time.process_time()
            vispnmpc.run_scenario("gate", "nmpc", sets)
            rows.append((cpp_wall, cpp_cpu, time.perf_counter() - t0, time.process_time() - c0))
    return np.median(np.array(rows), axis=0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=str(pathlib.Path(__file__).resolve().parents[2] / "build"))
    args = parser.parse_args()
    build = pathlib.Path(args.build)
    vispnmpc.tune_process_for_real_time()  # as bench-nmpc and the runner do
    calls, cpps = [], []
    for _ in range(3):
        c, k = flight()
        calls += c
        cpps += k
    bench = bench_nmpc_median(build)
    call_med, cpp_med = np.median(calls), np.median(cpps)
    print("compute_control_law, stationary, N = 20, %d calls:" % len(calls))
    print("  Python call median             %8.1f us" % (1e6 * call_med))
    print("  bench-nmpc stationary/20 median %8.1f us  -> Python - C++ %+.1f us (limit +10 us)"
          % (1e6 * bench, 1e6 * (call_med - bench)))
    print("  C++ time of the same calls      %8.1f us  -> binding overhead %+.1f us (median of per-call differences)"
          % (1e6 * cpp_med, 1e6 * np.median(np.array(calls) - np.array(cpps))))
    cpp_wall, cpp_cpu, py_wall, py_cpu = flight_times(build)
    print("20 s gate flight, median of 3:")
    print("  wall: C++ runner process %.3f s, Python run_scenario %.3f s -> %+.1f %%"
          % (cpp_wall, py_wall, 100 * (py_wall / cpp_wall - 1)))
    print("  flight CPU: C++ runner %.3f s, Python run_scenario %.3f s -> %+.1f %% (limit 5 %%)"
          % (cpp_cpu, py_cpu, 100 * (py_cpu / cpp_cpu - 1)))


if __name__ == "__main__":
    main()
