"""The simulator and the scenario runner: run_scenario() gives the metrics.json of the C++ runner
(tutorial-nmpc-quadrotor, wall-time fields aside) and its log.csv, the simulator hovers and falls as physics says,
and bad input."""
import json
import subprocess

import numpy as np
import pytest

import vispnmpc as v

G = v.STANDARD_GRAVITY
WALL_TIME = {"solve_ms_median", "solve_ms_p99", "detect_ms_median"}


def runner(build_dir, tmp_path, scenario, controller, sets, target):
    out = tmp_path / ("%s-%s-%s" % (scenario, controller, target))
    cmd = [str(build_dir / "bin/tutorial-nmpc-quadrotor"), "--scenario", scenario, "--controller", controller,
           "--target", target, "--out", str(out), "--no-plots"]
    for k, val in sets.items():
        cmd += ["--set", "%s=%s" % (k, val)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return json.loads((out / "metrics.json").read_text()), np.genfromtxt(out / "log.csv", delimiter=",", names=True)


@pytest.mark.parametrize("scenario, controller, sets, target", [
    ("gate", "nmpc", {"nmpc_time_cap": 1000}, "point"),
    ("moving", "nmpc", {"nmpc_time_cap": 1000, "duration": 6, "pixel_noise": 1.5}, "point"),
    ("stationary", "ibvs", {"duration": 8}, "point"),
    ("gate", "nmpc", {"nmpc_time_cap": 1000, "duration": 3}, "apriltag"),
])
def test_run_scenario_equals_the_cpp_runner(build_dir, tmp_path, scenario, controller, sets, target):
    ref, ref_log = runner(build_dir, tmp_path, scenario, controller, sets, target)
    metrics, log = v.run_scenario(scenario, controller, sets, target)
    assert set(metrics) == set(ref)
    assert {k: metrics[k] for k in ref if k not in WALL_TIME} == {k: ref[k] for k in ref if k not in WALL_TIME}
    assert log.shape == ref_log.shape
    for name in ref_log.dtype.names:
        if name != "solve_ms":  # log.csv holds 10 significant digits
            np.testing.assert_allclose(log[name], ref_log[name], rtol=1e-8, atol=1e-8, err_msg=name)


def test_scenario_members():
    sc = v.Scenario("gate", {"duration": 2})
    assert sc.name == "gate" and sc.duration == 2 and sc.dt == pytest.approx(0.05)
    assert sc.parameters["duration"] == "2"
    assert "nmpc_time_cap" in v.flight_parameter_names()
    assert set(v.controller_names()) == {"nmpc", "ibvs", "ibvs-est", "follow"}
    cfg = sc.nmpc_config()
    cfg.validate()
    cam = sc.make_camera()
    x = sc.start_state()
    m = cam.project(x.wMb, sc.target_position(0.0))
    assert m["in_front"]
    # the projection: the pixel of the camera-frame point
    bMc = cam.bMc
    wMc = x.wMb @ bMc
    c = np.linalg.inv(wMc) @ np.append(sc.target_position(0.0), 1)
    k = cam.camera_parameters
    assert m["u"] == pytest.approx(k.u0 + k.px * c[0] / c[2]) and m["range"] == pytest.approx(np.linalg.norm(c[:3]))


def test_simulator_hovers_and_falls():
    sim = v.QuadrotorSimulator()
    sim.set_state(v.QuadrotorState.at_rest(0, 0, 1, 0))
    for _ in range(20):
        sim.step([G, 0, 0, 0], 0.05)
    np.testing.assert_allclose(sim.state.p_W, [0, 0, 1], atol=1e-9)
    assert sim.time == pytest.approx(1.0)
    sim.set_state(v.QuadrotorState.at_rest(0, 0, 10, 0))
    p = v.QuadrotorParameters()
    p.dragCoefficients = [0, 0, 0]
    p.thrustTimeConstant = 1e-6
    free = v.QuadrotorSimulator(p)
    free.set_state(v.QuadrotorState.at_rest(0, 0, 10, 0, gravity=0.0))
    free.step([0, 0, 0, 0], 1.0)
    assert free.state.p_W[2] == pytest.approx(10 - 0.5 * G, abs=1e-3)  # free fall for 1 s


def test_bad_input():
    with pytest.raises(ValueError, match="nonexistent"):
        v.run_scenario("gate", "nmpc", {"nonexistent": 1})
    with pytest.raises(ValueError, match="duration"):
        v.run_scenario("gate", "nmpc", {"duration": -1})
    with pytest.raises(ValueError):
        v.run_scenario("nowhere")
    with pytest.raises(ValueError):
        v.run_scenario("gate", "pid")
    with pytest.raises(ValueError, match="target"):
        v.run_scenario("gate", "nmpc", {"duration": 1}, "balloon")
    with pytest.raises(TypeError, match="sets"):
        v.run_scenario("gate", "nmpc", [("duration", 1)])
    with pytest.raises(TypeError, match="sets"):
        v.run_scenario("gate", "nmpc", {"duration": [1]})
    sim = v.QuadrotorSimulator()
    with pytest.raises(ValueError, match="u"):
        sim.step([G, 0, 0], 0.05)
    with pytest.raises(ValueError, match="u"):
        sim.step([np.nan, 0, 0, 0], 0.05)
    with pytest.raises(ValueError):
        sim.step([G, 0, 0, 0], -1.0)
    p = v.QuadrotorParameters()
    p.innerRate = 10
    with pytest.raises(ValueError, match="innerRate"):
        v.QuadrotorSimulator(p)
    cam = v.Scenario("gate").make_camera()
    with pytest.raises(ValueError, match="wMb"):
        cam.measure(np.eye(3), [0, 0, 0])
