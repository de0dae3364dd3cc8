"""The configuration structs: every field the C++ header declares is a property, the defaults are the documented
ones, validate() raises ValueError naming the field, assignments are checked."""
import re

import numpy as np
import pytest

import vispnmpc as v
from conftest import SOURCE_DIR, header_fields

M = SOURCE_DIR / "modules"
CONFIGS = [
    (v.ServoNMPCConfig, M / "nmpc/include/visp3/nmpc/vpServoNMPCConfig.h", "vpServoNMPCConfig"),
    (v.ServoNMPCCameraConfig, M / "nmpc/include/visp3/nmpc/vpServoNMPCCameraConfig.h", "vpServoNMPCCameraConfig"),
    (v.ServoNMPCTrackingConfig, M / "nmpc/include/visp3/nmpc/vpServoNMPCTracking.h", "vpServoNMPCTrackingConfig"),
    (v.TargetMotionEstimatorConfig, M / "estimation/include/visp3/estimation/vpTargetMotionEstimatorConfig.h",
     "vpTargetMotionEstimatorConfig"),
    (v.AprilTagDetectorOptions, M / "apriltag/include/visp3/apriltag/vpAprilTagDetectorOptions.h",
     "vpAprilTagDetectorOptions"),
    (v.QuadrotorParameters, M / "quadrotor/include/visp3/quadrotor/vpQuadrotorParameters.h", "vpQuadrotorParameters"),
]


@pytest.mark.parametrize("cls, header, name", CONFIGS, ids=[c[2] for c in CONFIGS])
def test_every_header_field_is_bound(cls, header, name):
    fields = header_fields(header, name)
    assert len(fields) >= 3
    obj = cls()
    missing = [f for f in fields if not hasattr(obj, f)]
    assert not missing, missing
    assert cls.__doc__ and all(getattr(cls, f).__doc__ for f in fields)


@pytest.mark.parametrize("cls, header, name", CONFIGS, ids=[c[2] for c in CONFIGS])
def test_every_field_docstring_ends_with_its_default(cls, header, name):
    obj = cls()
    for f in header_fields(header, name):
        value = getattr(obj, f)
        if isinstance(value, (v.ServoNMPCConfig, v.TargetMotionEstimatorConfig)):
            continue  # a nested configuration: its own fields state their defaults
        if hasattr(type(value), "__members__"):
            text = value.name
        else:
            text = repr(value.tolist() if isinstance(value, np.ndarray) else value)
        assert getattr(cls, f).__doc__.endswith(f"(default {text})."), (f, getattr(cls, f).__doc__)


def test_summary_fields_are_bound():
    fields = header_fields(M / "nmpc/include/visp3/nmpc/vpServoNMPCSummary.h", "vpServoNMPCSummary")
    missing = [f for f in fields if f != "nbTerms" and not hasattr(v.ServoNMPCSummary, f)]
    assert not missing, missing


def test_servo_nmpc_defaults_are_the_documented_ones():
    c = v.ServoNMPCConfig()
    assert (c.horizon, c.dt, c.maxIterations, c.maxSolveTime) == (20, 0.05, 10, 0.04)
    assert (c.cam.px, c.cam.py, c.cam.u0, c.cam.v0) == (448.1, 448.1, 376, 240)
    assert (c.boundUMin, c.boundUMax, c.boundVMin, c.boundVMax) == (97.5, 654.5, 72, 408)
    np.testing.assert_array_equal(c.p_BC, [0.1, 0, 0])
    np.testing.assert_array_equal(c.R_BC, [[0, 0, 1], [-1, 0, 0], [0, -1, 0]])
    np.testing.assert_array_equal(c.weightPosition, [1, 1, 20])
    np.testing.assert_array_equal(c.desiredRelativePosition, [2, 0, 0])
    assert c.constraint == v.ServoNMPCConfig.CONSTRAINT_TTC
    assert c.visibility == v.ServoNMPCConfig.VISIBILITY_ACTUAL
    assert c.solver == v.ServoNMPCConfig.SOLVER_STRUCTURED
    assert c.outageMode == v.ServoNMPCConfig.OUTAGE_PROPAGATE
    assert c.tiltMax == pytest.approx(np.radians(45)) and c.tiltSafety == pytest.approx(np.radians(75))
    assert (c.weightVisibility, c.weightTtc, c.tcMin, c.thrustMin, c.thrustMax) == (3e5, 500, 2, 2, 20)
    assert (c.weightSafetyDistance, c.safetyDistanceMargin, c.distanceMin) == (1e7, 0.15, 1)
    assert c.followTargetAcceleration is True and c.disturbanceTimeConstant == 1


def test_other_defaults_are_the_documented_ones():
    k = v.ServoNMPCCameraConfig()
    assert (k.horizon, k.dt, k.maxIterations, k.weightImageBound) == (10, 0.04, 3, 1e5)
    np.testing.assert_array_equal(k.twistMax, [0.5, 0.5, 0.5, 1, 1, 1])
    e = v.TargetMotionEstimatorConfig()
    assert (e.dt, e.pixelNoise, e.rangeNoise, e.maxLatencySteps, e.gateThreshold) == (0.05, 1.0, 0.03, 20, 16.27)
    assert e.motionModel == v.TargetMotionEstimatorConfig.MOTION_MANOEUVRE_HARMONIC
    assert e.manoeuvreFrequencies == [1.0]
    t = v.ServoNMPCTrackingConfig()
    assert t.maxPredictionVelocityStd == 1.0 and t.task.horizon == 20
    assert (t.standoffConfidence, t.standoffLookahead) == (1.5, 2.0)
    o = v.AprilTagDetectorOptions()
    assert (o.family, o.decimation, o.threads, o.useRoi) == (v.AprilTagFamily.TAG_36h11, 1.0, 1, False)
    p = v.QuadrotorParameters()
    assert (p.mass, p.innerRate) == (0.68, 1000)
    np.testing.assert_array_equal(p.dragCoefficients, [0.1, 0.1, 0.05])


