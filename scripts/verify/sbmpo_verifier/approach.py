"""Approach rules: corridor cone, closing speed, keep-out sphere, plume, passive safety.

Definitions (p the port position, a the unit port axis, both in T; rho = |r - p|):

* corridor: rho <= cone.range_m and angle(r - p, a) <= cone.half_angle_deg (a position with
  rho < 1e-9 counts as inside). Without a cone block the corridor is empty.
* cone rule: every evaluated position with rho <= cone.range_m is in the corridor;
  margin = half_angle_deg - angle (deg).
* closing speed: s = -v.(r - p)/rho (positive when closing on the port) must not exceed
  max(floor_mps, per_m * rho); margin = limit - s (m/s). Positions with rho < 1e-9 have no
  direction and are skipped (counted in the report).
* keep-out sphere: |r - center| >= radius_m at every evaluated position outside the corridor;
  margin = |r - center| - radius_m (m).
* plume: thrust acts per body axis; u_k > 0 fires the thruster that exhausts along -e_k, u_k < 0
  the one exhausting along +e_k; a thruster fires when |u_k| > 1e-9 max_thrust_k. Within
  plume.range_m of the port (rho <= range_m), the exhaust direction in T (R times the body
  direction) must make an angle >= half_angle_deg with the unit vector from the chaser's
  centre to the port; margin = angle - half_angle_deg (deg). Evaluated at every dense pose
  (which include every RK4 sub-step state) with the control of the row it belongs to, and at
  each row's end state with that row's control (the control holds up to t_(i+1)). Poses with
  rho < 1e-9 have no direction and are skipped (counted in the report).
* passive safety: from every CSV row whose position (the CSV's state, not the replay's) is
  outside the corridor, the free drift (no thrust, no torque) under the scenario's dynamics
  (straight line in free space, closed-form Clohessy-Wiltshire under HCW, dynamics.py) must
  keep |r(t) - center| >= radius_m for t in [0, horizon_s]. Free space: the exact closest
  point of the segment. HCW: the distance every 1 s, then golden-section refinement (1e-9 s)
  in [t_k - 1, t_k + 1] around every sampled local minimum (the interval ends included).
  margin = min distance - radius_m (m).

Each rule reports its worst margin, where it occurs, and passes when margin >= -tolerance
(1e-3 deg for angles, 1e-5 m/s for speeds, 1e-3 m for distances by default). These
tolerances exist only for the floating-point and integration differences between the
planner's integrator and the verifier's; they are not design margins.
"""
import math

import numpy as np

from . import dynamics as dyn

TINY_RANGE_M = 1e-9
FIRING_FRACTION = 1e-9
GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


def _angle_deg(u, w):
    """Angle (deg) between the rows of u and w (..., 3); atan2 keeps small angles accurate."""
    c = np.linalg.norm(np.cross(u, w), axis=-1)
    d = np.einsum("...i,...i->...", u, w)
    return np.degrees(np.arctan2(c, d))


def corridor_mask(ap, r):
    """Boolean array: which positions (P, 3) are inside the approach corridor."""
    r = np.asarray(r, dtype=float).reshape(-1, 3)
    if ap is None or ap.cone is None or ap.port_position is None:
        return np.zeros(len(r), dtype=bool)
    rel = r - np.asarray(ap.port_position)
    rho = np.linalg.norm(rel, axis=1)
    ang = _angle_deg(rel, np.broadcast_to(ap.port_axis, rel.shape))
    return (rho <= ap.cone["range_m"]) & ((rho < TINY_RANGE_M) | (ang <= ap.cone["half_angle_deg"]))


def _worst(margin, t, row, unit, tol, extra=None):
    """Result dict of a rule from its margins at evaluated points (may be empty)."""
    res = {"unit": unit, "tolerance": tol, "evaluated": int(len(margin))}
    if len(margin) == 0:
        res.update({"pass": True, "margin": None, "t_s": None, "row": None,
                    "note": "not applicable: no evaluated point falls under the rule"})
    else:
        k = int(np.argmin(margin))
        res.update({"pass": bool(margin[k] >= -tol), "margin": float(margin[k]),
                    "t_s": float(t[k]), "row": int(row[k])})
    if extra:
        res.update(extra)
    return res


