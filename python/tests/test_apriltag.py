"""AprilTagFeatureDetector on the recorded gate sequence: the detected centre and range agree with the recorded truth,
the feature is the detection's bearing and range, and bad images raise."""
import numpy as np
import pytest

import vispnmpc as v
from conftest import SOURCE_DIR

SEQ = SOURCE_DIR / "data/gate"


@pytest.fixture(scope="module")
def seq():
    return v.AprilTagSequence(str(SEQ))


def test_detections_match_the_recorded_truth(seq):
    det = v.AprilTagFeatureDetector(seq.camera_parameters, seq.tag_size)
    found = 0
    for k in range(0, seq.nb_frames, 20):
        I = seq.read_frame(k)
        assert I.dtype == np.uint8 and I.shape == (seq.height, seq.width)
        x = seq.state(k)
        d = det.detect_id(I, seq.tag_id)
        if d is None:
            continue
        found += 1
        assert np.hypot(*(d.centre - [x["true_u"], x["true_v"]])) < 2.0  # pixels
        assert d.rangePose == pytest.approx(x["true_range"], rel=0.03)
        assert d.corners.shape == (4, 2) and d.poseValid and d.cMo.shape == (4, 4)
        s = det.build_feature(d)
        np.testing.assert_allclose(s.bearing, d.bearing, atol=1e-12)
        assert s.range == pytest.approx(d.rangePose)
        assert det.build_feature(d, v.RangeMethod.RANGE_FROM_APPARENT_SIZE).range == pytest.approx(d.rangeSize)
    assert found >= 5
    assert det.last_detection_time > 0


def test_all_tags_and_no_tag(seq):
    det = v.AprilTagFeatureDetector(seq.camera_parameters, seq.tag_size)
    assert det.detect(np.zeros((480, 640), np.uint8)) == []
    assert det.detect_id(np.full((480, 640), 255, np.uint8), -1) is None
    dets = det.detect(seq.read_frame(0))
    assert all(isinstance(d, v.AprilTagDetection) for d in dets)


def test_bad_input(seq):
    det = v.AprilTagFeatureDetector(seq.camera_parameters, seq.tag_size)
    with pytest.raises(TypeError, match="image"):
        det.detect(np.zeros((100, 100), np.float32))
    with pytest.raises(TypeError, match="image"):
        det.detect([[0, 1], [2, 3]])
    with pytest.raises(ValueError, match="image"):
        det.detect(np.zeros((100, 100, 3), np.uint8))
    with pytest.raises(ValueError):
        det.detect(np.zeros((4, 4), np.uint8))  # below the smallest image side
    with pytest.raises(ValueError):
        v.AprilTagFeatureDetector(seq.camera_parameters, -0.1)
    o = v.AprilTagDetectorOptions()
    o.decimation = 0
    with pytest.raises(ValueError, match="decimation"):
        v.AprilTagFeatureDetector(seq.camera_parameters, 0.1, o)
    with pytest.raises(ValueError):
        det.border_margin = -1
    with pytest.raises(RuntimeError):
        v.read_image("/nonexistent.png")
    with pytest.raises(RuntimeError):
        v.AprilTagSequence("/nonexistent")
