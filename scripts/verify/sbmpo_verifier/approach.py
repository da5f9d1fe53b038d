"""Approach rules: corridor cone, closing speed, keep-out zones, plume, passive safety.

Definitions (p the port position, a the unit port axis, both in T; rho = |r - p|):

* corridor: rho <= cone.range_m and angle(r - c, a) <= cone.half_angle_deg, with the apex
  c = p - cone.apex_offset_m a (the port when 0; a position within 1e-9 m of c counts as
  inside). Without a cone block the corridor is empty.
* cone rule: every evaluated position with rho <= cone.range_m is in the corridor;
  margin = half_angle_deg - angle (deg).
* closing speed: s = -v.(r - p)/rho (positive when closing on the port) must not exceed
  max(floor_mps, per_m * rho); margin = limit - s (m/s). Positions with rho < 1e-9 have no
  direction and are skipped (counted in the report).
* keep-out zones (keep_out_sphere, keep_out_ellipsoid, the keep_out list; keep_out.py): at
  every evaluated position outside the corridor the signed Euclidean distance to every zone's
  surface is >= 0; margin = the least of them (m).
* plume: thrust acts per body axis; u_k > 0 fires the thruster that exhausts along -e_k, u_k < 0
  the one exhausting along +e_k; a thruster fires when |u_k| > 1e-9 max_thrust_k. Within
  plume.range_m of the port (rho <= range_m), the exhaust direction in T (R times the body
  direction) must make an angle >= half_angle_deg with the unit vector from the chaser's
  centre to the port; margin = angle - half_angle_deg (deg). Evaluated at every dense pose
  (which include every RK4 sub-step state) with the control of the row it belongs to, and at
  each row's end state with that row's control (the control holds up to t_(i+1)). Poses with
  rho < 1e-9 have no direction and are skipped (counted in the report).
* passive safety: from every CSV row whose position (the CSV's state) is outside the
  corridor, and from the replayed states between the rows at least 1 s apart that are outside
  it (core.py, PASSIVE_SPACING_S: the whole path, not only the waypoints), the free drift (no thrust, no torque) under the scenario's dynamics
  (straight line in free space, closed-form Clohessy-Wiltshire under HCW, dynamics.py) must
  keep a signed distance >= 0 from every zone for t in [0, horizon_s], from the state's
  velocity and, with velocity_error_mps > 0, from it plus each of 26 sampled errors of that
  norm. A sphere in free space: the exact closest point of the segment. Otherwise the
  distance every 1 s, then golden-section refinement (1e-9 s) in [t_k - 1, t_k + 1] around
  every sampled local minimum (the interval ends included). margin = min distance (m).

Cone, closing speed, keep-out and plume are evaluated at the dense poses of sampling.py (the
replayed trajectory, Hermite positions and velocities, slerped attitudes), then refined on the
continuous curve around the worst pose (two zooms of 65 points each, see _rule), so that the
2 cm pose spacing does not hide part of a violation.

Each rule reports its worst margin, where it occurs, and passes when margin >= -tolerance
(1e-3 deg for angles, 1e-5 m/s for speeds, 1e-3 m for distances by default). These
tolerances exist only for the floating-point and integration differences between the
planner's integrator and the verifier's; they are not design margins.
"""
import math

import numpy as np

from . import dynamics as dyn
from . import keep_out as ko

TINY_RANGE_M = 1e-9
FIRING_FRACTION = 1e-9
GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


def _angle_deg(u, w):
    """Angle (deg) between the rows of u and w (..., 3); atan2 keeps small angles accurate."""
    c = np.linalg.norm(np.cross(u, w), axis=-1)
    d = np.einsum("...i,...i->...", u, w)
    return np.degrees(np.arctan2(c, d))


def _apex(ap):
    """The cone's apex: apex_offset_m behind the port along -axis (the port when 0)."""
    off = ap.cone.get("apex_offset_m", 0.0) if ap.cone is not None else 0.0
    return np.asarray(ap.port_position) - off * np.asarray(ap.port_axis)


def _corridor_angle_deg(ap, r):
    rel = r - _apex(ap)
    ang = _angle_deg(rel, np.broadcast_to(ap.port_axis, rel.shape))
    return np.where(np.linalg.norm(rel, axis=1) < TINY_RANGE_M, 0.0, ang)