def test_standard_gravity_is_the_header_constant_and_the_default_gravity():
    text = (SOURCE_DIR / "cmake/vispnmpc_config.h.in").read_text()
    header = float(re.search(r"constexpr double vpStandardGravity = ([0-9.]+);", text).group(1))
    assert v.STANDARD_GRAVITY == header
    assert v.QuadrotorParameters().gravity == header
    assert v.QuadrotorState.at_rest(0, 0, 1, 0).thrust == header  # hover thrust, mass-normalised


@pytest.mark.parametrize(
    "make, field, value",
    [
        (v.ServoNMPCConfig, "horizon", 0),
        (v.ServoNMPCConfig, "dt", -1.0),
        (v.ServoNMPCConfig, "thrustMax", np.nan),
        (v.ServoNMPCCameraConfig, "horizon", 0),
        (v.ServoNMPCCameraConfig, "dt", 2.0),
        (v.TargetMotionEstimatorConfig, "pixelNoise", 0.0),
        (v.TargetMotionEstimatorConfig, "tau", -1.0),
        (v.AprilTagDetectorOptions, "decimation", 9.0),
        (v.AprilTagDetectorOptions, "threads", 0),
        (v.QuadrotorParameters, "mass", -1.0),
    ],
)
def test_validate_names_the_field(make, field, value):
    c = make()
    c.validate()
    setattr(c, field, value)
    with pytest.raises(ValueError, match=field):
        c.validate()


def test_tracking_validate_names_nested_field():
    t = v.ServoNMPCTrackingConfig()
    t.task.horizon = 0  # nested configs are modified in place
    with pytest.raises(ValueError, match="horizon"):
        t.validate()
    t = v.ServoNMPCTrackingConfig()
    t.maxPredictionVelocityStd = -1
    with pytest.raises(ValueError, match="maxPredictionVelocityStd"):
        t.validate()
    t = v.ServoNMPCTrackingConfig()
    t.standoffConfidence = -1
    with pytest.raises(ValueError, match="standoffConfidence"):
        t.validate()


def test_assignments_are_checked():
    c = v.ServoNMPCConfig()
    with pytest.raises(ValueError, match="p_BC"):
        c.p_BC = [0.1, 0.0]
    with pytest.raises(ValueError, match="weightPosition"):
        c.weightPosition = [1, np.nan, 1]
    with pytest.raises(ValueError, match="R_BC"):
        c.R_BC = 2 * np.eye(3)
    with pytest.raises(TypeError):
        c.horizon = "ten"
    with pytest.raises(TypeError):
        c.constraint = 7
    c.drag = np.array([1, 2, 3], dtype=np.int32)  # integer arrays convert
    assert c.drag.dtype == np.float64
    np.testing.assert_array_equal(c.drag, [1, 2, 3])


@pytest.mark.parametrize("value", [
    [0.5, -1.25, 3.0],
    (0.5, -1.25, 3.0),
    np.array([0.5, -1.25, 3.0]),                                   # read in place
    np.array([0.5, 9.0, -1.25, 9.0, 3.0, 9.0])[::2],                # strided view
    np.array([0.5, -1.25, 3.0], dtype=">f8"),                      # big-endian
    np.array([0.5, -1.25, 3.0], dtype=np.float32),
    np.array([[0.5, -1.25, 3.0]]).T[:, 0],                          # column of a 2-D array
])
def test_every_array_like_is_read_the_same(value):
    c = v.ServoNMPCConfig()
    c.drag = value
    np.testing.assert_array_equal(c.drag, [0.5, -1.25, 3.0])
    if isinstance(value, np.ndarray):  # the field holds a copy, not the caller's array
        value[...] = 0
        np.testing.assert_array_equal(c.drag, [0.5, -1.25, 3.0])


def test_bad_array_likes_are_rejected_whatever_their_layout():
    c = v.ServoNMPCConfig()
    with pytest.raises(ValueError, match="drag"):
        c.drag = np.array([0.0, 1.0, np.inf, 2.0, 3.0, 4.0])[::2]
    with pytest.raises(ValueError, match="drag"):
        c.drag = np.zeros((3, 1))
    with pytest.raises(TypeError, match="drag"):
        c.drag = np.array([True, False, True])
    with pytest.raises(TypeError, match="drag"):
        c.drag = np.array([1j, 0, 0])
    with pytest.raises(TypeError, match="drag"):
        c.drag = None


def test_build_from_sets_the_camera_part():
    c = v.ServoNMPCConfig()
    bMc = np.eye(4)
    bMc[:3, :3] = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]
    bMc[0, 3] = 0.2
    c.build_from(v.CameraParameters(500, 500, 320, 240), bMc, 10, 630, 10, 470, 3.0)
    np.testing.assert_allclose(c.desiredRelativePosition, [3.2, 0, 0])
    np.testing.assert_allclose(c.p_BC, [0.2, 0, 0])
    with pytest.raises(ValueError, match="bMc"):
        c.build_from(v.CameraParameters(500, 500, 320, 240), np.eye(3), 10, 630, 10, 470, 3.0)
