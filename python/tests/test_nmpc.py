"""ServoNMPC, ServoNMPCTracking and ServoNMPCCamera: the command is the plan's first input and within the limits,
the plan is the model's rollout, the term costs sum to the final cost, the documented hover commands, the GIL
released during a solve, and bad input."""
import threading
import time

import numpy as np
import pytest

import vispnmpc as v
from so3 import rotation

LEVEL = np.array([0.0, 0.0, 0.0, 1.0])
G = v.STANDARD_GRAVITY


def solved_task():
    task = v.ServoNMPC()
    s = v.FeatureSphereSO3.from_bearing([0.2, -0.1, 1.0], 6.0)
    u = task.compute_control_law(s, [0.5, 0.0, 0.0], LEVEL)
    return task, u


def test_command_is_first_planned_input_within_limits():
    task, u = solved_task()
    cfg = task.config
    assert u.shape == (4,) and u.dtype == np.float64
    plan = task.plan
    np.testing.assert_array_equal(u, plan.inputs[0])
    assert cfg.thrustMin <= u[0] <= cfg.thrustMax
    assert abs(u[1]) <= cfg.rateXYMax and abs(u[2]) <= cfg.rateXYMax and abs(u[3]) <= cfg.rateZMax
    assert task.last_solve_status in (v.ServoNMPCSummary.STATUS_CONVERGED, v.ServoNMPCSummary.STATUS_ITERATION_LIMIT)


def test_plan_is_consistent_with_the_model():
    task, _ = solved_task()
    cfg, plan = task.config, task.plan
    N = cfg.horizon
    assert plan.horizon == N and not plan.empty
    assert plan.velocities.shape == (N + 1, 3) and plan.inputs.shape == (N, 4) and plan.states.shape == (N + 1, 12)
    # stage 0 is the measurement
    assert plan.ranges[0] == pytest.approx(6.0)
    n0 = np.array([0.2, -0.1, 1.0])
    np.testing.assert_allclose(plan.bearings[0], n0 / np.linalg.norm(n0), atol=1e-12)
    np.testing.assert_allclose(plan.velocities[0], [0.5, 0, 0], atol=1e-12)
    for k in range(N + 1):  # p_k = R_WB (R_BC n_k r_k + p_BC)
        R = rotation(plan.attitudes[k])
        p = R @ (cfg.R_BC @ plan.bearings[k] * plan.ranges[k] + cfg.p_BC)
        np.testing.assert_allclose(plan.relative_positions[k], p, atol=1e-9)
        np.testing.assert_allclose(plan.rotation(k), R, atol=1e-9)
        assert plan.feature(k).range == pytest.approx(plan.ranges[k])
    # the velocity follows the thrust and gravity: the vertical velocity change of step 0 within the thrust bounds
    dv = (plan.velocities[1] - plan.velocities[0]) / cfg.dt
    assert -G + cfg.thrustMin * 0.5 < dv[2] < cfg.thrustMax - G
    with pytest.raises(ValueError):
        plan.feature(N + 1)


def test_term_costs_sum_to_final_cost():
    task, _ = solved_task()
    sm = task.last_solve_summary
    names = sm.term_names()
    assert names[:4] == ["position", "velocity", "tilt", "perception"]
    assert sum(sm.terms.values()) == pytest.approx(sm.finalCost, rel=1e-9)
    assert sm.term_cost("position") == sm.terms["position"]
    assert sm.iterations >= 1 and sm.solveTime > 0
    with pytest.raises(ValueError, match="no term"):
        sm.term_cost("nonexistent")


def test_hover_before_any_measurement_and_safe_hover():
    task = v.ServoNMPC()
    u = task.compute_control_law_without_measurement([0, 0, 0], LEVEL)
    np.testing.assert_allclose(u, [G, 0, 0, 0], atol=1e-12)
    assert task.last_solve_status == v.ServoNMPCSummary.STATUS_HOVER
    # braking from a fresh task (no disturbance estimate yet): a = -v / 1 s, c = (g + a_z) / cos(0)
    u = v.ServoNMPC().compute_safe_hover([0, 0, -1.0], LEVEL)
    assert u[0] == pytest.approx(G + 1.0)


def test_outage_and_prediction_steps():
    task, _ = solved_task()
    task.compute_control_law_without_measurement([0.5, 0, 0], LEVEL)
    assert task.last_solve_status == v.ServoNMPCSummary.STATUS_OUTAGE_PROPAGATED
    task.compute_control_law_from_prediction([0.2, -0.1, 1.0], 5.9, [0.5, 0, 0], LEVEL)
    assert task.last_solve_summary.outageDuration > 0


def test_target_prediction_shape_is_checked():
    task = v.ServoNMPC()
    N = task.config.horizon
    task.set_target_prediction(np.zeros((N + 1, 6)))
    with pytest.raises(ValueError, match="D_T"):
        task.set_target_prediction(np.zeros((N, 6)))
    D = np.zeros((N + 1, 6))
    D[3, 4] = np.inf
    with pytest.raises(ValueError, match="D_T"):
        task.set_target_prediction(D)
    with pytest.raises(ValueError):  # the library's bound: |v_T| <= 1e3 m/s
        task.set_target_prediction(np.full((N + 1, 6), 1e4))


