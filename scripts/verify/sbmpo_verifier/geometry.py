"""Clearance between the chaser's box and convex obstacle pieces, written from first principles.

Clearance is the Euclidean distance between the two solids when they are apart. When they
touch or overlap it is minus the penetration depth (the shortest translation that separates
them), so "0 or negative" means contact:

* box - sphere: exact, vectorised: signed distance from the sphere's centre to the box (negative
  inside: minus the distance to the nearest face) minus the radius.
* box - box, box - triangle: GJK on the Minkowski difference (support functions only) for the
  distance. The result is the GJK lower bound v.w / |v| (a separating plane's gap), within 1e-9
  m of the distance; for polytopes GJK ends on an exact simplex anyway. In contact, the
  penetration depth is exact from the separating-axis theorem: 15 axes for two boxes (3 + 3
  face normals, 9 edge-edge cross products), 13 for a box and a triangle.
* box - cylinder: GJK distance as above (a smooth support: the returned lower bound is within
  1e-9 m, or conservative if 200 iterations do not reach that). In contact, the depth is the
  smallest overlap over a finite set of candidate axes (box axes, cylinder axis, their cross
  products, the centre-to-centre direction, and 26 fixed directions), which is an *upper bound*
  of the true depth: a contact is reported at least as deep as it is.

GJK here: the origin's closest point on the current simplex (Voronoi-region tests for
segment, triangle and tetrahedron) gives v; the support point w of the Minkowski difference
in -v is added; stop when |v|^2 - v.w <= 1e-9 |v| (i.e. |v| - v.w/|v| <= 1e-9 m) or when the
tetrahedron contains the origin (contact).

Lower bounds used to skip exact work: for a point c (the box centre) at distance d > 0 from a
convex piece, with closest point p and n = (c - p) / d, the piece lies in {x : n.(x - p) <= 0}
and the box in {x : n.(x - p) >= d - sum_k h_k |n.a_k|}, so the clearance is at least
d - sum_k h_k |n.a_k| (a_k the box axes, h_k its half extents). If d <= 0 the bound is
d - half_diagonal.
"""
import math

import numpy as np

GJK_TOL = 1e-9
GJK_MAX_ITER = 200


# ------------------------------------------------------------------ small vector helpers


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _norm(a):
    return math.sqrt(_dot(a, a))


def _columns(m):
    """Columns of a 3x3 matrix (rows given) as tuples: the axes of a rotated frame."""
    m = np.asarray(m, dtype=float)
    return tuple(tuple(float(x) for x in m[:, k]) for k in range(3))


# ------------------------------------------------------------------------- the shapes


class Box:
    """Oriented box: centre c, axes (3 unit columns of R), half extents h."""

    def __init__(self, center, R, half):
        self.c = tuple(float(x) for x in center)
        self.axes = _columns(R)
        self.h = tuple(float(x) for x in half)

    def support(self, d):
        p = self.c
        for a, h in zip(self.axes, self.h):
            p = _add(p, _scale(a, h if _dot(d, a) >= 0.0 else -h))
        return p

    def radius_along(self, L):
        return sum(h * abs(_dot(L, a)) for a, h in zip(self.axes, self.h))


class Cylinder:
    """Solid circular cylinder: centre (middle of the axis), unit axis z, radius, half length."""

    def __init__(self, center, axis, radius, half_length):
        self.c = tuple(float(x) for x in center)
        self.z = tuple(float(x) for x in axis)
        self.r = float(radius)
        self.hl = float(half_length)

    def support(self, d):
        dz = _dot(d, self.z)
        p = _add(self.c, _scale(self.z, self.hl if dz >= 0.0 else -self.hl))
        radial = _sub(d, _scale(self.z, dz))
        nr = _norm(radial)
        if nr > 1e-300:
            p = _add(p, _scale(radial, self.r / nr))
        return p

    def radius_along(self, L):
        lz = abs(_dot(L, self.z))
        return self.hl * lz + self.r * math.sqrt(max(0.0, 1.0 - lz * lz))


