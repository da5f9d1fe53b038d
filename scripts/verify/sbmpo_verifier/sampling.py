"""Dense poses along the replayed trajectory, for the obstacle and approach checks.

Between two consecutive RK4 sub-step states (t0, r0, v0, q0) and (t1, r1, v1, q1), h = t1 - t0,
the pose at fraction s in [0, 1] is

    r(s) = cubic Hermite of (r0, v0 h) and (r1, v1 h)     (v(s) = r'(s) / h)
    q(s) = slerp(q0, q1, s)                                (constant rotation rate)

The interval is cut into m equal steps in s, with m the smallest integer such that no point of
the chaser's box moves more than ``max_step_m`` (2 cm) between evaluated poses:

    m = ceil((3 max_k |b_(k+1) - b_k| + theta * half_diagonal) / max_step_m)

where b_k are the Bezier control points of the Hermite cubic (3 max |b_(k+1) - b_k| bounds
|dr/ds|) and theta is the rotation angle q0 -> q1 (a point at distance <= half_diagonal from the
centre moves at most half_diagonal * theta / m per step). Every sub-step state is itself a pose.
The Hermite cubic differs from the integrated path by O(h^4) (h <= 0.25 s by default).
"""
import numpy as np

from . import rotations as rot


class Poses:
    """t (P,), r (P, 3), v (P, 3), q (P, 4), R (P, 3, 3), row (P,) of the dense poses."""

    def __init__(self, t, r, v, q, row):
        self.t, self.r, self.v, self.q, self.row = t, r, v, q, row
        self.R = rot.to_matrix_np(q)

    def __len__(self):
        return len(self.t)

    def subset(self, index):
        return Poses(self.t[index], self.r[index], self.v[index], self.q[index],
                     self.row[index])


def dense_poses(replay, half_diagonal, max_step_m=0.02):
    st, tt = replay.states, replay.times
    p0, p1 = st[:-1, 0:3], st[1:, 0:3]
    v0, v1 = st[:-1, 3:6], st[1:, 3:6]
    q0, q1 = st[:-1, 6:10], st[1:, 6:10]
    h = (tt[1:] - tt[:-1])[:, None]
    b = np.stack([p0, p0 + v0 * h / 3.0, p1 - v1 * h / 3.0, p1], axis=1)
    speed = 3.0 * np.linalg.norm(np.diff(b, axis=1), axis=2).max(axis=1)
    theta = rot.angle_between_np(q0, q1)
    m = np.maximum(1, np.ceil((speed + theta * half_diagonal) / max_step_m)).astype(int)
    j = np.repeat(np.arange(len(m)), m)
    start = np.cumsum(m) - m
    s = (np.arange(len(j)) - start[j]) / m[j]
    # the final state closes the trajectory
    j = np.append(j, len(m) - 1)
    s = np.append(s, 1.0)
    s2, s3 = s * s, s * s * s
    hj = h[j]
    h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
    r = (h00[:, None] * p0[j] + (h10[:, None] * hj) * v0[j]
         + h01[:, None] * p1[j] + (h11[:, None] * hj) * v1[j])
    d00, d10, d01, d11 = 6 * s2 - 6 * s, 3 * s2 - 4 * s + 1, -6 * s2 + 6 * s, 3 * s2 - 2 * s
    v = (d00[:, None] * p0[j] / hj + d10[:, None] * v0[j]
         + d01[:, None] * p1[j] / hj + d11[:, None] * v1[j])
    q = rot.slerp_np(q0[j], q1[j], s)
    q /= np.linalg.norm(q, axis=1)[:, None]
    t = tt[j] + s * hj[:, 0]
    row = np.where(s < 1.0, replay.row_of[j], replay.row_of[j + 1])
    return Poses(t, r, v, q, row)