def test_bad_input_raises_and_leaves_task_unchanged():
    task, _ = solved_task()
    before = task.plan.inputs.copy()
    s = v.FeatureSphereSO3.from_bearing([0, 0, 1], 5.0)
    with pytest.raises(ValueError, match="v_W"):
        task.compute_control_law(s, [0, 0], LEVEL)
    with pytest.raises(ValueError, match="q_WB"):
        task.compute_control_law(s, [0, 0, 0], [0, 0, np.nan, 1])
    with pytest.raises(ValueError):  # not a unit quaternion: the library's check
        task.compute_control_law(s, [0, 0, 0], [0, 0, 0, 2])
    with pytest.raises(TypeError, match="v_W"):
        task.compute_control_law(s, "fast", LEVEL)
    with pytest.raises(TypeError):
        task.compute_control_law(None, [0, 0, 0], LEVEL)
    with pytest.raises(ValueError):
        task.compute_control_law_from_bearing([0, 0, 1], -1.0, [0, 0, 0], LEVEL)
    with pytest.raises(ValueError):
        task.set_horizon(0, 0.05)
    with pytest.raises(ValueError, match="horizon"):
        cfg = v.ServoNMPCConfig()
        cfg.horizon = 0
        v.ServoNMPC(cfg)
    # A desired range inside the safety floor (distanceMin + safetyDistanceMargin = 1.15 m): the camera 1.1 m away.
    close = v.ServoNMPCConfig()
    close.desiredRelativePosition = [1.2, 0, 0]
    close.validate()  # every field is valid, the task is not
    with pytest.raises(ValueError, match="safetyDistanceMargin"):
        v.ServoNMPC(close)
    np.testing.assert_array_equal(task.plan.inputs, before)


def test_gil_released_during_solves():
    cfg = v.ServoNMPCConfig()
    cfg.horizon = 40
    task = v.ServoNMPC(cfg)
    s = v.FeatureSphereSO3.from_bearing([0.2, -0.1, 1.0], 10.0)
    done = threading.Event()

    def solve():
        for _ in range(30):
            task.compute_control_law(s, [0, 0, 0], LEVEL)
        done.set()

    t = threading.Thread(target=solve)
    ticks = 0
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0)
    t.join()
    assert ticks > 50  # the main thread ran while the solves were running


def test_tracking_flies_the_estimator_and_the_task():
    tr = v.ServoNMPCTracking()
    u = tr.compute_control_law_without_measurement([0, 0, 0], LEVEL)
    np.testing.assert_allclose(u, [G, 0, 0, 0], atol=1e-12)  # hover before the first detection
    s = v.FeatureSphereSO3.from_bearing([0.0, 0.0, 1.0], 4.0)
    for _ in range(5):
        u = tr.compute_control_law(s, [0, 0, 0], LEVEL)
    assert tr.estimator.initialised and tr.estimator.update_count == 5
    # the estimator's relative position: the camera point R_BC n r + p_BC, level vehicle
    np.testing.assert_allclose(tr.estimator.relative_position, [4.1, 0, 0], atol=0.05)
    np.testing.assert_array_equal(u, tr.task.plan.inputs[0])
    assert tr.last_solve_ok
    # the standoff: r_min + k (sigma_p + T sigma_v) while the velocity is known only to its prior
    sp, sv = tr.estimator.line_of_sight_std
    c = tr.config
    r_s = max(2.1, c.task.distanceMin + c.standoffConfidence * (sp + c.standoffLookahead * sv))
    assert r_s > 2.1 and abs(tr.standoff - r_s) < 1e-12  # still uncertain after 5 detections
    np.testing.assert_allclose(tr.task.config.desiredRelativePosition, [r_s, 0, 0], atol=1e-12)
    with pytest.raises(ValueError):
        tr.compute_control_law(s, [0, 0, 0], LEVEL, latency_steps=10**6)
    with pytest.raises(ValueError, match="n_C"):
        tr.compute_control_law_from_bearing([0, 0], 1.0, [0, 0, 0], LEVEL)


def test_camera_task_converges_on_four_points():
    cfg = v.ServoNMPCCameraConfig()
    task = v.ServoNMPCCamera(cfg)
    square = np.array([[-0.1, -0.1, 0], [0.1, -0.1, 0], [0.1, 0.1, 0], [-0.1, 0.1, 0]])
    desired = square + [0, 0, 1.0]
    start = square + [0.05, -0.03, 1.3]
    s = [v.FeatureSphereSO3.from_point(P) for P in start]
    s_star = [v.FeatureSphereSO3.from_point(P) for P in desired]
    for a, b in zip(s, s_star):
        task.add_feature(a, b)
    assert task.number_of_features == 4
    pts = start.copy()
    e0 = np.linalg.norm(task.error())
    for _ in range(150):
        tw = task.compute_control_law()
        assert tw.shape == (6,) and np.all(np.abs(tw) <= cfg.twistMax + 1e-12)
        # static points seen from the camera moved by the twist (first order over dt)
        w, vel = tw[3:] * cfg.dt, tw[:3] * cfg.dt
        pts = pts - vel - np.cross(w, pts)
        for f, P in zip(s, pts):
            f.build_from_point(P)
    assert np.linalg.norm(task.error()) < 0.05 * e0
    assert task.predicted_twists.shape == (cfg.horizon, 6)
    assert task.predicted_image_points.shape == (cfg.horizon + 1, 8)
    task.clear_features()
    with pytest.raises(ValueError):
        task.compute_control_law()  # no feature
    with pytest.raises(ValueError):
        task.set_horizon(0, 0.04)