def cone_rule(ap, poses, tol_deg):
    rel = poses.r - np.asarray(ap.port_position)
    rho = np.linalg.norm(rel, axis=1)
    sel = rho <= ap.cone["range_m"]
    ang = np.where(rho[sel] < TINY_RANGE_M, 0.0,
                   _angle_deg(rel[sel], np.broadcast_to(ap.port_axis, rel[sel].shape)))
    res = _worst(ap.cone["half_angle_deg"] - ang, poses.t[sel], poses.row[sel], "deg", tol_deg)
    if res["margin"] is not None:
        res["angle_deg"] = ap.cone["half_angle_deg"] - res["margin"]
    return res


def closing_speed_rule(ap, poses, tol_mps):
    rel = poses.r - np.asarray(ap.port_position)
    rho = np.linalg.norm(rel, axis=1)
    sel = rho >= TINY_RANGE_M
    s = -np.einsum("ij,ij->i", poses.v[sel], rel[sel]) / rho[sel]
    limit = np.maximum(ap.closing_speed["floor_mps"], ap.closing_speed["per_m"] * rho[sel])
    skipped = int((~sel).sum())
    res = _worst(limit - s, poses.t[sel], poses.row[sel], "m/s", tol_mps,
                 {"skipped_at_port": skipped})
    if skipped:
        res["note_port"] = ("%d evaluated pose(s) within 1e-9 m of the port have no closing "
                            "direction and were skipped" % skipped)
    if res["margin"] is not None:
        k = int(np.argmin(limit - s))
        res.update({"closing_speed_mps": float(s[k]), "limit_mps": float(limit[k]),
                    "range_m": float(rho[sel][k])})
    return res


def keep_out_rule(ap, poses, in_corridor, tol_m):
    sel = ~in_corridor
    dist = np.linalg.norm(poses.r[sel] - np.asarray(ap.keep_out["center"]), axis=1)
    return _worst(dist - ap.keep_out["radius_m"], poses.t[sel], poses.row[sel], "m", tol_m)


def plume_rule(ap, poses, controls, max_thrust, extra_points, tol_deg):
    """extra_points: (t, r, R, row) arrays of row-end states with their row's control."""
    t = np.concatenate([poses.t, extra_points[0]])
    r = np.concatenate([poses.r, extra_points[1]])
    R = np.concatenate([poses.R, extra_points[2]])
    row = np.concatenate([poses.row, extra_points[3]])
    to_port = np.asarray(ap.port_position) - r
    rho = np.linalg.norm(to_port, axis=1)
    near = rho <= ap.plume["range_m"]
    skipped = int((near & (rho < TINY_RANGE_M)).sum())
    sel = near & (rho >= TINY_RANGE_M)
    u = np.asarray(controls)[row[sel], 0:3]
    firing = np.abs(u) > FIRING_FRACTION * np.asarray(max_thrust)
    unit = to_port[sel] / rho[sel][:, None]
    margins, where, axes = [], [], []
    for k in range(3):
        f = firing[:, k]
        if not np.any(f):
            continue
        exhaust = -np.sign(u[f, k])[:, None] * R[sel][f][:, :, k]   # R times -/+ e_k
        margins.append(_angle_deg(exhaust, unit[f]) - ap.plume["half_angle_deg"])
        where.append(np.nonzero(sel)[0][f])
        axes.append(np.full(int(f.sum()), k))
    m = np.concatenate(margins) if margins else np.zeros(0)
    w = np.concatenate(where) if where else np.zeros(0, dtype=int)
    ax = np.concatenate(axes) if axes else np.zeros(0, dtype=int)
    res = _worst(m, t[w], row[w], "deg", tol_deg, {"skipped_at_port": skipped})
    if skipped:
        res["note_port"] = ("%d evaluated pose(s) within 1e-9 m of the port have no direction "
                            "to the port and were skipped" % skipped)
    if len(m):
        k = int(np.argmin(m))
        res["thruster_axis"] = "xyz"[int(ax[k])]
        res["angle_deg"] = float(m[k] + ap.plume["half_angle_deg"])
    return res


