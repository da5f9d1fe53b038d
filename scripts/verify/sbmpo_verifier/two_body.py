"""Two-body (+J2) truth, the verifier's own: replay an executed run in inertial space.

Written for the verifier from the definitions below (no code shared with the C++ truth,
include/sbmpo/spacecraft/sim/two_body.hpp, which integrates a different formulation with a
different integrator).

Frames and state
----------------
I: Earth-centred inertial, z the Earth's axis (J2 is symmetric about it). The target's LVLH
frame T: x = r/|r| (radial out), z = h/|h| with h = r x v (orbit normal), y = z x x
(along-track). C = [x y z] (columns in I) takes T components to I components.

The run's rows hold the relative state in T (state.hpp's layout): r_T, v_T (m, m/s: the
chaser relative to the target, seen in T, i.e. the time derivative of r_T in T), q body to T
(scalar first), omega the body rate RELATIVE TO T in body axes. With W the angular velocity of T
relative to I (in T), R = R(q):

    r_c = r_t + C r_T,    v_c = v_t + C (v_T + W x r_T)
    R_IB = C R,           w_B (inertial body rate) = omega + R^T W

and W = (|r| (a . z) / |h|, 0, |h| / |r|^2) for the target's position r, velocity v and total
acceleration a: dz/dt = (r x a)_perp / |h| turns the plane about x at rate |r| a_z / |h|, and x
turns in the plane at |h| / |r|^2.

Dynamics (each body on its own, in I):

    r'' = -mu r / |r|^3 + a_J2(r),   a_J2 = -3/2 J2 mu R_E^2 / |r|^5 (x (1 - 5 z^2/r^2),
                                                                    y (1 - 5 z^2/r^2),
                                                                    z (3 - 5 z^2/r^2))
    chaser:  + R_IB u / m (body thrust u)
    q_IB' = 1/2 q_IB * (0, w_B),    w_B' = J^-1 (tau + tau_gg - w_B x J w_B),
    tau_gg = 3 mu / |r_c|^3 (n x J n),  n = R_IB^T r_c / |r_c|     (when gravity_gradient)

Constants: mu = 3.986004418e14 m^3/s^2, R_E = 6378137 m (WGS-84 / EGM-96), J2 = 1.08262668e-3.

The target's orbit: classical elements at t = 0 (a, e, i, RAAN, argument of perigee, true
anomaly), a = (mu / n^2)^(1/3) when only the mean motion n is given. Perifocal position
p/(1 + e cos nu) (cos nu, sin nu, 0) and velocity sqrt(mu/p) (-sin nu, e + cos nu, 0), turned by
Rz(RAAN) Rx(i) Rz(argp).

Replay: from the run's first row (its time t0: the target is first carried from the epoch to
t0), each row's applied control is held to the next row; scipy's DOP853 with rtol 1e-13 and
absolute tolerances of 1e-7 m and 1e-10 m/s on the inertial positions and velocities (1e-12
on the quaternion, 1e-14 rad/s on the rate) integrates every interval separately (the control
switches at the rows).
"""
import math

import numpy as np
from scipy.integrate import solve_ivp

from .errors import InputError

MU = 3.986004418e14           # m^3/s^2
R_EARTH = 6378137.0           # m
J2_EARTH = 1.08262668e-3

RTOL = 1e-13
_ATOL = np.array([1e-7] * 3 + [1e-10] * 3 + [1e-7] * 3 + [1e-10] * 3 + [1e-12] * 4 + [1e-14] * 3)


