"""Keep-out zones of the approach rules: spheres and ellipsoids, signed Euclidean distances.

A zone is a dict {"kind": "sphere"|"ellipsoid", "center": (3,), "semi_axes_m": (3,),
"axes": 3x3 (columns: the semi-axes' directions in T)}. The signed distance is the Euclidean
distance from a point to the zone's surface, negative inside.

Ellipsoid distance (written for this verifier, no code shared with the planner): in the zone's
frame with the point y reflected into the first octant, the closest surface point is
x_i = a_i^2 y_i / (a_i^2 + t) where t solves g(t) = sum_i (a_i y_i / (a_i^2 + t))^2 = 1 on
t > -min a_i^2 (g decreases there when every y_i > 0). A zero coordinate is moved to 1e-12 a_i
first, which changes the distance by at most that much and keeps g strictly monotone. The root is
found by vectorised bisection on a bracket [-min a^2, |a * y|] (64 halvings: the bracket
shrinks below 1e-15 of its size).
"""
import numpy as np


def sphere(center, radius):
    c = np.asarray(center, dtype=float)
    return {"kind": "sphere", "center": c, "semi_axes_m": np.full(3, float(radius)),
            "axes": np.eye(3), "radius_m": float(radius)}


def ellipsoid(center, semi_axes, axes=None):
    ax = np.eye(3) if axes is None else np.asarray(axes, dtype=float)
    return {"kind": "ellipsoid", "center": np.asarray(center, dtype=float),
            "semi_axes_m": np.asarray(semi_axes, dtype=float), "axes": ax}


def signed_distance(zone, p):
    """Signed distance (m) of the points p (..., 3) to the zone's surface, negative inside."""
    p = np.asarray(p, dtype=float)
    if zone["kind"] == "sphere":
        return np.linalg.norm(p - zone["center"], axis=-1) - zone["semi_axes_m"][0]
    shape = p.shape[:-1]
    y = (p.reshape(-1, 3) - zone["center"]) @ zone["axes"]          # local coordinates
    a = zone["semi_axes_m"]
    inside = np.sum((y / a) ** 2, axis=1) < 1.0
    d = _ellipsoid_distance(np.abs(y), a)
    return np.where(inside, -d, d).reshape(shape)


def _ellipsoid_distance(y, a):
    y = np.maximum(y, 1e-12 * a)
    a2 = a * a
    lo = np.full(len(y), -a2.min())
    hi = np.maximum(np.linalg.norm(a * y, axis=1), 1e-300)
    for _ in range(64):
        mid = 0.5 * (lo + hi)
        g = np.sum((a * y / (a2 + mid[:, None])) ** 2, axis=1)
        big = g > 1.0
        lo = np.where(big, mid, lo)
        hi = np.where(big, hi, mid)
    t = 0.5 * (lo + hi)
    x = a2 * y / (a2 + t[:, None])
    return np.linalg.norm(x - y, axis=1)


def zones_of(ap):
    """Every zone of an Approach: the keep_out_sphere shorthand first, then the list."""
    out = []
    if ap is None:
        return out
    if ap.keep_out is not None:
        out.append(sphere(ap.keep_out["center"], ap.keep_out["radius_m"]))
    out.extend(getattr(ap, "zones", None) or [])
    return out


def min_signed_distance(zones, p):
    """Least signed distance over the zones and the index of that zone (per point)."""
    p = np.asarray(p, dtype=float).reshape(-1, 3)
    d = np.stack([signed_distance(z, p) for z in zones], axis=0)
    k = np.argmin(d, axis=0)
    return d[k, np.arange(d.shape[1])], k
