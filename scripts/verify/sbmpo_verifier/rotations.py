"""Quaternions and rotations, written for the verifier from the definitions (no shared code).

Conventions
-----------
* A quaternion is ``(w, x, y, z)``, scalar first, Hamilton product
  ``(a0, a) * (b0, b) = (a0 b0 - a.b, a0 b + b0 a + a x b)``.
* The attitude quaternion ``q`` maps body to target: a vector with body components ``v_B`` has
  target components ``v_T = R(q) v_B``, where ``R(q)`` is the usual rotation matrix of ``q``.
* Euler angles ``[yaw, pitch, roll]`` (degrees in the scenario) are intrinsic Z-Y-X:
  ``R = Rz(yaw) Ry(pitch) Rx(roll)``, i.e. ``q = qz(yaw) * qy(pitch) * qx(roll)``.
* The angle between two attitudes is the rotation angle of ``conj(q1) * q2`` in ``[0, pi]``;
  ``q`` and ``-q`` are the same attitude. It is computed with ``atan2`` so that it stays
  accurate for tiny angles (``acos`` loses half the digits there).

Scalar functions take and return tuples of floats (fast for the integrator); the ``*_np``
functions work on ``(..., 4)`` numpy arrays.
"""
import math

import numpy as np


def qmul(a, b):
    """Hamilton product a * b of two scalar-first quaternions (tuples)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def qconj(q):
    return (q[0], -q[1], -q[2], -q[3])


def qnorm(q):
    return math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])


def qnormalize(q):
    n = qnorm(q)
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


def axis_angle(axis, angle):
    """Quaternion of a rotation by ``angle`` (rad) about the unit ``axis``."""
    s = math.sin(0.5 * angle)
    return (math.cos(0.5 * angle), axis[0] * s, axis[1] * s, axis[2] * s)


def from_euler_zyx_deg(yaw_deg, pitch_deg, roll_deg):
    """q = qz(yaw) * qy(pitch) * qx(roll): intrinsic Z-Y-X, R = Rz Ry Rx."""
    qz = axis_angle((0.0, 0.0, 1.0), math.radians(yaw_deg))
    qy = axis_angle((0.0, 1.0, 0.0), math.radians(pitch_deg))
    qx = axis_angle((1.0, 0.0, 0.0), math.radians(roll_deg))
    return qmul(qmul(qz, qy), qx)


def to_matrix(q):
    """Rotation matrix R(q) (rows as tuples) of a unit quaternion: v_T = R v_B."""
    w, x, y, z = q
    return ((1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
            (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
            (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)))


def rotate(q, v):
    """R(q) v for a unit quaternion q and a 3-vector v."""
    m = to_matrix(q)
    return (m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2])


def rotate_inverse(q, v):
    """R(q)^T v."""
    m = to_matrix(q)
    return (m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
            m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
            m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2])


def angle_between(q1, q2):
    """Rotation angle (rad, in [0, pi]) taking attitude q1 to q2; sign of q ignored."""
    d = qmul(qconj(q1), q2)
    vec = math.sqrt(d[1] * d[1] + d[2] * d[2] + d[3] * d[3])
    return 2.0 * math.atan2(vec, abs(d[0]))


# ---------------------------------------------------------------- numpy, vectorised


def qmul_np(a, b):
    aw, ax, ay, az = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bw, bx, by, bz = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def conj_np(q):
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def to_matrix_np(q):
    """(..., 4) unit quaternions -> (..., 3, 3) rotation matrices (v_T = R v_B)."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    m = np.empty(q.shape[:-1] + (3, 3))
    m[..., 0, 0] = 1 - 2 * (y * y + z * z)
    m[..., 0, 1] = 2 * (x * y - w * z)
    m[..., 0, 2] = 2 * (x * z + w * y)
    m[..., 1, 0] = 2 * (x * y + w * z)
    m[..., 1, 1] = 1 - 2 * (x * x + z * z)
    m[..., 1, 2] = 2 * (y * z - w * x)
    m[..., 2, 0] = 2 * (x * z - w * y)
    m[..., 2, 1] = 2 * (y * z + w * x)
    m[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return m


def angle_between_np(q1, q2):
    """Element-wise rotation angle (rad) between two (..., 4) arrays of attitudes."""
    d = qmul_np(conj_np(q1), q2)
    vec = np.linalg.norm(d[..., 1:], axis=-1)
    return 2.0 * np.arctan2(vec, np.abs(d[..., 0]))


def slerp_np(q0, q1, s):
    """Constant-rate interpolation q0 -> q1 (shortest way) at fractions s (broadcast).

    q(s) = q0 * exp(s * log(conj(q0) * q1)); the rotation angle grows linearly in s.
    """
    d = qmul_np(conj_np(q0), q1)
    d = np.where(d[..., :1] < 0.0, -d, d)
    vec = d[..., 1:]
    vnorm = np.linalg.norm(vec, axis=-1)
    half = np.arctan2(vnorm, d[..., 0])             # half rotation angle, in [0, pi/2]
    safe = np.where(vnorm > 0.0, vnorm, 1.0)
    axis = vec / safe[..., None]
    hs = half * s
    step = np.concatenate([np.cos(hs)[..., None], axis * np.sin(hs)[..., None]], axis=-1)
    return qmul_np(q0, step)