class Triangle:
    def __init__(self, a, b, c):
        self.v = (tuple(float(x) for x in a), tuple(float(x) for x in b),
                  tuple(float(x) for x in c))

    def support(self, d):
        best = self.v[0]
        bd = _dot(d, best)
        for p in self.v[1:]:
            pd = _dot(d, p)
            if pd > bd:
                best, bd = p, pd
        return best


class Sphere:
    def __init__(self, center, radius):
        self.c = tuple(float(x) for x in center)
        self.r = float(radius)

    def support(self, d):
        n = _norm(d)
        return self.c if n == 0.0 else _add(self.c, _scale(d, self.r / n))


# -------------------------------------------------------------------------------- GJK


def _closest_segment(a, b):
    ab = _sub(b, a)
    den = _dot(ab, ab)
    t = -_dot(a, ab) / den if den > 0.0 else 0.0
    if t <= 0.0:
        return [a], a
    if t >= 1.0:
        return [b], b
    return [a, b], _add(a, _scale(ab, t))


def _closest_triangle(a, b, c):
    """Closest point to the origin on triangle abc, and the smallest feature holding it."""
    ab, ac = _sub(b, a), _sub(c, a)
    d1, d2 = -_dot(ab, a), -_dot(ac, a)
    if d1 <= 0.0 and d2 <= 0.0:
        return [a], a
    d3, d4 = -_dot(ab, b), -_dot(ac, b)
    if d3 >= 0.0 and d4 <= d3:
        return [b], b
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        if d1 - d3 <= 0.0:                  # a == b: a repeated support point
            return [a], a
        return [a, b], _add(a, _scale(ab, d1 / (d1 - d3)))
    d5, d6 = -_dot(ab, c), -_dot(ac, c)
    if d6 >= 0.0 and d5 <= d6:
        return [c], c
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        if d2 - d6 <= 0.0:
            return [a], a
        return [a, c], _add(a, _scale(ac, d2 / (d2 - d6)))
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and d4 - d3 >= 0.0 and d5 - d6 >= 0.0:
        if (d4 - d3) + (d5 - d6) <= 0.0:
            return [b], b
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return [b, c], _add(b, _scale(_sub(c, b), w))
    den = va + vb + vc
    if not den > 0.0:                    # degenerate (collinear): best of the edges
        cands = [_closest_segment(a, b), _closest_segment(b, c), _closest_segment(a, c)]
        return min(cands, key=lambda sp: _dot(sp[1], sp[1]))
    v, w = vb / den, vc / den
    return [a, b, c], _add(a, _add(_scale(ab, v), _scale(ac, w)))


def _closest_tetrahedron(a, b, c, d):
    """Closest point to the origin on tetrahedron abcd; None if the origin is in it."""
    faces = ((a, b, c, d), (a, c, d, b), (a, d, b, c), (b, d, c, a))
    volume = _dot(_cross(_sub(b, a), _sub(c, a)), _sub(d, a))
    size = _norm(_sub(b, a)) * _norm(_sub(c, a)) * _norm(_sub(d, a))
    flat = abs(volume) <= 1e-12 * size
    best = None
    for p, q, r, s in faces:
        n = _cross(_sub(q, p), _sub(r, p))
        # the origin is outside face pqr when it is on the other side from s
        if flat or _dot(n, p) * _dot(n, _sub(s, p)) > 0.0:
            cand = _closest_triangle(p, q, r)
            if best is None or _dot(cand[1], cand[1]) < _dot(best[1], best[1]):
                best = cand
    return best


