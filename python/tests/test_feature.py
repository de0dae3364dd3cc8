"""FeatureSphereSO3 and SphereSO3: boxplus / boxminus identities, the interaction matrix against finite differences
of the error under a camera motion, and bad input."""
import numpy as np
import pytest

import vispnmpc as v
from so3 import rot


def test_build_from_point_bearing_and_range():
    P = np.array([0.3, -0.2, 1.5])
    s = v.FeatureSphereSO3.from_point(P)
    assert s.range == pytest.approx(np.linalg.norm(P))
    np.testing.assert_allclose(s.bearing, P / np.linalg.norm(P), atol=1e-12)
    s2 = v.FeatureSphereSO3.from_normalized(0.2, -0.1, 2.0)
    np.testing.assert_allclose(s2.bearing * s2.range, [0.4, -0.2, 2.0], atol=1e-12)
    cam = v.CameraParameters(400, 400, 320, 240)
    s3 = v.FeatureSphereSO3.from_pixel(400.0, 200.0, cam, 3.0)  # (u, v) = column, row
    xy = np.array([(400 - 320) / 400, (200 - 240) / 400, 1.0])
    np.testing.assert_allclose(s3.bearing, xy / np.linalg.norm(xy), atol=1e-12)


def test_default_is_identity():
    s = v.FeatureSphereSO3()
    np.testing.assert_allclose(s.bearing, [0, 0, 1])
    assert s.range == 1.0
    np.testing.assert_allclose(s.s, [0, 0, 1], atol=1e-15)


def test_boxplus_boxminus_identities():
    rng = np.random.default_rng(1)
    for _ in range(20):
        a, b = rng.normal(size=3), rng.normal(size=3)
        a[2], b[2] = abs(a[2]) + 0.5, abs(b[2]) + 0.5
        q1, q2 = v.SphereSO3.from_bearing(a), v.SphereSO3.from_bearing(b)
        d = q1.boxminus(q2)
        assert d.shape == (2,)
        np.testing.assert_allclose(q2.boxplus(d).bearing, q1.bearing, atol=1e-9)
        # the norm of the tangent difference is the angle between the bearings
        assert np.linalg.norm(d) == pytest.approx(np.arccos(np.clip(q1.bearing @ q2.bearing, -1, 1)), abs=1e-9)
        t = rng.normal(size=2) * 0.3
        np.testing.assert_allclose(q1.boxplus(t).boxminus(q1), t, atol=1e-9)
    s1, s2 = v.FeatureSphereSO3.from_bearing(a, 2.0), v.FeatureSphereSO3.from_bearing(b, 3.0)
    np.testing.assert_allclose(s2.boxplus(s1.boxminus(s2)).bearing, s1.bearing, atol=1e-9)


def test_interaction_matches_finite_differences():
    """L's rows are the rates of the tangent coordinates a (q(t+h) = q(t) [+] a) and of the range under a camera
    twist, and at s = s* the rate of the error."""
    P_c = np.array([0.4, -0.3, 2.0])
    s = v.FeatureSphereSO3.from_point(P_c)
    L = s.interaction()
    assert L.shape == (3, 6)
    s_star = v.FeatureSphereSO3.from_point(P_c)
    h = 1e-6
    for j in range(6):
        vel = np.zeros(6)
        vel[j] = 1.0
        # the camera moves by the twist for h: the static point is seen at R^T (P - t)
        s_new = v.FeatureSphereSO3.from_point(rot(vel[3:] * h).T @ (P_c - vel[:3] * h))
        a = s_new.sphere_element.boxminus(s.sphere_element)
        np.testing.assert_allclose(a / h, L[:2, j], atol=1e-5)
        assert (s_new.range - s.range) / h == pytest.approx(L[2, j], abs=1e-5)
        np.testing.assert_allclose(s_new.error(s_star) / h, L[:, j], atol=1e-5)
    assert s.interaction(v.SELECT_RANGE).shape == (1, 6)
    assert s.error(s_star, v.SELECT_TANGENT).shape == (2,)


def test_error_is_angle_and_range_difference():
    s = v.FeatureSphereSO3.from_bearing([0.0, 0.0, 1.0], 2.0)
    s_star = v.FeatureSphereSO3.from_bearing([np.sin(0.3), 0.0, np.cos(0.3)], 1.5)
    e = s.error(s_star)
    assert np.linalg.norm(e[:2]) == pytest.approx(0.3, abs=1e-12)
    assert e[2] == pytest.approx(0.5)


@pytest.mark.parametrize(
    "call, exc, word",
    [
        (lambda: v.FeatureSphereSO3.from_bearing([0, 0, 1], -1.0), ValueError, ""),
        (lambda: v.FeatureSphereSO3.from_bearing([0, 0, 0], 1.0), ValueError, ""),
        (lambda: v.FeatureSphereSO3.from_bearing([0, np.nan, 1], 1.0), ValueError, "bearing"),
        (lambda: v.FeatureSphereSO3.from_bearing([0, 1], 1.0), ValueError, "bearing"),
        (lambda: v.FeatureSphereSO3.from_bearing([[0, 0, 1]], 1.0), ValueError, "bearing"),
        (lambda: v.FeatureSphereSO3.from_bearing("abc", 1.0), TypeError, "bearing"),
        (lambda: v.FeatureSphereSO3.from_bearing(["a", "b", "c"], 1.0), TypeError, "bearing"),
        (lambda: v.FeatureSphereSO3.from_bearing(None, 1.0), TypeError, "bearing"),
        (lambda: v.FeatureSphereSO3.from_point([0, 0, 0]), ValueError, ""),
        (lambda: v.FeatureSphereSO3.from_normalized(0.1, 0.1, -1.0), ValueError, ""),
        (lambda: v.FeatureSphereSO3.from_pixel(np.inf, 1.0, v.CameraParameters(1, 1, 0, 0), 1.0), ValueError, "u"),
        (lambda: v.SphereSO3.from_bearing([1, 2]), ValueError, "n"),
        (lambda: v.SphereSO3().boxplus([1, 2, 3]), ValueError, "a"),
        (lambda: v.CameraParameters(np.nan, 1, 0, 0), ValueError, "px"),
    ],
)
def test_bad_input(call, exc, word):
    with pytest.raises(exc, match=word):
        call()


def test_bad_input_leaves_feature_unchanged():
    s = v.FeatureSphereSO3.from_bearing([0.1, 0.0, 1.0], 2.0)
    before = s.bearing.copy()
    with pytest.raises(ValueError):
        s.build_from_bearing([0, 0, 1], 0.0)
    np.testing.assert_array_equal(s.bearing, before)
    assert s.range == 2.0
