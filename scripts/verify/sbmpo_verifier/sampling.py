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

Trajectory.at(u) gives the same curve at any parameter u = j + s (interval j, fraction s); the
approach rules use it to refine their worst value between dense poses. A dense pose's row is
the row whose control acts there (the row of sub-step state j; the final pose: the last row).
"""
import numpy as np

from . import rotations as rot
from .errors import InputError


class Poses:
    """t (P,), r (P, 3), v (P, 3), q (P, 4), R (P, 3, 3), row (P,) of the dense poses, and u
    (P,) their trajectory parameter (sub-step interval j plus fraction s)."""

    def __init__(self, t, r, v, q, row, u=None):
        self.t, self.r, self.v, self.q, self.row = t, r, v, q, row
        self.u = np.arange(len(t), dtype=float) if u is None else u
        self.R = rot.to_matrix_np(q)

    def __len__(self):
        return len(self.t)

    def subset(self, index):
        return Poses(self.t[index], self.r[index], self.v[index], self.q[index],
                     self.row[index], self.u[index])


class Trajectory:
    """The replay as a continuous curve: at(u) for u in [0, M - 1] (M sub-step states);
    u = j + s is the fraction s of the way through sub-step interval j."""

    def __init__(self, replay):
        st, tt = replay.states, replay.times
        self.p0, self.p1 = st[:-1, 0:3], st[1:, 0:3]
        self.v0, self.v1 = st[:-1, 3:6], st[1:, 3:6]
        self.q0, self.q1 = st[:-1, 6:10], st[1:, 6:10]
        self.t0 = tt[:-1]
        self.h = tt[1:] - tt[:-1]
        self.row_of = replay.row_of
        self.intervals = len(self.h)

    def at(self, u):
        u = np.asarray(u, dtype=float)
        j = np.clip(np.floor(u).astype(int), 0, self.intervals - 1)
        return self.interpolate(j, np.clip(u - j, 0.0, 1.0))

    def interpolate(self, j, s):
        s2, s3 = s * s, s * s * s
        hj = self.h[j][:, None]
        h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
        r = (h00[:, None] * self.p0[j] + (h10[:, None] * hj) * self.v0[j]
             + h01[:, None] * self.p1[j] + (h11[:, None] * hj) * self.v1[j])
        d00, d10, d01, d11 = 6 * s2 - 6 * s, 3 * s2 - 4 * s + 1, -6 * s2 + 6 * s, 3 * s2 - 2 * s
        v = (d00[:, None] * self.p0[j] / hj + d10[:, None] * self.v0[j]
             + d01[:, None] * self.p1[j] / hj + d11[:, None] * self.v1[j])
        q = rot.slerp_np(self.q0[j], self.q1[j], s)
        q /= np.linalg.norm(q, axis=1)[:, None]
        t = self.t0[j] + s * self.h[j]
        row = np.where(s < 1.0, self.row_of[j], self.row_of[j + 1])
        return Poses(t, r, v, q, row, j + s)


def dense_poses(replay, half_diagonal, max_step_m=0.02, trajectory=None, max_poses=None):
    """The dense poses of the module doc (trajectory: a Trajectory of replay, or None).

    Raises InputError if more than max_poses would be needed (an absurdly long or fast plan).
    """
    traj = trajectory or Trajectory(replay)
    b = np.stack([traj.p0, traj.p0 + traj.v0 * traj.h[:, None] / 3.0,
                  traj.p1 - traj.v1 * traj.h[:, None] / 3.0, traj.p1], axis=1)
    speed = 3.0 * np.linalg.norm(np.diff(b, axis=1), axis=2).max(axis=1)
    theta = rot.angle_between_np(traj.q0, traj.q1)
    m = np.maximum(1.0, np.ceil((speed + theta * half_diagonal) / max_step_m))
    if max_poses is not None and not m.sum() <= max_poses:
        raise InputError("the replayed trajectory needs %.3g poses %g m apart (more than %d): "
                         "too long or too fast to check" % (m.sum(), max_step_m, max_poses))
    m = m.astype(int)
    j = np.repeat(np.arange(len(m)), m)
    start = np.cumsum(m) - m
    s = (np.arange(len(j)) - start[j]) / m[j]
    j = np.append(j, len(m) - 1)          # the final state closes the trajectory
    s = np.append(s, 1.0)
    return traj.interpolate(j, s)