class Truth:
    """Two-body truth settings (the YAML's closed_loop.truth with model: two_body).

    elements: dict with semi_major_axis_m (0 or absent: from mean_motion_rad_s),
    eccentricity (0), inclination_deg (51.6), raan_deg, arg_perigee_deg, true_anomaly_deg (0).
    """

    def __init__(self, mean_motion_rad_s=0.0, j2=False, gravity_gradient=False, elements=None):
        el = dict(elements or {})
        known = {"semi_major_axis_m", "eccentricity", "inclination_deg", "raan_deg",
                 "arg_perigee_deg", "true_anomaly_deg"}
        unknown = set(el) - known
        if unknown:
            raise InputError("truth.elements: unknown key(s) %s" % ", ".join(sorted(unknown)))
        a = float(el.get("semi_major_axis_m", 0.0))
        if a == 0.0:
            n = float(mean_motion_rad_s)
            if not (n > 0.0 and math.isfinite(n)):
                raise InputError("truth: mean_motion_rad_s must be positive when the "
                                 "semi-major axis is not given, got %r" % mean_motion_rad_s)
            a = (MU / (n * n)) ** (1.0 / 3.0)
        e = float(el.get("eccentricity", 0.0))
        if not 0.0 <= e < 1.0:
            raise InputError("truth.elements.eccentricity: must be in [0, 1), got %r" % e)
        if not (math.isfinite(a) and a * (1.0 - e) > R_EARTH):
            raise InputError("truth.elements.semi_major_axis_m: the perigee is below the "
                             "Earth's surface (a = %r m)" % a)
        self.a, self.e = a, e
        self.i = math.radians(float(el.get("inclination_deg", 51.6)))
        self.raan = math.radians(float(el.get("raan_deg", 0.0)))
        self.argp = math.radians(float(el.get("arg_perigee_deg", 0.0)))
        self.nu = math.radians(float(el.get("true_anomaly_deg", 0.0)))
        self.j2 = J2_EARTH if j2 else 0.0
        self.gravity_gradient = bool(gravity_gradient)

    @classmethod
    def from_dict(cls, d):
        if not isinstance(d, dict):
            raise InputError("truth: expected a mapping, got %r" % (d,))
        d = dict(d)
        model = d.pop("model", "two_body")
        if model != "two_body":
            raise InputError("truth.model: this replay is the two_body truth, got %r" % model)
        d.pop("tolerance", None)       # the C++ integrator's; the replay has its own
        elements = d.pop("elements", None)
        if elements is not None and not isinstance(elements, dict):
            raise InputError("truth.elements: expected a mapping, got %r" % (elements,))
        try:
            return cls(mean_motion_rad_s=d.pop("mean_motion_rad_s", 0.0),
                       j2=_flag(d.pop("j2", False), "j2"),
                       gravity_gradient=_flag(d.pop("gravity_gradient", False), "gravity_gradient"),
                       elements=elements)
        except InputError:
            raise
        except (TypeError, ValueError) as e:
            raise InputError("truth: a value is not a number: %s" % e)

    def target_at_epoch(self):
        return elements_to_state(self.a, self.e, self.i, self.raan, self.argp, self.nu)


def _flag(v, key):
    if not isinstance(v, bool):
        raise InputError("truth.%s: expected true or false, got %r" % (key, v))
    return v


def elements_to_state(a, e, i, raan, argp, nu, mu=MU):
    """Inertial position (m) and velocity (m/s) of classical elements (angles in rad)."""
    p = a * (1.0 - e * e)
    r = p / (1.0 + e * math.cos(nu))
    r_pf = np.array([r * math.cos(nu), r * math.sin(nu), 0.0])
    v_pf = math.sqrt(mu / p) * np.array([-math.sin(nu), e + math.cos(nu), 0.0])
    rot = _rz(raan) @ _rx(i) @ _rz(argp)
    return rot @ r_pf, rot @ v_pf


def _rz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rx(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def gravity(r, j2=0.0):
    """Point-mass plus J2 acceleration (m/s^2) at inertial position r (m)."""
    x, y, z = r
    r2 = x * x + y * y + z * z
    rn = math.sqrt(r2)
    g = -MU / (r2 * rn)
    ax, ay, az = g * x, g * y, g * z
    if j2:
        k = -1.5 * j2 * MU * R_EARTH ** 2 / (r2 * r2 * rn)
        f = 5.0 * z * z / r2
        ax += k * x * (1.0 - f)
        ay += k * y * (1.0 - f)
        az += k * z * (3.0 - f)
    return np.array([ax, ay, az])


def potential(r, j2=0.0):
    """Gravitational potential energy per unit mass (J/kg) whose gradient is -gravity()."""
    rn = float(np.linalg.norm(r))
    s = r[2] / rn
    return -MU / rn * (1.0 - j2 * (R_EARTH / rn) ** 2 * 0.5 * (3.0 * s * s - 1.0))


def lvlh(r, v, j2=0.0):
    """(C, W): the LVLH axes as columns in I, and T's angular velocity in T (rad/s)."""
    h = np.cross(r, v)
    hn, rn = np.linalg.norm(h), np.linalg.norm(r)
    x = r / rn
    z = h / hn
    y = np.cross(z, x)
    a = gravity(r, j2)
    return np.column_stack([x, y, z]), np.array([rn * a.dot(z) / hn, 0.0, hn / (rn * rn)])


def _qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw])