def corridor_mask(ap, r):
    """Boolean array: which positions (P, 3) are inside the approach corridor."""
    r = np.asarray(r, dtype=float).reshape(-1, 3)
    if ap is None or ap.cone is None or ap.port_position is None:
        return np.zeros(len(r), dtype=bool)
    rho = np.linalg.norm(r - np.asarray(ap.port_position), axis=1)
    return (rho <= ap.cone["range_m"]) & (_corridor_angle_deg(ap, r) <= ap.cone["half_angle_deg"])


def _not_applicable(unit, tol, extra=None):
    res = {"unit": unit, "tolerance": tol, "evaluated": 0, "pass": True, "margin": None,
           "t_s": None, "row": None,
           "note": "not applicable: no evaluated point falls under the rule"}
    res.update(extra or {})
    return res


def _worst(margin, t, row, unit, tol, extra=None):
    """Result dict of a rule from its margins at evaluated points (may be empty)."""
    if len(margin) == 0:
        return _not_applicable(unit, tol, extra)
    k = int(np.argmin(margin))
    res = {"unit": unit, "tolerance": tol, "evaluated": int(len(margin)),
           "pass": bool(margin[k] >= -tol), "margin": float(margin[k]), "t_s": float(t[k]),
           "row": int(row[k])}
    res.update(extra or {})
    return res


def _rule(evaluate, poses, trajectory, unit, tol, extra_poses=None):
    """Evaluate a rule at the dense poses, refine around the worst one, build the result.

    evaluate(poses) -> dict of arrays: "margin" (+inf where the rule does not apply) and any
    values to report at the worst point. Refinement: 65 poses of the continuous trajectory
    between the worst pose's neighbours, then 65 more around the best of those (a 2 cm pose
    spacing becomes about 5 um), so the reported worst value is that of the curve, not of
    the sampling. extra_poses: further exact poses evaluated without refinement.
    """
    ev = evaluate(poses)
    margin = ev["margin"]
    applies = np.isfinite(margin)
    best = None
    if np.any(applies):
        k = int(np.argmin(np.where(applies, margin, np.inf)))
        best = _pick(ev, poses, k)
        if trajectory is not None and len(poses) > 1:
            lo, hi = poses.u[max(k - 1, 0)], poses.u[min(k + 1, len(poses) - 1)]
            for _ in range(2):
                u = np.linspace(lo, hi, 65)
                sub = trajectory.at(u)
                ev2 = evaluate(sub)
                i = int(np.argmin(ev2["margin"]))
                if ev2["margin"][i] < best["margin"]:
                    best = _pick(ev2, sub, i)
                step = (hi - lo) / 64.0
                lo, hi = max(lo, u[i] - step), min(hi, u[i] + step)
    evaluated = int(applies.sum())
    if extra_poses is not None and len(extra_poses):
        ev3 = evaluate(extra_poses)
        finite = np.isfinite(ev3["margin"])
        evaluated += int(finite.sum())
        if np.any(finite):
            i = int(np.argmin(ev3["margin"]))
            if best is None or ev3["margin"][i] < best["margin"]:
                best = _pick(ev3, extra_poses, i)
    if best is None:
        return _not_applicable(unit, tol)
    res = {"unit": unit, "tolerance": tol, "evaluated": evaluated,
           "pass": bool(best["margin"] >= -tol)}
    res.update(best)
    return res


def _pick(ev, poses, k):
    out = {key: _scalar(values[k]) for key, values in ev.items()}
    out["t_s"] = float(poses.t[k])
    out["row"] = int(poses.row[k])
    return out


def _scalar(x):
    return x.item() if hasattr(x, "item") else x


def _port_geometry(ap, poses):
    rel = poses.r - np.asarray(ap.port_position)
    return rel, np.linalg.norm(rel, axis=1)


def cone_rule(ap, poses, tol_deg, trajectory=None):
    half, rng = ap.cone["half_angle_deg"], ap.cone["range_m"]

    def evaluate(p):
        rel, rho = _port_geometry(ap, p)
        ang = _corridor_angle_deg(ap, p.r)
        return {"margin": np.where(rho <= rng, half - ang, np.inf), "angle_deg": ang,
                "range_m": rho}

    return _rule(evaluate, poses, trajectory, "deg", tol_deg)