def gjk_distance(support_a, support_b, initial=(1.0, 0.0, 0.0)):
    """(lower, upper) bounds of the distance between two convex sets; (0, 0) in contact.

    support_x(d) returns the point of set x farthest along d.
    """
    def support(d):
        return _sub(support_a(d), support_b(_scale(d, -1.0)))

    v = support(initial)
    simplex = [v]
    lower = -math.inf
    for _ in range(GJK_MAX_ITER):
        vv = _dot(v, v)
        if vv <= 1e-300:
            return 0.0, 0.0
        vn = math.sqrt(vv)
        w = support(_scale(v, -1.0))
        vw = _dot(v, w)
        lower = max(lower, vw / vn)
        if vv - vw <= GJK_TOL * vn or vn <= GJK_TOL:
            return min(lower, vn), vn
        simplex.append(w)
        if len(simplex) == 2:
            simplex, v = _closest_segment(*simplex)
        elif len(simplex) == 3:
            simplex, v = _closest_triangle(*simplex)
        else:
            res = _closest_tetrahedron(*simplex)
            if res is None:
                return 0.0, 0.0
            simplex, v = res
    return lower, math.sqrt(_dot(v, v))


# ------------------------------------------------------------------ separating axes


def _overlap(L, c1, r1, c2, r2):
    d = abs(_dot(L, _sub(c2, c1)))
    return r1 + r2 - d


def box_box_penetration(b1, b2):
    """Penetration depth of two boxes (<= 0 if separated along some axis): exact SAT."""
    axes = list(b1.axes) + list(b2.axes)
    axes += [_cross(a, b) for a in b1.axes for b in b2.axes]
    best = math.inf
    for L in axes:
        n = _norm(L)
        if n < 1e-9:
            continue
        L = _scale(L, 1.0 / n)
        best = min(best, _overlap(L, b1.c, b1.radius_along(L), b2.c, b2.radius_along(L)))
    return best


def box_triangle_penetration(box, tri):
    a, b, c = tri.v
    edges = [_sub(b, a), _sub(c, b), _sub(a, c)]
    axes = list(box.axes) + [_cross(edges[0], edges[1])]
    axes += [_cross(x, e) for x in box.axes for e in edges]
    best = math.inf
    for L in axes:
        n = _norm(L)
        if n < 1e-9 * max(1.0, _norm(edges[0]) * _norm(edges[1])):
            continue
        L = _scale(L, 1.0 / n)
        pb, rb = _dot(L, box.c), box.radius_along(L)
        pt = [_dot(L, p) for p in tri.v]
        best = min(best, min(pb + rb - min(pt), max(pt) - (pb - rb)))
    return best


_FIXED_DIRECTIONS = [(x, y, z) for x in (-1, 0, 1) for y in (-1, 0, 1) for z in (-1, 0, 1)
                     if (x, y, z) != (0, 0, 0)]


def _cylinder_closest(cyl, p):
    rel = _sub(p, cyl.c)
    z = _dot(rel, cyl.z)
    radial = _sub(rel, _scale(cyl.z, z))
    rho = _norm(radial)
    q = _add(cyl.c, _scale(cyl.z, max(-cyl.hl, min(cyl.hl, z))))
    if rho > 0.0:
        q = _add(q, _scale(radial, min(rho, cyl.r) / rho))
    return q


def box_cylinder_penetration_bound(box, cyl):
    """Smallest overlap over candidate axes: an upper bound of the penetration depth.

    The axes include the direction from the cylinder's point nearest to the box centre, so the
    bound is never below the plane lower bound of the module doc.
    """
    axes = list(box.axes) + [cyl.z] + [_cross(a, cyl.z) for a in box.axes]
    axes.append(_sub(box.c, cyl.c))
    axes.append(_sub(box.c, _cylinder_closest(cyl, box.c)))
    axes += _FIXED_DIRECTIONS
    best = math.inf
    for L in axes:
        n = _norm(L)
        if n < 1e-9:
            continue
        L = _scale(L, 1.0 / n)
        best = min(best, _overlap(L, box.c, box.radius_along(L), cyl.c, cyl.radius_along(L)))
    return best


# ------------------------------------------------------------------ exact clearances