def _qmat(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def quaternion_of(m):
    """Unit quaternion (w >= 0) of a rotation matrix: the eigenvector of the largest eigenvalue
    of Bar-Itzhack's symmetric 4x4 matrix K (exact for an exact rotation, no branch)."""
    k = np.array([
        [m[0, 0] + m[1, 1] + m[2, 2], m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]],
        [m[2, 1] - m[1, 2], m[0, 0] - m[1, 1] - m[2, 2], m[0, 1] + m[1, 0], m[0, 2] + m[2, 0]],
        [m[0, 2] - m[2, 0], m[0, 1] + m[1, 0], m[1, 1] - m[0, 0] - m[2, 2], m[1, 2] + m[2, 1]],
        [m[1, 0] - m[0, 1], m[0, 2] + m[2, 0], m[1, 2] + m[2, 1], m[2, 2] - m[0, 0] - m[1, 1]],
    ]) / 3.0
    vals, vecs = np.linalg.eigh(k)
    q = vecs[:, int(np.argmax(vals))]
    return q if q[0] >= 0.0 else -q


def to_inertial(target_r, target_v, x, j2=0.0):
    """The 19-vector (target r, v; chaser r, v; q_IB; w_B) of relative state x (13) in T."""
    c, w = lvlh(target_r, target_v, j2)
    r_t, v_t = np.asarray(x[0:3], float), np.asarray(x[3:6], float)
    q = np.asarray(x[6:10], float)
    q = q / np.linalg.norm(q)
    omega = np.asarray(x[10:13], float)
    r_c = target_r + c @ r_t
    v_c = target_v + c @ (v_t + np.cross(w, r_t))
    rib = c @ _qmat(q)
    q_ib = quaternion_of(rib)
    w_b = omega + _qmat(q).T @ w
    return np.concatenate([target_r, target_v, r_c, v_c, q_ib, w_b])


def to_relative(y, j2=0.0):
    """The relative state (13, state.hpp's layout) of a 19-vector."""
    rt, vt, rc, vc = y[0:3], y[3:6], y[6:9], y[9:12]
    c, w = lvlh(rt, vt, j2)
    r_T = c.T @ (rc - rt)
    v_T = c.T @ (vc - vt) - np.cross(w, r_T)
    rtb = c.T @ _qmat(y[12:16])
    q = quaternion_of(rtb)
    omega = y[16:19] - rtb.T @ w
    return np.concatenate([r_T, v_T, q, omega])


def make_rhs(truth, mass, inertia):
    j = np.asarray(inertia, float)
    jinv = np.linalg.inv(j)
    j2 = truth.j2
    gg = truth.gravity_gradient

    def rhs(_t, y, u, tau):
        rt, vt, rc, vc, q, w = y[0:3], y[3:6], y[6:9], y[9:12], y[12:16], y[16:19]
        rib = _qmat(q)
        ac = gravity(rc, j2) + rib @ u / mass
        torque = tau - np.cross(w, j @ w)
        if gg:
            rn = np.linalg.norm(rc)
            nb = rib.T @ (rc / rn)
            torque = torque + 3.0 * MU / rn ** 3 * np.cross(nb, j @ nb)
        dq = 0.5 * _qmul(q, np.array([0.0, w[0], w[1], w[2]]))
        return np.concatenate([vt, gravity(rt, j2), vc, ac, dq, jinv @ torque])

    return rhs


def _propagate(rhs, y, t0, t1, u, tau):
    if t1 <= t0:
        return y
    sol = solve_ivp(rhs, (t0, t1), y, method="DOP853", rtol=RTOL, atol=_ATOL, args=(u, tau))
    if not sol.success:
        raise InputError("two-body replay: the integration failed on [%r, %r]: %s"
                         % (t0, t1, sol.message))
    out = sol.y[:, -1].copy()
    out[12:16] /= np.linalg.norm(out[12:16])
    return out


def replay(rows, truth, mass, inertia):
    """Relative states (N, 13) at the rows' times: the first row's state, then the applied
    controls (columns 14..19, body axes) flown in the two-body truth. rows: (N, >= 20)."""
    return dense_replay(rows, truth, mass, inertia, per_second=0.0, minimum=1)[0]