def passive_safety_rule(ap, n, rows_t, rows_r, rows_v, rows_index, tol_m):
    """rows_*: the CSV rows outside the corridor (times, positions, velocities, row numbers)."""
    horizon = ap.passive_safety["horizon_s"]
    center = np.asarray(ap.keep_out["center"])
    radius = ap.keep_out["radius_m"]
    if len(rows_r) == 0:
        return _worst(np.zeros(0), [], [], "m", tol_m, {"horizon_s": horizon})
    if n == 0.0:
        dmin, tmin = _line_min_distance(rows_r - center, rows_v, horizon)
    else:
        dmin, tmin = _cw_min_distance(n, rows_r, rows_v, center, horizon)
    res = _worst(dmin - radius, rows_t, rows_index, "m", tol_m, {"horizon_s": horizon})
    k = int(np.argmin(dmin))
    res.update({"min_distance_m": float(dmin[k]), "drift_time_s": float(tmin[k])})
    return res


def _line_min_distance(rel, v, horizon):
    vv = np.einsum("ij,ij->i", v, v)
    t = np.where(vv > 0.0, -np.einsum("ij,ij->i", rel, v) / np.where(vv > 0.0, vv, 1.0), 0.0)
    t = np.clip(t, 0.0, horizon)
    return np.linalg.norm(rel + v * t[:, None], axis=1), t


def cw_distance(n, r0, v0, center, t):
    r, _ = dyn.free_drift(n, r0, v0, t)
    return np.linalg.norm(r - center, axis=-1)


def _cw_min_distance(n, r0, v0, center, horizon, step=1.0):
    grid = np.linspace(0.0, horizon, int(math.ceil(horizon / step)) + 1)
    dmin = np.empty(len(r0))
    tmin = np.empty(len(r0))
    for i in range(len(r0)):
        d = cw_distance(n, r0[i], v0[i], center, grid)
        left = np.concatenate([[True], d[1:] <= d[:-1]])
        right = np.concatenate([d[:-1] <= d[1:], [True]])
        k = np.nonzero(left & right)[0]
        lo = grid[np.maximum(k - 1, 0)]
        hi = grid[np.minimum(k + 1, len(grid) - 1)]
        tk, dk = _golden(lambda tt: cw_distance(n, r0[i][None, :], v0[i][None, :], center, tt),
                         lo, hi)
        cand_t = np.concatenate([tk, grid[k]])
        cand_d = np.concatenate([dk, d[k]])
        j = int(np.argmin(cand_d))
        dmin[i], tmin[i] = cand_d[j], cand_t[j]
    return dmin, tmin


def _golden(f, lo, hi, tol=1e-9):
    """Vectorised golden-section minimisation of f on the brackets [lo, hi]."""
    a, b = lo.astype(float).copy(), hi.astype(float).copy()
    c = b - GOLDEN * (b - a)
    d = a + GOLDEN * (b - a)
    fc, fd = f(c), f(d)
    while np.max(b - a) > tol:
        left = fc < fd
        b = np.where(left, d, b)
        a = np.where(left, a, c)
        new_c = b - GOLDEN * (b - a)
        new_d = a + GOLDEN * (b - a)
        c, d = np.where(left, new_c, d), np.where(left, c, new_d)
        fnew = f(np.where(left, c, d))
        fc, fd = np.where(left, fnew, fd), np.where(left, fc, fnew)
        # fc/fd for the point reused keep their value: see the swaps above
    t = 0.5 * (a + b)
    return t, f(t)
