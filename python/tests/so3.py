"""Rotations in numpy, independent of the module: the exponential map and the quaternion (x, y, z, w) of a rotation
matrix and back (the tests' truth and the benchmark's plant)."""
import numpy as np


def rot(w):
    """Rodrigues: the rotation exp([w]x)."""
    th = np.linalg.norm(w)
    if th < 1e-15:
        return np.eye(3)
    k = w / th
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K


def quaternion(R):
    """(x, y, z, w) of the rotation matrix R (w > 0; R not a half turn)."""
    w = 0.5 * np.sqrt(max(1e-300, 1 + R[0, 0] + R[1, 1] + R[2, 2]))
    return np.array([(R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w), w])


def rotation(q):
    """The rotation matrix of the unit quaternion q = (x, y, z, w)."""
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