def dense_replay(rows, truth, mass, inertia, per_second=4.0, minimum=16):
    """The replay at dense sub-step times, for the verifier's goal, obstacle and approach checks:
    (states (M, 13), times (M,), row_of (M,), row_index (N,)) as dynamics.replay lays them out
    (each row interval cut into max(minimum, ceil(per_second dt)) equal parts; row_of the row
    whose control acts from that state on, row_index where each row's time is). The states at
    the cuts inside an interval are DOP853's dense output of the same integration that lands on
    the next row (7th order, far inside the integration tolerance at these step sizes)."""
    rows = np.asarray(rows, float)
    if rows.ndim != 2 or rows.shape[1] < 20 or len(rows) == 0:
        raise InputError("two-body replay: expected rows of at least 20 numbers, got shape %s"
                         % (rows.shape,))
    if not np.all(np.diff(rows[:, 0]) > 0.0):
        raise InputError("two-body replay: the times must increase")
    rhs = make_rhs(truth, mass, inertia)
    rt, vt = truth.target_at_epoch()
    zero = np.zeros(3)
    t0 = float(rows[0, 0])
    if t0 < 0.0:
        raise InputError("two-body replay: the first time is before the epoch (t = %r)" % t0)
    y = np.concatenate([rt, vt, rt, vt, [1.0, 0.0, 0.0, 0.0], zero])
    y = _propagate(rhs, y, 0.0, t0, zero, zero)
    y = to_inertial(y[0:3], y[3:6], rows[0, 1:14], truth.j2)
    states, times, row_of, row_index = [to_relative(y, truth.j2)], [t0], [0], [0]
    for i in range(len(rows) - 1):
        a, b = float(rows[i, 0]), float(rows[i + 1, 0])
        m = max(minimum, int(math.ceil((b - a) * per_second - 1e-9)))
        cuts = a + (b - a) * np.arange(1, m) / m
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=RTOL, atol=_ATOL,
                        args=(rows[i, 14:17], rows[i, 17:20]), dense_output=True)
        if not sol.success:
            raise InputError("two-body replay: the integration failed on [%r, %r]: %s"
                             % (a, b, sol.message))
        row_of[-1] = i
        for k, t in enumerate(cuts):
            yk = sol.sol(t)
            yk[12:16] /= np.linalg.norm(yk[12:16])
            states.append(to_relative(yk, truth.j2))
            times.append(float(t))
            row_of.append(i)
        y = sol.y[:, -1].copy()
        y[12:16] /= np.linalg.norm(y[12:16])
        states.append(to_relative(y, truth.j2))
        times.append(b)
        row_of.append(i + 1)
        row_index.append(len(states) - 1)
    return np.array(states), np.array(times), np.array(row_of), np.array(row_index)


def compare(rows, replayed):
    """The largest deviations of the rows' states from a replay: position (m), velocity (m/s),
    attitude (rad, the rotation angle between the two, q ~ -q) and rate (rad/s), with the row
    where each occurs."""
    rows = np.asarray(rows, float)
    s = rows[:, 1:14]
    dp = np.linalg.norm(s[:, 0:3] - replayed[:, 0:3], axis=1)
    dv = np.linalg.norm(s[:, 3:6] - replayed[:, 3:6], axis=1)
    qa = s[:, 6:10] / np.linalg.norm(s[:, 6:10], axis=1)[:, None]
    qb = replayed[:, 6:10]
    dot = np.abs(np.sum(qa * qb, axis=1))
    # conj(qa) * qb = (qa . qb, qa_w qb_v - qb_w qa_v - qa_v x qb_v)
    cross = np.linalg.norm(qa[:, 0:1] * qb[:, 1:4] - qb[:, 0:1] * qa[:, 1:4]
                           - np.cross(qa[:, 1:4], qb[:, 1:4]), axis=1)
    da = 2.0 * np.arctan2(cross, dot)
    dw = np.linalg.norm(s[:, 10:13] - replayed[:, 10:13], axis=1)
    report = {}
    for name, d in (("position_m", dp), ("velocity_mps", dv), ("attitude_rad", da),
                    ("rate_radps", dw)):
        k = int(np.argmax(d))
        report[name] = {"max": float(d[k]), "row": k, "t_s": float(rows[k, 0])}
    return report
