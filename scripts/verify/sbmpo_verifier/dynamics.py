"""Spacecraft dynamics, RK4 replay and the closed-form Clohessy-Wiltshire drift.

State (13): r_T (m), v_T (m/s), q (body->T, scalar first), omega (rad/s, body rate relative
to T, body axes). Control: thrust u_B (N) and torque tau_B (N m), body axes, held constant
over [t_i, t_(i+1)) (row i of the plan).

With n the mean motion (0 in free space), c = (0, 0, n) the rate of T in T, R = R(q) and
omega_I = omega + R^T c (the inertial body rate):

    r'     = v
    v'     = R u / m + a_nat,  a_nat = (3 n^2 x + 2 n vy, -2 n vx, -n^2 z)   (0 in free space)
    q'     = 1/2 q * (0, omega)                                                (Hamilton)
    omega' = J^-1 (tau + tau_gg - omega_I x J omega_I) + omega x (R^T c)
    tau_gg = 3 n^2 rhat x J rhat, rhat = R^T (1, 0, 0)      (only with gravity_gradient)

(omega' follows from Euler's equation for omega_I and d/dt (R^T c) = (R^T c) x omega.)
R(q) is evaluated as the rotation of q/|q|, so the RK4 stages, whose quaternion is not
exactly unit, still rotate rigidly; q is renormalised after every sub-step.

Replay: each row interval dt is cut into max(16, ceil(K dt)) equal RK4 sub-steps (K sub-steps
per second, default 4), integrated open loop from row 0's state.

Clohessy-Wiltshire (free drift, u = 0) derived from the HCW equations above: y'' = -2 n x'
integrates to y' = vy0 - 2 n (x - x0); substituted, x'' + n^2 x = 2 n vy0 + 4 n^2 x0, so with
c = cos nt, s = sin nt:

    x  = (4 - 3c) x0 + s/n vx0 + 2(1 - c)/n vy0
    y  = 6(s - nt) x0 + y0 - 2(1 - c)/n vx0 + (4s - 3nt)/n vy0
    z  = c z0 + s/n vz0
    vx = 3 n s x0 + c vx0 + 2 s vy0
    vy = -6 n (1 - c) x0 - 2 s vx0 + (4c - 3) vy0
    vz = -n s z0 + c vz0

(evaluated with 1 - c = 2 sin^2(nt/2) and a series for s - nt at small nt, so that a small
mean motion loses no digits; (4s - 3nt)/n = 4(s - nt)/n + t.)
"""
import math

import numpy as np


def make_rhs(spacecraft, dynamics):
    """f(state, u, tau) -> state derivative (list), for the given spacecraft and dynamics."""
    inv_m = 1.0 / spacecraft.mass
    (j00, j01, j02), (j10, j11, j12), (j20, j21, j22) = spacecraft.inertia
    (i00, i01, i02), (i10, i11, i12), (i20, i21, i22) = spacecraft.inertia_inv
    n = dynamics.mean_motion if dynamics.model == "hcw" else 0.0
    gg = 3.0 * n * n if dynamics.gravity_gradient else 0.0
    n2 = n * n

    def rhs(s, u, tau):
        x, y, z, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz = s
        k = 2.0 / (qw * qw + qx * qx + qy * qy + qz * qz)
        r00 = 1.0 - k * (qy * qy + qz * qz)
        r01 = k * (qx * qy - qw * qz)
        r02 = k * (qx * qz + qw * qy)
        r10 = k * (qx * qy + qw * qz)
        r11 = 1.0 - k * (qx * qx + qz * qz)
        r12 = k * (qy * qz - qw * qx)
        r20 = k * (qx * qz - qw * qy)
        r21 = k * (qy * qz + qw * qx)
        r22 = 1.0 - k * (qx * qx + qy * qy)
        ux, uy, uz = u
        ax = (r00 * ux + r01 * uy + r02 * uz) * inv_m
        ay = (r10 * ux + r11 * uy + r12 * uz) * inv_m
        az = (r20 * ux + r21 * uy + r22 * uz) * inv_m
        tx, ty, tz = tau
        if n != 0.0:
            ax += 3.0 * n2 * x + 2.0 * n * vy
            ay -= 2.0 * n * vx
            az -= n2 * z
            cx, cy, cz = n * r20, n * r21, n * r22        # R^T c
        else:
            cx = cy = cz = 0.0
        ox, oy, oz = wx + cx, wy + cy, wz + cz            # omega_I
        hx = j00 * ox + j01 * oy + j02 * oz
        hy = j10 * ox + j11 * oy + j12 * oz
        hz = j20 * ox + j21 * oy + j22 * oz
        mx = tx - (oy * hz - oz * hy)
        my = ty - (oz * hx - ox * hz)
        mz = tz - (ox * hy - oy * hx)
        if gg != 0.0:
            ex, ey, ez = r00, r01, r02                    # R^T (1, 0, 0)
            jx = j00 * ex + j01 * ey + j02 * ez
            jy = j10 * ex + j11 * ey + j12 * ez
            jz = j20 * ex + j21 * ey + j22 * ez
            mx += gg * (ey * jz - ez * jy)
            my += gg * (ez * jx - ex * jz)
            mz += gg * (ex * jy - ey * jx)
        return [vx, vy, vz, ax, ay, az,
                0.5 * (-qx * wx - qy * wy - qz * wz),
                0.5 * (qw * wx + qy * wz - qz * wy),
                0.5 * (qw * wy - qx * wz + qz * wx),
                0.5 * (qw * wz + qx * wy - qy * wx),
                i00 * mx + i01 * my + i02 * mz + (wy * cz - wz * cy),
                i10 * mx + i11 * my + i12 * mz + (wz * cx - wx * cz),
                i20 * mx + i21 * my + i22 * mz + (wx * cy - wy * cx)]

    return rhs