def _initial(a, b):
    d = _sub(a, b)
    return d if _dot(d, d) > 0.0 else (1.0, 0.0, 0.0)


def box_box_clearance(b1, b2):
    lower, _ = gjk_distance(b1.support, b2.support, _initial(b1.c, b2.c))
    if lower > GJK_TOL:
        return lower
    return -max(0.0, box_box_penetration(b1, b2))


def box_triangle_clearance(box, tri):
    centroid = _scale(_add(_add(tri.v[0], tri.v[1]), tri.v[2]), 1.0 / 3.0)
    lower, _ = gjk_distance(box.support, tri.support, _initial(box.c, centroid))
    if lower > GJK_TOL:
        return lower
    return -max(0.0, box_triangle_penetration(box, tri))


def box_cylinder_clearance(box, cyl):
    lower, _ = gjk_distance(box.support, cyl.support, _initial(box.c, cyl.c))
    if lower > GJK_TOL:
        return lower
    return -max(0.0, box_cylinder_penetration_bound(box, cyl))


# ------------------------------------------------------------- vectorised (numpy) parts


def box_sphere_clearance_np(centers, Rs, half, sphere_center, radius):
    """Exact signed clearance between boxes (centres (P, 3), rotations (P, 3, 3)) and a sphere."""
    local = np.einsum("pji,pj->pi", Rs, np.asarray(sphere_center) - centers)
    return point_box_local_signed(local, np.asarray(half)) - radius


def point_box_local_signed(local, half):
    """Signed distance from points (box-local coordinates) to a box of half extents half."""
    q = np.abs(local) - half
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
    inside = np.minimum(q.max(axis=-1), 0.0)
    return outside + inside


def point_box_np(points, center, R, half):
    """Signed distance and closest surface-or-interior point from points (P, 3) to a box."""
    R = np.asarray(R)
    local = (points - center) @ R
    d = point_box_local_signed(local, half)
    closest = np.clip(local, -half, half) @ R.T + center
    return d, closest


def point_cylinder_np(points, center, axis, radius, half_length):
    rel = points - center
    z = rel @ axis
    radial = rel - z[:, None] * axis
    rho = np.linalg.norm(radial, axis=1)
    dr, dz = rho - radius, np.abs(z) - half_length
    outside = np.hypot(np.maximum(dr, 0.0), np.maximum(dz, 0.0))
    d = outside + np.minimum(np.maximum(dr, dz), 0.0)
    unit = radial / np.where(rho > 0.0, rho, 1.0)[:, None]
    closest = (center + np.clip(z, -half_length, half_length)[:, None] * axis
               + np.minimum(rho, radius)[:, None] * unit)
    return d, closest


