"""TargetMotionEstimator: a target moving at constant velocity seen by a still camera is estimated, its prediction
extrapolates the motion, latency and bad input."""
import numpy as np
import pytest

import vispnmpc as v

LEVEL = [0.0, 0.0, 0.0, 1.0]
R_BC = np.array([[0, 0, 1], [-1, 0, 0], [0, -1, 0]])
P_BC = np.array([0.1, 0, 0])


def measurement(p):
    """Bearing (camera frame) and range of a relative position p (world = body axes, level vehicle)."""
    c = R_BC.T @ (p - P_BC)
    return c / np.linalg.norm(c), np.linalg.norm(c)


def test_constant_velocity_target_is_estimated():
    est = v.TargetMotionEstimator()
    assert not est.initialised and est.position_std == np.inf
    vT = np.array([0.0, 0.5, 0.0])
    p = np.array([5.0, 0.0, 0.0])
    est.propagate([0, 0, 0], LEVEL)
    for k in range(200):
        if k:
            p = p + vT * 0.05
            est.propagate([0, 0, 0], LEVEL)
        n, r = measurement(p)
        status = est.update(n, r)
        assert status in (v.TargetMotionEstimator.UPDATE_INITIALISED, v.TargetMotionEstimator.UPDATE_ACCEPTED)
    np.testing.assert_allclose(est.relative_position, p, atol=0.02)
    np.testing.assert_allclose(est.target_velocity, vT, atol=0.05)
    assert est.trustworthy and est.update_count == 200
    assert est.covariance.shape == (9, 9)
    D = est.predict_target_motion(20, 0.05)
    assert D.shape == (21, 6)
    np.testing.assert_allclose(D[0, :3], 0, atol=1e-12)
    np.testing.assert_allclose(D[20, :3], vT * 1.0, atol=0.06)  # displacement after 1 s


def test_latency_and_too_old():
    est = v.TargetMotionEstimator()
    for _ in range(3):
        est.propagate([0, 0, 0], LEVEL)
    n, r = measurement(np.array([4.0, 0.0, 0.5]))
    assert est.update(n, r, steps_ago=2) == v.TargetMotionEstimator.UPDATE_INITIALISED
    assert est.steps_since_update == 2
    assert est.update(n, r, steps_ago=2000) == v.TargetMotionEstimator.UPDATE_TOO_OLD


def test_bad_input():
    est = v.TargetMotionEstimator()
    with pytest.raises(ValueError):
        est.update([0, 0, 1], 2.0)  # before the first propagate()
    est.propagate([0, 0, 0], LEVEL)
    with pytest.raises(ValueError, match="v_W"):
        est.propagate([0, np.nan, 0], LEVEL)
    with pytest.raises(ValueError, match="q_WB"):
        est.propagate([0, 0, 0], [0, 0, 1])
    with pytest.raises(ValueError):
        est.update([0, 0, -1], 2.0)  # behind the camera
    with pytest.raises(ValueError):
        est.update([0, 0, 1], -2.0)
    with pytest.raises(TypeError, match="n_C"):
        est.update("up", 2.0)
    with pytest.raises(ValueError):
        est.predict_target_motion(10, -0.05)
    cfg = v.TargetMotionEstimatorConfig()
    cfg.rangeNoise = 0
    with pytest.raises(ValueError, match="rangeNoise"):
        v.TargetMotionEstimator(cfg)