def rk4_step(rhs, s, u, tau, h, normalize=True):
    """One classical RK4 step of length h; the quaternion is renormalised afterwards."""
    k1 = rhs(s, u, tau)
    k2 = rhs([a + 0.5 * h * b for a, b in zip(s, k1)], u, tau)
    k3 = rhs([a + 0.5 * h * b for a, b in zip(s, k2)], u, tau)
    k4 = rhs([a + h * b for a, b in zip(s, k3)], u, tau)
    h6 = h / 6.0
    out = [a + h6 * (b + 2.0 * c + 2.0 * d + e) for a, b, c, d, e in zip(s, k1, k2, k3, k4)]
    if normalize:
        qn = math.sqrt(out[6] ** 2 + out[7] ** 2 + out[8] ** 2 + out[9] ** 2)
        out[6] /= qn
        out[7] /= qn
        out[8] /= qn
        out[9] /= qn
    return out


def substeps(dt, per_second, minimum=16):
    """Sub-steps for a row interval: at least ``minimum``, none longer than 1/per_second."""
    return max(minimum, int(math.ceil(dt * per_second - 1e-9)))


class Replay:
    """Open-loop replay: every sub-step state, with its time and the row it belongs to.

    states (M, 13), times (M,), row_of (M,): the row whose control acts from that sub-step
    state on (the last state has the last row), row_index (rows,): where each row's time is.
    """

    def __init__(self, states, times, row_of, row_index):
        self.states = states
        self.times = times
        self.row_of = row_of
        self.row_index = row_index


def replay(spacecraft, dynamics, times, x0, controls, per_second=4.0):
    """Integrate from state x0 at times[0] through every row's control."""
    rhs = make_rhs(spacecraft, dynamics)
    s = [float(v) for v in x0]
    qn = math.sqrt(sum(v * v for v in s[6:10]))
    s[6:10] = [v / qn for v in s[6:10]]
    out_s, out_t, out_row, row_index = [s], [float(times[0])], [0], [0]
    for i in range(len(times) - 1):
        t0, dt = float(times[i]), float(times[i + 1]) - float(times[i])
        m = substeps(dt, per_second)
        h = dt / m
        u, tau = tuple(controls[i][:3]), tuple(controls[i][3:6])
        for k in range(m):
            s = rk4_step(rhs, s, u, tau, h)
            out_s.append(s)
            out_t.append(t0 + (k + 1) * h if k + 1 < m else float(times[i + 1]))
            out_row.append(i if k + 1 < m else i + 1)
        out_row[-1 - m] = i
        row_index.append(len(out_s) - 1)
    return Replay(np.asarray(out_s), np.asarray(out_t), np.asarray(out_row), np.asarray(row_index))


def free_drift(n, r0, v0, t):
    """Positions (and velocities) of an unforced drift from (r0, v0) at times t.

    n = 0: straight line. n > 0: the closed-form Clohessy-Wiltshire solution (module doc).
    r0, v0 broadcast as (..., 3); t as (...). Returns (r, v) arrays (..., 3).
    """
    r0, v0, t = np.asarray(r0, float), np.asarray(v0, float), np.asarray(t, float)
    if n == 0.0:
        return r0 + v0 * t[..., None], np.broadcast_to(v0, np.broadcast(r0, t[..., None]).shape)
    x0, y0, z0 = r0[..., 0], r0[..., 1], r0[..., 2]
    vx0, vy0, vz0 = v0[..., 0], v0[..., 1], v0[..., 2]
    nt = n * t
    c, s = np.cos(nt), np.sin(nt)
    omc = 2.0 * np.sin(0.5 * nt) ** 2                 # 1 - cos nt, without cancellation
    smx = _sin_minus_x(nt)                            # sin nt - nt, without cancellation
    x = (1.0 + 3.0 * omc) * x0 + s / n * vx0 + 2.0 * omc / n * vy0
    y = 6.0 * smx * x0 + y0 - 2.0 * omc / n * vx0 + (4.0 * smx / n + 1.0 * t) * vy0
    z = c * z0 + s / n * vz0
    vx = 3.0 * n * s * x0 + c * vx0 + 2.0 * s * vy0
    vy = -6.0 * n * omc * x0 - 2.0 * s * vx0 + (1.0 - 4.0 * omc) * vy0
    vz = -n * s * z0 + c * vz0
    return np.stack([x, y, z], axis=-1), np.stack([vx, vy, vz], axis=-1)


def _sin_minus_x(x):
    """sin x - x, by its Taylor series where the difference would cancel (|x| < 0.1)."""
    x = np.asarray(x, dtype=float)
    x2 = x * x
    series = -x * x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0 * (
        1.0 - x2 / 110.0))))
    return np.where(np.abs(x) < 0.1, series, np.sin(x) - x)