def closing_speed_rule(ap, poses, tol_mps, trajectory=None):
    per_m, floor = ap.closing_speed["per_m"], ap.closing_speed["floor_mps"]

    def evaluate(p):
        rel, rho = _port_geometry(ap, p)
        ok = rho >= TINY_RANGE_M
        s = -np.einsum("ij,ij->i", p.v, rel) / np.where(ok, rho, 1.0)
        limit = np.maximum(floor, per_m * rho)
        return {"margin": np.where(ok, limit - s, np.inf), "closing_speed_mps": s,
                "limit_mps": limit, "range_m": rho}

    res = _rule(evaluate, poses, trajectory, "m/s", tol_mps)
    skipped = int((_port_geometry(ap, poses)[1] < TINY_RANGE_M).sum())
    res["skipped_at_port"] = skipped
    if skipped:
        res["note_port"] = ("%d evaluated pose(s) within 1e-9 m of the port have no closing "
                            "direction and were skipped" % skipped)
    return res


def keep_out_rule(ap, poses, tol_m, trajectory=None):
    """Every zone (keep_out.py) at every evaluated position outside the corridor; the margin is
    the least signed distance to a zone's surface, `zone` says which (ApproachRules order)."""
    zones = ko.zones_of(ap)

    def evaluate(p):
        dist, k = ko.min_signed_distance(zones, p.r)
        return {"margin": np.where(corridor_mask(ap, p.r), np.inf, dist), "distance_m": dist,
                "zone": k}

    return _rule(evaluate, poses, trajectory, "m", tol_m)


def plume_rule(ap, poses, controls, max_thrust, tol_deg, trajectory=None, row_ends=None):
    """row_ends: Poses of each row's end state carrying that row's number (its control acts
    up to t_(i+1)); evaluated as they are."""
    controls = np.asarray(controls, dtype=float)
    threshold = FIRING_FRACTION * np.asarray(max_thrust, dtype=float)
    half, rng = ap.plume["half_angle_deg"], ap.plume["range_m"]

    def evaluate(p):
        to_port = np.asarray(ap.port_position) - p.r
        rho = np.linalg.norm(to_port, axis=1)
        near = (rho <= rng) & (rho >= TINY_RANGE_M)
        unit = to_port / np.where(rho > 0.0, rho, 1.0)[:, None]
        u = controls[p.row, 0:3]
        per_axis = np.full((len(p), 3), np.inf)
        for k in range(3):
            firing = near & (np.abs(u[:, k]) > threshold[k])
            exhaust = -np.sign(u[:, k])[:, None] * p.R[:, :, k]    # R times -/+ e_k
            per_axis[:, k] = np.where(firing, _angle_deg(exhaust, unit) - half, np.inf)
        axis = np.argmin(per_axis, axis=1)
        margin = per_axis[np.arange(len(p)), axis]
        return {"margin": margin, "angle_deg": margin + half,
                "thruster_axis": np.array(list("xyz"))[axis], "range_m": rho}

    res = _rule(evaluate, poses, trajectory, "deg", tol_deg, extra_poses=row_ends)
    rho = np.linalg.norm(np.asarray(ap.port_position) - poses.r, axis=1)
    skipped = int((rho < TINY_RANGE_M).sum())
    res["skipped_at_port"] = skipped
    if skipped:
        res["note_port"] = ("%d evaluated pose(s) within 1e-9 m of the port have no direction "
                            "to the port and were skipped" % skipped)
    return res


def velocity_error_directions():
    """The 26 unit directions of the cube's faces, edges and corners: the sampled velocity
    errors (each scaled by velocity_error_mps) drifted from besides the nominal state."""
    d = np.array([(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)
                  if (i, j, k) != (0, 0, 0)], dtype=float)
    return d / np.linalg.norm(d, axis=1)[:, None]