def point_triangle_np(p, a, b, c):
    """Closest points on triangles (a, b, c) to points p, all (K, 3); returns (dist, closest).

    Voronoi regions of the triangle (vertices, edges, face), evaluated for all pairs at once.
    """
    ab, ac = b - a, c - a
    ap, bp, cp = p - a, p - b, p - c
    dot = lambda x, y: np.einsum("ij,ij->i", x, y)
    d1, d2 = dot(ab, ap), dot(ac, ap)
    d3, d4 = dot(ab, bp), dot(ac, bp)
    d5, d6 = dot(ab, cp), dot(ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    den = va + vb + vc
    safe = lambda x: np.where(np.abs(x) > 1e-300, x, 1.0)
    v = vb / safe(den)
    w = vc / safe(den)
    out = a + ab * v[:, None] + ac * w[:, None]                  # face
    t_bc = (d4 - d3) / safe((d4 - d3) + (d5 - d6))
    m = (va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0)
    out = np.where(m[:, None], b + (c - b) * t_bc[:, None], out)
    t_ac = d2 / safe(d2 - d6)
    m = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
    out = np.where(m[:, None], a + ac * t_ac[:, None], out)
    m = (d6 >= 0) & (d5 <= d6)
    out = np.where(m[:, None], c, out)
    t_ab = d1 / safe(d1 - d3)
    m = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
    out = np.where(m[:, None], a + ab * t_ab[:, None], out)
    m = (d3 >= 0) & (d4 <= d3)
    out = np.where(m[:, None], b, out)
    m = (d1 <= 0) & (d2 <= 0)
    out = np.where(m[:, None], a, out)
    degenerate = ~(den > 0) & ~((d1 <= 0) & (d2 <= 0)) & ~((d3 >= 0) & (d4 <= d3)) & ~(
        (d6 >= 0) & (d5 <= d6))
    if np.any(degenerate):
        out[degenerate] = _degenerate_closest(p[degenerate], a[degenerate], b[degenerate],
                                              c[degenerate])
    return np.linalg.norm(p - out, axis=1), out


def _segment_closest_np(p, a, b):
    ab = b - a
    den = np.einsum("ij,ij->i", ab, ab)
    t = np.einsum("ij,ij->i", p - a, ab) / np.where(den > 0, den, 1.0)
    return a + ab * np.clip(t, 0.0, 1.0)[:, None]


def _degenerate_closest(p, a, b, c):
    cands = [_segment_closest_np(p, a, b), _segment_closest_np(p, b, c),
             _segment_closest_np(p, a, c)]
    dist = np.stack([np.linalg.norm(p - x, axis=1) for x in cands])
    k = dist.argmin(axis=0)
    return np.stack(cands)[k, np.arange(len(p))]


def plane_lower_bound(centers, Rs, half, half_diagonal, d, closest):
    """Lower bound of box clearance from the centre's distance d to a convex piece (see doc)."""
    n = centers - closest
    safe = np.where(d > 1e-12, d, 1.0)
    n = n / safe[:, None]
    proj = np.abs(np.einsum("pi,pik->pk", n, Rs)) @ np.asarray(half)
    return np.where(d > 1e-12, d - proj, d - half_diagonal)


def box_triangle_separation_np(centers, Rs, half, tris, chunk=50000):
    """Largest separation of boxes and triangles over the 13 separating axes, vectorised.

    centers (K, 3), Rs (K, 3, 3) box rotations, half (3,), tris (K, 3, 3). Projections on a
    unit axis are 1-Lipschitz, so a positive value is a lower bound of the distance; in
    contact it equals minus the penetration depth (the exact separating-axis result).
    """
    out = np.empty(len(centers))
    half = np.asarray(half, dtype=float)
    for s in range(0, len(centers), chunk):
        c, R, v = centers[s:s + chunk], Rs[s:s + chunk], tris[s:s + chunk]
        e = np.stack([v[:, 1] - v[:, 0], v[:, 2] - v[:, 1], v[:, 0] - v[:, 2]], axis=1)
        box_axes = np.transpose(R, (0, 2, 1))                      # (K, 3 axes, 3)
        normal = np.cross(e[:, 0], e[:, 1])[:, None, :]
        crosses = np.cross(box_axes[:, :, None, :], e[:, None, :, :]).reshape(-1, 9, 3)
        axes = np.concatenate([box_axes, normal, crosses], axis=1)  # (K, 13, 3)
        n = np.linalg.norm(axes, axis=2)
        scale = np.linalg.norm(e, axis=2).max(axis=1)[:, None] ** 2
        ok = n > 1e-9 * np.maximum(scale, 1.0)
        axes = axes / np.where(ok, n, 1.0)[:, :, None]
        pc = np.einsum("kaj,kj->ka", axes, c)
        rb = np.abs(np.einsum("kaj,kij->kai", axes, box_axes)) @ half
        pt = np.einsum("kaj,kvj->kav", axes, v)
        sep = np.maximum(pt.min(axis=2) - (pc + rb), (pc - rb) - pt.max(axis=2))
        out[s:s + chunk] = np.where(ok, sep, -np.inf).max(axis=1)
    return out