def passive_safety_rule(ap, n, rows_t, rows_r, rows_v, rows_index, tol_m):
    """rows_*: the states outside the corridor (times, positions, velocities, row numbers).
    Every zone; with velocity_error_mps > 0 also the drifts from v + e for the 26 sampled
    errors e (velocity_error_directions) of that norm."""
    horizon = ap.passive_safety["horizon_s"]
    sigma = ap.passive_safety.get("velocity_error_mps", 0.0)
    zones = ko.zones_of(ap)
    extra = {"horizon_s": horizon, "velocity_error_mps": sigma}
    if len(rows_r) == 0:
        return _worst(np.zeros(0), [], [], "m", tol_m, extra)
    rows_r, rows_v = np.asarray(rows_r, float), np.asarray(rows_v, float)
    best = np.full(len(rows_r), np.inf)
    best_t = np.zeros(len(rows_r))
    best_zone = np.zeros(len(rows_r), dtype=int)

    def drift(sel, e):
        v = rows_v[sel] + e
        for zi, z in enumerate(zones):
            if n == 0.0 and z["kind"] == "sphere":
                d, t = _line_min_distance(rows_r[sel] - z["center"], v, horizon)
                d = d - z["semi_axes_m"][0]
            else:
                d, t = _drift_min_signed_distance(n, rows_r[sel], v, z, horizon)
            idx = np.nonzero(sel)[0]
            better = d < best[idx]
            best[idx[better]], best_t[idx[better]], best_zone[idx[better]] = d[better], t[better], zi

    drift(np.ones(len(rows_r), dtype=bool), np.zeros(3))
    if sigma > 0.0:
        # An error e moves the drift by Phi_rv(t) e, at most sigma * max_t ||Phi_rv(t)||_2 (the
        # largest singular value, here on a 1 s grid plus 1 % for between the samples): only the
        # states whose nominal margin is below that (plus the tolerance) can fail; drift them
        # with each sampled error.
        reach = sigma * 1.01 * _max_velocity_gain(n, horizon)
        sel = best < reach + tol_m
        for e in velocity_error_directions():
            if np.any(sel):
                drift(sel, sigma * e)
    res = _worst(best, rows_t, rows_index, "m", tol_m, extra)
    k = int(np.argmin(best))
    res.update({"min_distance_m": float(best[k]), "drift_time_s": float(best_t[k]),
                "zone": int(best_zone[k])})
    return res


def _max_velocity_gain(n, horizon):
    """max over [0, horizon] (1 s grid) of the largest singular value of Phi_rv(t): the unit
    velocity responses of dynamics.free_drift from the origin, stacked."""
    t = np.linspace(0.0, horizon, int(math.ceil(horizon)) + 1)
    cols = [dyn.free_drift(n, np.zeros(3), np.eye(3)[k], t)[0] for k in range(3)]   # (T, 3) each
    m = np.stack(cols, axis=-1)                                                    # (T, 3, 3)
    return float(np.linalg.svd(m, compute_uv=False).max())


def _line_min_distance(rel, v, horizon):
    vv = np.einsum("ij,ij->i", v, v)
    t = np.where(vv > 0.0, -np.einsum("ij,ij->i", rel, v) / np.where(vv > 0.0, vv, 1.0), 0.0)
    t = np.clip(t, 0.0, horizon)
    return np.linalg.norm(rel + v * t[:, None], axis=1), t


def _drift_signed_distance(n, r0, v0, zone, t):
    r, _ = dyn.free_drift(n, r0, v0, t)
    return ko.signed_distance(zone, r)


def _drift_min_signed_distance(n, r0, v0, zone, horizon, step=1.0, chunk=256):
    """Per initial state: the smallest signed distance to the zone over [0, horizon] of the
    free drift (straight line or CW) and its time.

    Sampled every ``step`` s (all the states of a chunk at once), then golden-section refined
    in [t_k - step, t_k + step] around every sampled local minimum (all brackets at once).
    """
    grid = np.linspace(0.0, horizon, int(math.ceil(horizon / step)) + 1)
    dmin = np.empty(len(r0))
    tmin = np.empty(len(r0))
    for s in range(0, len(r0), chunk):
        a, b = r0[s:s + chunk], v0[s:s + chunk]
        d = _drift_signed_distance(n, a[:, None, :], b[:, None, :], zone, grid[None, :])
        left = np.concatenate([np.ones((len(a), 1), bool), d[:, 1:] <= d[:, :-1]], axis=1)
        right = np.concatenate([d[:, :-1] <= d[:, 1:], np.ones((len(a), 1), bool)], axis=1)
        row, k = np.nonzero(left & right)
        lo = grid[np.maximum(k - 1, 0)]
        hi = grid[np.minimum(k + 1, len(grid) - 1)]
        tk, dk = _golden(lambda tt: _drift_signed_distance(n, a[row], b[row], zone, tt), lo, hi)
        cand_t = np.concatenate([tk, grid[k]])
        cand_d = np.concatenate([dk, d[row, k]])
        cand_row = np.concatenate([row, row])
        best_d = np.full(len(a), np.inf)
        np.minimum.at(best_d, cand_row, cand_d)
        best_t = np.zeros(len(a))
        hit = cand_d == best_d[cand_row]
        best_t[cand_row[hit]] = cand_t[hit]
        dmin[s:s + chunk], tmin[s:s + chunk] = best_d, best_t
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
